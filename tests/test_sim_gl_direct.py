"""The sky fill's directly bound GL calls: OpenGL's constants, and no OpenGL.GL import on the play path."""

import subprocess
import sys

from singingbot.sim.gl_direct import CONSTANTS


def test_constants_are_opengls():
    from singingbot.gl_context import gl_context

    ctx = gl_context(16, 16)  # PyOpenGL binds its platform at import: make the context first
    try:
        from OpenGL import GL

        for name, value in CONSTANTS.items():
            assert int(getattr(GL, name)) == value, name
    finally:
        ctx.free()


def test_rendering_imports_no_opengl_gl():
    code = (
        "import sys, numpy as np; from singingbot.sim import SimHobbs\n"
        "with SimHobbs(size=64) as sim:\n"
        "    a = sim.render()\n"
        "assert a.shape == (64, 64, 3) and a.any()\n"
        "print('OpenGL.GL' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"
