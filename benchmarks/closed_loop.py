"""Closed-loop fidelity on the sim: hand-made vs calibrated mapping, without vs with latency compensation.

For each variant the driving track (default ``singingbot/data/assets/demo_track.csv``: jaw, smile, blink, brow,
head turn) is mapped, played on the MuJoCo head, read back by the same extractor, and compared per
channel (Pearson r at the best lag, and that lag in frames: the robot's latency as perceived), and by
the amplitude error: mean |perceived - driving| at the best lag (r ignores gain; calibration is about gain).

Run: ``MUJOCO_GL=egl python benchmarks/closed_loop.py [--calibrated singingbot/data/configs/bs2action_calibrated.yaml]``
"""

import argparse
import json
import tempfile
from pathlib import Path

import numpy as np

from singingbot.mapping import load_mapping, retarget
from singingbot.metrics import evaluate
from singingbot.paths import assets_dir
from singingbot.sim import play_song
from singingbot.sources import extract_video
from singingbot.tracks import read_blendshape_csv

CHANNELS = ("jawOpen", "mouthSmileLeft", "mouthSmileRight", "eyeBlinkLeft", "eyeBlinkRight", "browInnerUp")


def amplitude_error(driving, perceived, channel: str, max_lag: int = 3) -> float:
    """Mean |perceived - driving| of one channel at the best lag within +-max_lag frames."""
    a, b = driving.channel(channel), perceived.channel(channel)
    n = min(len(a), len(b))
    errs = []
    for lag in range(-max_lag, max_lag + 1):
        lo, hi = max(0, -lag), min(n, n - lag)
        errs.append(float(np.mean(np.abs(b[lo + lag : hi + lag] - a[lo:hi]))))
    return min(errs)


def fidelity(track, config, compensate: bool, song: Path, work: Path, name: str) -> dict:
    """Pearson fidelity from ``singingbot eval`` plus the amplitude error of each channel."""
    motors = retarget(track, config=load_mapping(config), compensate_latency=compensate)
    video = work / f"{name}.mp4"
    play_song(song, motors, video, size=256, quiet=True)
    result = evaluate(video, song, track=track, metrics=("fidelity",)).to_dict()["fidelity"]
    perceived = extract_video(video, fps=track.fps, quiet=True)
    result["amplitude_mae"] = {c: amplitude_error(track, perceived, c) for c in CHANNELS}
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--track", type=Path, default=assets_dir() / "demo_track.csv")
    parser.add_argument("--song", type=Path, default=assets_dir() / "default_song.wav")
    parser.add_argument("--calibrated", type=Path, default=None, help="a calibrated mapping to compare")
    parser.add_argument("--json", type=Path, default=None, help="also write the figures here")
    args = parser.parse_args()
    track = read_blendshape_csv(args.track)
    variants = [("hand-made, no compensation", None, False), ("hand-made, latency compensated", None, True)]
    if args.calibrated:
        variants += [
            ("calibrated, no compensation", args.calibrated, False),
            ("calibrated, compensated", args.calibrated, True),
        ]
    table = {}
    with tempfile.TemporaryDirectory() as tmp:
        for i, (name, config, compensate) in enumerate(variants):
            table[name] = fidelity(track, config, compensate, args.song, Path(tmp), f"v{i}")
    header = "| variant | " + " | ".join(f"{c} r (lag)" for c in CHANNELS) + " | mean r |"
    print(header)
    print("|---" * (len(CHANNELS) + 2) + "|")
    for name, fid in table.items():
        cells = []
        for c in CHANNELS:
            ch = fid["channels"].get(c, {})
            cells.append("undefined" if ch.get("r") is None else f"{ch['r']:.3f} ({ch['lag_frames']:+d})")
        mean = fid.get("mean_r")
        print(f"| {name} | " + " | ".join(cells) + (f" | {mean:.3f} |" if mean is not None else " | - |"))
    print()
    print("| variant | " + " | ".join(f"{c} amplitude MAE" for c in CHANNELS) + " | mean |")
    print("|---" * (len(CHANNELS) + 2) + "|")
    for name, fid in table.items():
        errs = [fid["amplitude_mae"][c] for c in CHANNELS]
        print(f"| {name} | " + " | ".join(f"{e:.3f}" for e in errs) + f" | {np.mean(errs):.3f} |")
    if args.json:
        args.json.write_text(json.dumps(table, indent=1))


if __name__ == "__main__":
    main()
