"""Real-time factor of `play` (physics + render + encode) at 256 and 512 px, per-stage split, peak memory.

Usage: MUJOCO_GL=egl python benchmarks/bench_sim.py [--seconds 30] [--sizes 256 512] [--song SONG.wav]

The command track moves all 32 actuators (smooth random walks within each servo's range and slew
limit), so the numbers hold for a fully active face. Prints one line per size; nothing is asserted.
The machine's load average is printed too: on a shared machine other processes slow every stage.
"""

import argparse
import os
import resource
import sys
import tempfile
from pathlib import Path

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

from singingbot.io.audio import write_wav  # noqa: E402
from singingbot.robot import load_robot_config  # noqa: E402
from singingbot.sim.playback import play  # noqa: E402
from singingbot.tracks import MotorTrack  # noqa: E402


def busy_track(seconds: float, fps: float, seed: int = 0) -> MotorTrack:
    """All 32 motors moving: low-passed noise around rest, clipped to [0, 1] and slew-limited."""
    robot = load_robot_config()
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


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=30.0)
    parser.add_argument("--sizes", type=int, nargs="+", default=[256, 512])
    parser.add_argument("--fps", type=float, default=30.0)
    parser.add_argument("--song", type=Path, default=None, help="default: a synthetic tone of --seconds")
    args = parser.parse_args()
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
            f"{os.cpu_count()} CPUs, MUJOCO_GL={os.environ['MUJOCO_GL']}"
        )
        for size in args.sizes:
            result = play(song, track, Path(tmp) / f"robot_{size}.mp4", size=size, quiet=True)
            s = result.seconds
            per = {k: 1000 * s[k] / result.n_frames for k in ("physics", "render", "encode")}
            wall = 1000 * s["total"] / result.n_frames
            print(
                f"  {size:4d} px: {result.realtime_factor:.2f}x real time ({s['total']:.1f} s wall, {wall:.1f} ms/frame "
                f"incl. setup) | busy per frame (overlapped in 3 threads): physics {per['physics']:.1f} ms "
                f"({result.n_frames and 1000 * s['physics'] / result.n_frames / 4:.2f} ms/step), render {per['render']:.1f} ms, "
                f"encode {per['encode']:.1f} ms | tracking RMS {result.report.rms_error.mean():.3f} | "
                f"load average {os.getloadavg()[0]:.1f}"
            )
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"  peak memory (max RSS): {peak_mb:.0f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
