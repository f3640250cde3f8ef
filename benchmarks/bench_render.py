"""The render path of ``play`` taken apart: rasterise, read back, flip, encode; variants measured side by side.

Usage: MUJOCO_GL=egl python benchmarks/bench_render.py [--size 256] [--frames 90] [--repeat 3]

Each variant renders the same ``--frames`` frames of a moving face (physics stepped beforehand, states replayed
with ``mj_forward``; the first 5 frames are not timed) and reports, per frame, the wall time on the GL thread and the CPU time of the whole process
(user + system, all threads: llvmpipe rasterises on its own threads, so CPU is what two shared cores pay).
Variants that depend on an environment variable read at driver start-up (``LP_NUM_THREADS``) run in child
processes; all variants run interleaved ``--repeat`` times and the medians are printed with whether the frames
are byte-identical to the baseline's. Encoder variants encode the baseline's frames.

Nothing is asserted; the figures go to docs/performance.md.
"""

import argparse
import hashlib
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from machine_speed import process_cpu_seconds  # noqa: E402

os.environ.setdefault("MUJOCO_GL", "egl")

RENDER_VARIANTS = ("baseline", "sky_fill", "offscreen_at_size", "rgba_readback", "pbo_readback", "no_finish_flip_view")
WARMUP = 5  # first frames (shader compilation, first texture upload) are not timed
THREAD_VARIANTS = {"child_default_threads": None, "lp_threads_1": "1", "lp_threads_4": "4"}


def _states(frames: int, seed: int = 0) -> list[np.ndarray]:
    """qpos of ``frames`` frames of a busy face (bench_sim's track)."""
    from bench_sim import busy_track

    from singingbot.sim.hobbs import SimHobbs

    track = busy_track(frames / 30.0, 30.0, seed)
    out = []
    with SimHobbs(render=False) as sim:
        for row in track.values:
            sim.send_action(row)
            out.append(sim.data.qpos.copy())
    return out


def _pack_buffers(size: int) -> list:
    """Two pixel-pack buffers of one RGBA frame each, for reads one frame late."""
    from OpenGL import GL

    pbo = GL.glGenBuffers(2)
    for b in pbo:
        GL.glBindBuffer(GL.GL_PIXEL_PACK_BUFFER, b)
        GL.glBufferData(GL.GL_PIXEL_PACK_BUFFER, size * size * 4, None, GL.GL_STREAM_READ)
    GL.glBindBuffer(GL.GL_PIXEL_PACK_BUFFER, 0)
    return pbo


def _mapped_frame(buffer: int, size: int) -> np.ndarray:
    """The RGB frame (top row first) held by pixel-pack ``buffer``; leaves it bound."""
    from OpenGL import GL

    GL.glBindBuffer(GL.GL_PIXEL_PACK_BUFFER, buffer)
    ptr = GL.glMapBuffer(GL.GL_PIXEL_PACK_BUFFER, GL.GL_READ_ONLY)
    buf = (GL.GLubyte * (size * size * 4)).from_address(ptr)
    frame = np.frombuffer(buf, np.uint8).reshape(size, size, 4)[::-1, :, :3].copy()
    GL.glUnmapBuffer(GL.GL_PIXEL_PACK_BUFFER)
    return frame


def render_variant(name: str, size: int, states: list[np.ndarray]) -> dict:
    """Render ``states`` with one variant; {wall_ms, cpu_ms, sha256 of all frames}."""
    import mujoco
    from OpenGL import GL

    from singingbot.sim.hobbs import load_mjmodel
    from singingbot.sim.render import OffscreenRenderer

    model = load_mjmodel()
    if name == "offscreen_at_size":
        model.vis.global_.offwidth = model.vis.global_.offheight = size
    data = mujoco.MjData(model)
    # baseline: MuJoCo's own skybox; sky_fill: the renderer's flat fill of a one-colour skybox (its default)
    r = OffscreenRenderer(model, size, fill_plain_sky=name == "sky_fill")
    digest = hashlib.sha256()
    rgba = np.empty((size, size, 4), np.uint8)
    pbo = _pack_buffers(size) if name == "pbo_readback" else None
    pending = None
    wall = cpu = 0.0
    for i, q in enumerate(states):
        data.qpos[:] = q
        mujoco.mj_forward(model, data)
        t0, c0 = time.perf_counter(), process_cpu_seconds()
        r.update_scene(data)
        if name == "sky_fill":
            frame = r.draw()
        else:
            mujoco.mjr_render(r._rect, r._scene, r._con)
            frame = None
        if name in ("baseline", "offscreen_at_size"):
            mujoco.mjr_readPixels(r._rgb, None, r._rect, r._con)
            frame = np.flipud(r._rgb).copy()
        elif name == "no_finish_flip_view":  # the flip as a view, copied by the encoder's conversion instead
            mujoco.mjr_readPixels(r._rgb, None, r._rect, r._con)
            frame = np.ascontiguousarray(r._rgb[::-1])
        elif name == "rgba_readback":
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, r._con.offFBO)
            GL.glReadPixels(0, 0, size, size, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE, rgba)
            frame = rgba[::-1, :, :3].copy()
        elif name == "pbo_readback":  # read frame i into a PBO, map frame i - 1 (one frame late)
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, r._con.offFBO)
            GL.glBindBuffer(GL.GL_PIXEL_PACK_BUFFER, pbo[i % 2])
            GL.glReadPixels(0, 0, size, size, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE, 0)
            if pending is not None:
                frame = _mapped_frame(pbo[pending], size)
            GL.glBindBuffer(GL.GL_PIXEL_PACK_BUFFER, 0)
            pending = i % 2
        if i >= WARMUP:
            wall += time.perf_counter() - t0
            cpu += process_cpu_seconds() - c0
        if frame is not None:
            digest.update(frame.tobytes())
    if pending is not None:  # the last frame
        digest.update(_mapped_frame(pbo[pending], size).tobytes())
        GL.glBindBuffer(GL.GL_PIXEL_PACK_BUFFER, 0)
    r.close()
    n = len(states) - WARMUP
    return {"wall_ms": 1000 * wall / n, "cpu_ms": 1000 * cpu / n, "sha256": digest.hexdigest()[:16]}


def encode_variant(name: str, frames: list[np.ndarray], tmp: Path) -> dict:
    """Encode ``frames`` (30 fps) with one encoder setting; {wall_ms, cpu_ms, sha256 of the decoded frames, kB}."""
    import av

    size = frames[0].shape[0]
    path = tmp / f"{name}.mp4"
    t0, c0 = time.perf_counter(), process_cpu_seconds()
    with av.open(str(path), "w") as container:
        stream = container.add_stream("libx264", rate=30)
        stream.width = stream.height = size
        stream.pix_fmt = "yuv420p"
        stream.options = {"crf": "20", "preset": "ultrafast"}
        if name.startswith("threads_"):
            stream.codec_context.thread_count = int(name.split("_")[1])
        fmt = "rgb24"
        for f in frames:
            vf = av.VideoFrame.from_ndarray(f, format=fmt)
            for p in stream.encode(vf):
                container.mux(p)
        for p in stream.encode(None):
            container.mux(p)
    wall, cpu = time.perf_counter() - t0, process_cpu_seconds() - c0
    digest = hashlib.sha256()
    with av.open(str(path)) as c:
        for fr in c.decode(video=0):
            digest.update(fr.to_ndarray(format="rgb24").tobytes())
    n = len(frames)
    return {
        "wall_ms": 1000 * wall / n,
        "cpu_ms": 1000 * cpu / n,
        "sha256": digest.hexdigest()[:16],
        "kB": path.stat().st_size / 1000,
    }


def _child(variant: str, env_value: str | None, args: argparse.Namespace) -> dict:
    env = {k: v for k, v in os.environ.items() if k != "LP_NUM_THREADS"}
    if env_value is not None:
        env["LP_NUM_THREADS"] = env_value
    cmd = [sys.executable, __file__, "--child", "baseline", "--size", str(args.size), "--frames", str(args.frames)]
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def _medians(runs: dict[str, list[dict]], reference: str) -> list[tuple[str, float, float, bool]]:
    """Per variant: (name, median wall ms, median CPU ms, same output as ``reference``'s first run)."""
    base = runs[reference][0]["sha256"]
    return [
        (
            name,
            statistics.median(r["wall_ms"] for r in rs),
            statistics.median(r["cpu_ms"] for r in rs),
            rs[0]["sha256"] == base,
        )
        for name, rs in runs.items()
    ]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=256)
    parser.add_argument("--frames", type=int, default=90)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--child", default=None, help=argparse.SUPPRESS)
    args = parser.parse_args()
    states = _states(args.frames)
    if args.child:
        print(json.dumps(render_variant(args.child, args.size, states)))
        return 0
    runs: dict[str, list[dict]] = {}
    loads = [os.getloadavg()[0]]
    for _ in range(args.repeat):
        for name in RENDER_VARIANTS:
            runs.setdefault(name, []).append(render_variant(name, args.size, states))
        for name, value in THREAD_VARIANTS.items():
            runs.setdefault(name, []).append(_child(name, value, args))
        loads.append(os.getloadavg()[0])
    print(
        f"bench_render: {args.frames} frames at {args.size} px, {args.repeat} interleaved runs, "
        f"load average {min(loads):.1f}-{max(loads):.1f}; per frame, medians"
    )
    for name, wall, cpu, same in _medians(runs, "baseline"):
        verdict = "byte-identical" if same else "DIFFERENT frames"
        print(f"  render {name:22s} GL thread {wall:6.2f} ms, process CPU {cpu:6.2f} ms, {verdict}")
    # encoder variants on the baseline frames
    import mujoco

    from singingbot.sim.hobbs import load_mjmodel
    from singingbot.sim.render import OffscreenRenderer

    model = load_mjmodel()
    data = mujoco.MjData(model)
    r = OffscreenRenderer(model, args.size)
    frames = []
    for q in states:
        data.qpos[:] = q
        mujoco.mj_forward(model, data)
        frames.append(r.render(data))
    r.close()
    enc: dict[str, list[dict]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeat):
            for name in ("default_threads", "threads_1", "threads_2"):
                enc.setdefault(name, []).append(encode_variant(name, frames, Path(tmp)))
    for name, wall, cpu, same in _medians(enc, "default_threads"):
        verdict = "same decoded frames" if same else "DIFFERENT decoded frames"
        print(f"  encode {name:22s} {wall:6.2f} ms wall, CPU {cpu:6.2f} ms, {enc[name][0]['kB']:.0f} kB, {verdict}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
