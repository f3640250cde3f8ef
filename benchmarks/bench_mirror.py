"""Benchmark ``singingbot mirror --stream VIDEO --robot sim --record OUT.mp4`` in real time.

Renders a face video of the sim head (jaw cycles, ``--seconds`` long, 30 fps, 256 px, a tone as audio),
then runs the mirror on it as a child process and prints: the live loop's wall time against the video's
length (target: within 5 %), the latency from frame arrival to command sent (p50 / p99 / max; target p99
< 50 ms), frames dropped, the whole command's wall time (start-up and the recording's render included),
the jaw correlation between the input video and the recording, MediaPipe's own per-frame time on the same
frames (to show how much of the latency is the detector) and the load average before and after.

    MUJOCO_GL=egl nice -n 5 python benchmarks/bench_mirror.py [--seconds 20] [--out out/bench_mirror]
"""

import argparse
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import soundfile as sf

FPS = 30.0


def render_input(folder: Path, seconds: float) -> Path:
    from singingbot.robot import MOTOR_INDEX, load_robot_config
    from singingbot.sim.play import play
    from singingbot.tracks import MotorTrack

    video = folder / f"jaw_{seconds:g}s.mp4"
    if video.exists():
        return video
    rest = load_robot_config().rest
    n = int(seconds * FPS)
    t = np.arange(n) / FPS
    values = np.tile(rest, (n, 1))
    jaw = MOTOR_INDEX["jaw_open"]
    values[:, jaw] = rest[jaw] + 0.7 * (0.5 - 0.5 * np.cos(2 * np.pi * 0.8 * t)) * (
        0.6 + 0.4 * np.sin(2 * np.pi * 0.3 * t)
    )
    sr = 16000
    song = folder / "tone.wav"
    sf.write(song, (0.2 * np.sin(2 * np.pi * 220 * np.arange(int(seconds * sr)) / sr)).astype(np.float32), sr)
    play(song, MotorTrack(values, FPS), video, quiet=True)
    return video


def detector_ms(video: Path, n: int = 150) -> tuple[float, float]:
    from singingbot.io.video import iter_frames
    from singingbot.sources.face_extractor import FaceExtractor

    frames = [rgb for _, (_, rgb) in zip(range(n), iter_frames(video), strict=False)]
    times = []
    with FaceExtractor() as ex:
        ex.detect(frames[0], 0)
        for i, rgb in enumerate(frames):
            t0 = time.perf_counter()
            ex.detect(rgb, (i + 1) * 33)
            times.append(time.perf_counter() - t0)
    ms = np.array(times) * 1000
    return float(np.percentile(ms, 50)), float(np.percentile(ms, 99))


def jaw_correlation(a: Path, b: Path) -> tuple[float, tuple[float, int]]:
    from singingbot.sources import extract_video

    x = extract_video(a, quiet=True).channel("jawOpen")
    y = extract_video(b, quiet=True).channel("jawOpen")
    n = min(len(x), len(y))
    best = max(((float(np.corrcoef(x[: n - k], y[k:n])[0, 1]), k) for k in range(0, 16)), key=lambda p: p[0])
    return float(np.corrcoef(x[:n], y[:n])[0, 1]), best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--out", type=Path, default=Path("out/bench_mirror"))
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    video = render_input(args.out, args.seconds)
    record = args.out / "mirror.mp4"
    load_before = os.getloadavg()
    cmd = [sys.executable, "-m", "singingbot.cli", "mirror", "--stream", str(video), "--robot", "sim",
           "--record", str(record), "--audio-out", "none"]  # fmt: skip
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, SINGINGBOT_QUIET="1"))
    total = time.perf_counter() - t0
    load_after = os.getloadavg()
    err = proc.stderr.replace("\r", "\n")
    if proc.returncode != 0:
        sys.exit(f"mirror failed ({proc.returncode}): {err.strip().splitlines()[-1]}")
    m = re.search(r"(\d+) frames processed of (\d+) arrived, (\d+) dropped; ([\d.]+) s wall for ([\d.]+) s", err)
    lat = re.search(r"p50 ([\d.]+) ms, p99 ([\d.]+) ms, max ([\d.]+) ms", err)
    processed, arrived, dropped = (int(v) for v in m.groups()[:3])
    loop_s, source_s = float(m.group(4)), float(m.group(5))
    p50, p99, pmax = (float(v) for v in lat.groups())
    trips = re.search(r"watchdog trips (\d+)", err)
    det50, det99 = detector_ms(video)
    r0, lag = jaw_correlation(video, record)
    print(f"input: {video} ({args.seconds:g} s, {arrived} frames at {FPS:g} fps, 256 px)")
    print(
        f"live loop wall {loop_s:.2f} s for {source_s:.2f} s of video ({100 * (loop_s - source_s) / source_s:+.1f} %)"
    )
    print(f"whole command {total:.1f} s (start-up, the ramp to rest and rendering the recording included)")
    print(f"latency frame arrival -> command sent: p50 {p50:.1f} ms, p99 {p99:.1f} ms, max {pmax:.1f} ms")
    print(f"frames: {processed} processed, {dropped} dropped of {arrived} ({100 * dropped / arrived:.1f} %)")
    if trips:
        print(f"watchdog trips (no command for 0.25 s): {trips.group(1)}")
    print(f"MediaPipe alone on the same frames, same run: p50 {det50:.1f} ms, p99 {det99:.1f} ms per frame")
    print(f"jaw correlation input vs recording: {r0:.3f} at lag 0; best {lag[0]:.3f} at lag {lag[1]} frames")
    print(f"load average before {load_before[0]:.2f}, after {load_after[0]:.2f} (1 min; {os.cpu_count()} cores)")


if __name__ == "__main__":
    main()
