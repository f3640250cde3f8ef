"""The off-screen OpenGL context of every renderer (the sim head's and the ICT avatar's): EGL, falling back to OSMesa."""

import os
import subprocess
import sys

from singingbot.errors import RenderBackendError

BACKENDS = ("egl", "osmesa")
_PROBE = (
    "import os,sys; b=sys.argv[1]; os.environ['MUJOCO_GL']=b; os.environ['PYOPENGL_PLATFORM']=b\n"
    "mod=__import__('mujoco.'+b, fromlist=['GLContext']); c=mod.GLContext(16,16); c.make_current(); c.free()"
)
_chosen: str | None = None


def _probe(backend: str) -> str | None:
    """Try a backend in a child process; return None if it works, else the last error line."""
    proc = subprocess.run([sys.executable, "-c", _PROBE, backend], capture_output=True, text=True, timeout=120)
    if proc.returncode == 0:
        return None
    lines = [ln for ln in proc.stderr.strip().splitlines() if ln.strip()]
    return lines[-1] if lines else f"exit code {proc.returncode}"


def select_backend() -> str:
    """Choose the off-screen GL backend once per process and export it (``MUJOCO_GL``, ``PYOPENGL_PLATFORM``).

    An explicit ``MUJOCO_GL=egl|osmesa`` is honoured; otherwise EGL is probed first, then OSMesa.

    Raises
    ------
    RenderBackendError
        If no backend can create a context; the message lists what each attempt said.
    """
    global _chosen
    if _chosen is not None:
        return _chosen
    requested = os.environ.get("MUJOCO_GL", "").lower()
    already = os.environ.get("PYOPENGL_PLATFORM", "").lower()
    if already in BACKENDS and "OpenGL" in sys.modules:
        candidates: tuple[str, ...] = (already,)  # PyOpenGL is bound to its platform for the process lifetime
    elif requested in BACKENDS:
        candidates = (requested,)
    else:
        candidates = BACKENDS
    errors = []
    for backend in candidates:
        err = None if len(candidates) == 1 else _probe(backend)
        if err is None:
            os.environ["MUJOCO_GL"] = backend
            os.environ["PYOPENGL_PLATFORM"] = backend
            _chosen = backend
            return backend
        errors.append(f"{backend}: {err}")
    raise RenderBackendError(
        "no off-screen OpenGL backend works (" + "; ".join(errors) + "); install Mesa EGL (libegl1 libegl-mesa0 "
        "libgl1-mesa-dri) or OSMesa (libosmesa6), or set MUJOCO_GL=egl|osmesa"
    )


def gl_context(width: int, height: int) -> object:
    """A current off-screen GL context of ``width`` x ``height`` pixels on the backend :func:`select_backend` chose.

    Raises
    ------
    RenderBackendError
        If the context cannot be created (the message names the backend).
    """
    backend = select_backend()
    try:
        if backend == "egl":
            from mujoco.egl import GLContext
        else:
            from mujoco.osmesa import GLContext
        ctx = GLContext(width, height)
        ctx.make_current()
    except Exception as exc:  # PyOpenGL/EGL raise many types
        raise RenderBackendError(f"MUJOCO_GL={backend}: cannot create an off-screen context: {exc}") from None
    return ctx
