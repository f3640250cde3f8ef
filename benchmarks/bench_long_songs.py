"""Long songs: peak memory (RSS) and wall time of ``drive``, ``play``, ``extract`` and ``eval`` for 1, 5 and 10
minutes of song.

Usage: ``python benchmarks/bench_long_songs.py [--minutes 1 5 10] [--commands drive play extract eval]``.
Each command runs as its own process under ``/usr/bin/time`` (peak RSS of that process and its children as
GNU time reports it, wall seconds). Prints one row per command and length, and the growth of peak RSS from
the shortest to the longest song next to the size of the tracks the command must hold (a 30 fps
BlendshapeTrack is 55 float64 a frame: 0.8 MB a minute; a MotorTrack 32: 0.46 MB a minute). No assertions:
the target is that peak RSS does not grow with the song beyond the tracks (frames are streamed, never a whole
video in memory).

Inputs are made here: a sung-like tone (220-330 Hz with pauses) as a 16 kHz WAV, and a 25 fps 160x160 video of
the astronaut photo (scikit-image, public domain) swaying, with that song muxed (for ``extract`` and ``eval``).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
TRACK_MB_PER_MIN = {"drive": 0.8, "play": 0.8 + 2 * 0.46, "extract": 0.8, "eval": 0.8}


def make_song(path: Path, minutes: float, sr: int = 16000) -> Path:
    from singingbot.io.audio import write_wav

    n = int(minutes * 60 * sr)
    t = np.arange(n) / sr
    f = 220 + 110 * (np.floor(t / 0.5) % 2)
    x = 0.3 * np.sin(2 * np.pi * np.cumsum(f) / sr) * (np.sin(2 * np.pi * 0.7 * t) > -0.3)
    write_wav(path, x.astype(np.float32), sr)
    return path


def make_video(path: Path, song: Path, minutes: float, *, fps: int = 25, size: int = 160) -> Path:
    from skimage import data
    from skimage.transform import resize

    from singingbot.io.video import Mp4Writer

    img = data.astronaut()[:300, 80:380]
    loop = []
    for k in range(50):
        crop = np.roll(img, int(round(6 * np.sin(2 * np.pi * k / 50))), axis=1)
        loop.append((resize(crop, (size, size), anti_aliasing=True) * 255).astype(np.uint8))
    with Mp4Writer(path, fps, size, size, audio=song) as w:
        for k in range(int(minutes * 60 * fps)):
            w.write(loop[k % len(loop)])
    return path


def measure(argv: list[str], cwd: Path) -> tuple[float, float, int]:
    """(peak RSS MB, wall s, exit code) of ``python -m singingbot.cli *argv``."""
    report = cwd / "time.txt"
    env = dict(os.environ, PYTHONPATH=str(ROOT), MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    cmd = ["/usr/bin/time", "-o", str(report), "-f", "%M %e", sys.executable, "-m", "singingbot.cli", *argv, "-q"]
    done = subprocess.run(cmd, cwd=cwd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    rss_kb, wall = report.read_text().split()[-2:]
    if done.returncode:
        print(f"  {argv[0]} exit {done.returncode}: {done.stderr.strip().splitlines()[-1:]}", file=sys.stderr)
    return int(rss_kb) / 1024, float(wall), done.returncode


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--minutes", type=float, nargs="+", default=[1, 5, 10])
    parser.add_argument("--commands", nargs="+", default=["drive", "play", "extract", "eval"])
    args = parser.parse_args()
    rows: dict[str, list[tuple[float, float, float]]] = {c: [] for c in args.commands}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for minutes in args.minutes:
            song = make_song(folder / f"song{minutes:g}.wav", minutes)
            video = None
            if {"extract", "eval"} & set(args.commands):
                video = make_video(folder / f"face{minutes:g}.mp4", song, minutes)
            argvs = {
                "drive": ["drive", str(song), "-o", "t.csv"],
                "play": ["play", str(song), "-o", "robot.mp4", "--size", "64"],
                "extract": ["extract", str(video), "-o", "x.csv"],
                "eval": ["eval", str(video), "--audio", str(song), "--json", "e.json"],
            }
            for command in args.commands:
                rss, wall, rc = measure(argvs[command], folder)
                rows[command].append((minutes, rss, wall))
                print(
                    f"{command:8s} {minutes:5g} min  peak RSS {rss:7.1f} MB  wall {wall:7.1f} s  exit {rc}", flush=True
                )
            for p in (song, video):
                if p is not None:
                    p.unlink()
    print()
    for command, values in rows.items():
        if len(values) > 1:
            (m0, r0, _), (m1, r1, _) = values[0], values[-1]
            tracks = TRACK_MB_PER_MIN[command] * (m1 - m0)
            print(
                f"{command:8s} peak RSS {r0:.1f} -> {r1:.1f} MB from {m0:g} to {m1:g} min (+{r1 - r0:.1f} MB; "
                f"the tracks alone: +{tracks:.1f} MB)"
            )
    print(f"load average at the end: {' '.join(f'{x:.2f}' for x in os.getloadavg())} (2 shared cores)")


if __name__ == "__main__":
    main()
