"""Real-time factor of `play` (physics + render + encode) at 256 and 512 px, per-stage split, peak memory.

Usage: MUJOCO_GL=egl python benchmarks/bench_sim.py [--seconds 30] [--sizes 256 512] [--song SONG.wav]
       [--before DIR] [--before-mujoco MJDIR] [--repeat 3]

The command track moves all 32 actuators (smooth random walks within each servo's range and slew
limit), so the numbers hold for a fully active face. Prints one line per size; nothing is asserted.
The machine's load average is printed too: on a shared machine other processes slow every stage.

``--before DIR`` compares with another checkout of the project (e.g. ``git archive main | tar -x -C DIR``):
both run as child processes, interleaved (before, after, before, after, ...) ``--repeat`` times, and the
medians and the after/before ratio per size are printed, so a loaded machine slows both sides alike.
``--before-mujoco MJDIR`` puts a folder holding another ``mujoco`` (``pip install --no-deps --target MJDIR
mujoco==4.0.0 mujoco-core==4.0.0``) first on the before side's ``PYTHONPATH``; without ``--before`` both sides
run this checkout, so the ratio is the engine's alone.
"""

import argparse
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import mujoco
import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

from singingbot.io.audio import write_wav  # noqa: E402
from singingbot.motor_layout import load_motor_layout  # noqa: E402
from singingbot.sim.hobbs import substeps_for  # noqa: E402
from singingbot.sim.playback import play  # noqa: E402
from singingbot.tracks import MotorTrack  # noqa: E402


def busy_track(seconds: float, fps: float, seed: int = 0) -> MotorTrack:
    """All 32 motors moving: low-passed noise around rest, clipped to [0, 1] and slew-limited."""
    robot = load_motor_layout()
    rng = np.random.default_rng(seed)
    n = int(seconds * fps)
    noise = rng.normal(size=(n, 32))
    kernel = np.hanning(9)
    kernel /= kernel.sum()
    smooth = np.stack([np.convolve(noise[:, j], kernel, mode="same") for j in range(32)], axis=1)
    values = np.clip(robot.rest + 0.8 * smooth, 0, 1)
    step = robot.max_slew_per_s / fps
    for i in range(1, n):
        values[i] = values[i - 1] + np.clip(values[i] - values[i - 1], -step, step)
    return MotorTrack(values, fps)


versions: dict[tuple[str, str], str] = {}
LINE = re.compile(r"(\d+) px: ([\d.]+)x real time.*physics ([\d.]+) ms .*render ([\d.]+) ms, encode ([\d.]+) ms")


def _child(src: Path, args: argparse.Namespace, mujoco_dir: Path | None = None) -> dict[int, tuple[float, ...]]:
    """Run ``src``'s bench_sim.py once in a child process; {size: (x real time, physics, render, encode ms)}."""
    cmd = [sys.executable, str(src / "benchmarks" / "bench_sim.py"), "--seconds", str(args.seconds), "--sizes"]
    cmd += [str(s) for s in args.sizes]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(str(p) for p in (mujoco_dir, src) if p is not None))
    out = subprocess.run(cmd, cwd=src, env=env, capture_output=True, text=True, check=True).stdout
    version = re.search(r"MuJoCo (\S+)", out)
    versions[str(src), str(mujoco_dir)] = version[1] if version else "?"
    return {int(m[1]): tuple(float(x) for x in m.groups()[1:]) for m in LINE.finditer(out)}


def compare(args: argparse.Namespace) -> int:
    """Interleaved before/after runs of two checkouts; medians and ratios per size."""
    after_src = Path(__file__).resolve().parents[1]
    before_src = args.before or after_src
    runs: dict[str, list[dict[int, tuple[float, ...]]]] = {"before": [], "after": []}
    loads = []
    for _ in range(args.repeat):
        for side, src, mj in (("before", before_src, args.before_mujoco), ("after", after_src, None)):
            loads.append(os.getloadavg()[0])
            runs[side].append(_child(Path(src), args, mj))
    loads.append(os.getloadavg()[0])
    print(
        f"bench_sim --before {before_src} --before-mujoco {args.before_mujoco} (MuJoCo {' / '.join(versions.values())}): "
        f"{args.repeat} interleaved runs per side, {args.seconds:g} s track, "
        f"load average {min(loads):.1f}-{max(loads):.1f}"
    )
    for size in args.sizes:
        med = {side: [statistics.median(r[size][k] for r in rs) for k in range(4)] for side, rs in runs.items() if rs}
        for side in ("before", "after"):
            x, phys, rend, enc = med[side]
            print(
                f"  {size:4d} px {side:6s}: {x:.2f}x real time (median), physics {phys:.1f} ms/frame, render "
                f"{rend:.1f}, encode {enc:.1f} (physics / render {phys / max(rend, 1e-9):.2f})"
            )
        print(
            f"  {size:4d} px after / before: real-time factor x{med['after'][0] / med['before'][0]:.2f}, "
            f"physics ms/frame x{med['after'][1] / med['before'][1]:.2f}, encode x{med['after'][3] / med['before'][3]:.2f}"
        )
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=30.0)
    parser.add_argument("--sizes", type=int, nargs="+", default=[256, 512])
    parser.add_argument("--fps", type=float, default=30.0)
    parser.add_argument("--song", type=Path, default=None, help="default: a synthetic tone of --seconds")
    parser.add_argument("--before", type=Path, default=None, help="another checkout to compare with (see above)")
    parser.add_argument("--before-mujoco", type=Path, default=None, help="another mujoco for the before side")
    parser.add_argument("--repeat", type=int, default=3, help="interleaved runs per side with --before")
    args = parser.parse_args()
    if args.before is not None or args.before_mujoco is not None:
        return compare(args)
    with tempfile.TemporaryDirectory() as tmp:
        song = args.song
        if song is None:
            sr = 16000
            t = np.arange(int(args.seconds * sr)) / sr
            song = Path(tmp) / "tone.wav"
            write_wav(song, (0.2 * np.sin(2 * np.pi * 220 * t)).astype(np.float32), sr)
        track = busy_track(args.seconds, args.fps)
        print(
            f"bench_sim: {track.duration:.0f} s track at {args.fps:g} fps, all 32 actuators moving, "
            f"{os.cpu_count()} CPUs, MUJOCO_GL={os.environ['MUJOCO_GL']}, MuJoCo {mujoco.__version__}"
        )
        for size in args.sizes:
            result = play(song, track, Path(tmp) / f"robot_{size}.mp4", size=size, quiet=True)
            s = result.seconds
            per = {k: 1000 * s[k] / result.n_frames for k in ("physics", "render", "encode")}
            wall = 1000 * s["total"] / result.n_frames
            print(
                f"  {size:4d} px: {result.realtime_factor:.2f}x real time ({s['total']:.1f} s wall, {wall:.1f} ms/frame "
                f"incl. setup) | busy per frame (overlapped in 3 threads): physics {per['physics']:.1f} ms "
                f"({1000 * s['physics'] / result.n_frames / substeps_for(args.fps)[0]:.2f} ms/step), render {per['render']:.1f} ms, "
                f"encode {per['encode']:.1f} ms (physics / render {per['physics'] / max(per['render'], 1e-9):.2f}) | tracking RMS {result.report.rms_error.mean():.3f} | "
                f"load average {os.getloadavg()[0]:.1f}"
            )
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"  peak memory (max RSS): {peak_mb:.0f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
