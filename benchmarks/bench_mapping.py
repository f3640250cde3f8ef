"""Frames per second of smoothing + BS2Action mapping (incl. clip and slew limit) on one core.

Run: ``python benchmarks/bench_mapping.py [--minutes 10] [--repeats 20]``. Target: >= 1,000,000 frames/s
for a 10-minute 30 fps track (the robot needs 30).
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"  # one core, before numpy loads

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
from scipy.ndimage import gaussian_filter1d  # noqa: E402

from singingbot.mapping import limit_slew, load_mapping  # noqa: E402
from singingbot.smoothing import smooth_track  # noqa: E402
from singingbot.tracks import BlendshapeTrack  # noqa: E402


def singing_like_track(n_frames: int, fps: float, seed: int = 0) -> BlendshapeTrack:
    """Band-limited random expression (< ~4 Hz) with MediaPipe-like jitter on top."""
    rng = np.random.default_rng(seed)
    slow = gaussian_filter1d(rng.normal(0, 1, (n_frames, 52)), 0.08 * fps, axis=0)
    slow = 0.5 + 0.5 * np.tanh(3 * slow / slow.std())
    weights = np.clip(slow * rng.random(52) + rng.normal(0, 0.02, (n_frames, 52)), 0, 1)
    pose = gaussian_filter1d(rng.normal(0, 0.3, (n_frames, 3)), 0.3 * fps, axis=0)
    return BlendshapeTrack(weights, pose, fps)


def white_noise_track(n_frames: int, fps: float, seed: int = 0) -> BlendshapeTrack:
    """Worst case: every channel jumps every frame, so the slew limit binds everywhere."""
    rng = np.random.default_rng(seed)
    return BlendshapeTrack(rng.random((n_frames, 52)), rng.normal(0, 0.3, (n_frames, 3)), fps)


def best_time(func, repeats: int) -> float:
    func()  # warm-up
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        func()
        best = min(best, time.perf_counter() - t0)
    return best


def measure(track: BlendshapeTrack, repeats: int) -> dict[str, float]:
    """Frames/s of each stage and of the whole (smoothing + Eq. 3-4 + neck + clip + slew limit)."""
    mapper = load_mapping()
    smoothed = smooth_track(track)
    unlimited = mapper.unlimited(smoothed)
    robot = mapper.config.robot
    times = {
        "smoothing": best_time(lambda: smooth_track(track), repeats),
        "Eq. 3-4 + neck + clip": best_time(lambda: mapper.unlimited(smoothed), repeats),
        "slew limit": best_time(
            lambda: limit_slew(unlimited, track.fps, robot.max_slew_per_s, mapper.config.rest), repeats
        ),
        "all (smooth + map)": best_time(lambda: mapper.map(smooth_track(track)), repeats),
    }
    return {name: track.n_frames / t for name, t in times.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--minutes", type=float, default=10.0)
    parser.add_argument("--repeats", type=int, default=20)
    args = parser.parse_args()
    fps = 30.0
    n = int(args.minutes * 60 * fps)
    print(f"track: {args.minutes:g} min at {fps:g} fps = {n} frames, one core, best of {args.repeats}")
    for name, make in (("singing-like", singing_like_track), ("white noise (worst case)", white_noise_track)):
        print(f"  {name}:")
        for stage, rate in measure(make(n, fps), args.repeats).items():
            print(f"    {stage:24s} {rate:14,.0f} frames/s  ({rate / fps:,.0f}x real time)")


if __name__ == "__main__":
    main()
