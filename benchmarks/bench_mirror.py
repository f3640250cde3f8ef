"""Benchmark ``singingbot mirror --stream VIDEO --robot sim --record OUT.mp4`` in real time.

Renders a face video of the sim head (jaw cycles, ``--seconds`` long, 30 fps, 256 px, a tone as audio),
then runs the mirror on it as a child process, once on the sim with ``--record`` and once on a null plug-in
robot (no physics competing for the cores), once on the sim with ``--realtime-priority``, and prints: the live loop's wall time against the video's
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
    from singingbot.motor_layout import default_layout, load_motor_layout
    from singingbot.sim.playback import play
    from singingbot.tracks import MotorTrack

    video = folder / f"jaw_{seconds:g}s.mp4"
    if video.exists():
        return video
    rest = load_motor_layout().rest
    n = int(seconds * FPS)
    t = np.arange(n) / FPS
    values = np.tile(rest, (n, 1))
    jaw = default_layout().motor_index["jaw_open"]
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


NULL_ROBOT = """
class NullRobot:
    \"\"\"A plug-in robot that takes commands and does nothing (no physics competing for the cores).\"\"\"
    def connect(self): pass
    def send_action(self, command): return command
    def get_observation(self): return {}
    def disconnect(self): pass
"""


def run_mirror_cli(video: Path, robot: str, extra: list[str], env: dict) -> tuple[dict, float]:
    cmd = [sys.executable, "-m", "singingbot.cli", "mirror", "--stream", str(video), "--robot", robot,
           "--audio-out", "none", *extra]  # fmt: skip
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, env=dict(env, SINGINGBOT_QUIET="1"))
    total = time.perf_counter() - t0
    err = proc.stderr.replace("\r", "\n")
    if proc.returncode != 0:
        sys.exit(f"mirror failed ({proc.returncode}): {err.strip().splitlines()[-1]}")
    m = re.search(r"(\d+) frames processed of (\d+) arrived, (\d+) dropped; ([\d.]+) s wall for ([\d.]+) s", err)
    lat = re.search(r"p50 ([\d.]+) ms, p99 ([\d.]+) ms, max ([\d.]+) ms", err)
    trips = re.search(r"watchdog trips (\d+)", err)
    missed = re.search(r"physics missed (\d+) frame slots", err)
    out = dict(zip(("processed", "arrived", "dropped"), (int(v) for v in m.groups()[:3]), strict=True))
    out.update(loop_s=float(m.group(4)), source_s=float(m.group(5)), trips=int(trips.group(1)) if trips else 0)
    out.update(physics_missed=int(missed.group(1)) if missed else 0)
    out.update(zip(("p50", "p99", "max"), (float(v) for v in lat.groups()), strict=True))
    return out, total


def report(label: str, r: dict, total: float) -> None:
    rel = 100 * (r["loop_s"] - r["source_s"]) / r["source_s"]
    print(f"[{label}] live loop wall {r['loop_s']:.2f} s for {r['source_s']:.2f} s of video ({rel:+.1f} %); "
          f"whole command {total:.1f} s (start-up, ramp to rest and rendering the recording included)")  # fmt: skip
    print(f"[{label}] latency frame arrival -> command sent: p50 {r['p50']:.1f} ms, p99 {r['p99']:.1f} ms, "
          f"max {r['max']:.1f} ms")  # fmt: skip
    print(f"[{label}] frames: {r['processed']} processed, {r['dropped']} dropped of {r['arrived']} "
          f"({100 * r['dropped'] / r['arrived']:.1f} %); watchdog trips {r['trips']}; "
          f"sim physics missed {r['physics_missed']} frame slots")  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--out", type=Path, default=Path("out/bench_mirror"))
    ap.add_argument(
        "--repeat",
        type=int,
        default=0,
        metavar="N",
        help="then run sim + --record N more times and print the medians and each run's p99 (latency tails vary "
        "from run to run on a shared machine)",
    )
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    video = render_input(args.out, args.seconds)
    record = args.out / "mirror.mp4"
    (args.out / "bench_null_robot.py").write_text(NULL_ROBOT)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(args.out), os.environ.get("PYTHONPATH")])))
    load_before = os.getloadavg()
    sim, sim_total = run_mirror_cli(video, "sim", ["--record", str(record)], env)
    null, null_total = run_mirror_cli(video, "bench_null_robot:NullRobot", [], env)
    fifo, fifo_total = run_mirror_cli(video, "sim", ["--realtime-priority"], env)
    load_after = os.getloadavg()
    det50, det99 = detector_ms(video)
    r0, (best, lag) = jaw_correlation(video, record)
    print(f"input: {video} ({args.seconds:g} s, {sim['arrived']} frames at {FPS:g} fps, 256 px)")
    report("sim + --record", sim, sim_total)
    report("null robot", null, null_total)
    report("sim, --realtime-priority", fifo, fifo_total)
    print(f"MediaPipe alone on the same frames, same run: p50 {det50:.1f} ms, p99 {det99:.1f} ms per frame")
    print(f"jaw correlation input vs recording: {r0:.3f} at lag 0; best {best:.3f} at lag {lag} frames")
    print(f"load average before {load_before[0]:.2f}, after {load_after[0]:.2f} (1 min; {os.cpu_count()} cores)")
    if args.repeat > 0:
        repeat_sim_record(video, record, env, args.repeat)


def repeat_sim_record(video: Path, record: Path, env: dict, repeat: int) -> None:
    """sim + --record ``repeat`` more times: the spread of p99 on this machine, and the medians."""
    rs = [run_mirror_cli(video, "sim", ["--record", str(record)], env)[0] for _ in range(repeat)]
    med = {k: float(np.median([r[k] for r in rs])) for k in ("p50", "p99", "max", "dropped", "physics_missed")}
    p99s = ", ".join(f"{r['p99']:.1f}" for r in rs)
    print(f"[sim + --record] median of {repeat} more runs: p50 {med['p50']:.1f} ms, p99 {med['p99']:.1f} ms "
          f"(each run: {p99s}), max {med['max']:.1f} ms, dropped {med['dropped']:.0f} frames, "
          f"sim physics missed {med['physics_missed']:.0f} frame slots; "
          f"load average after {os.getloadavg()[0]:.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
