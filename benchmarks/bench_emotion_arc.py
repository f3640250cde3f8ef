"""The emotional arc on songs we make: one melody, sung several ways, driven, and read back.

Usage::

    PYTHONPATH=$PWD python benchmarks/bench_emotion_arc.py [--judge] [--face-model PATH] [--out DIR] [--json FILE]
        [--only soft_low_slow,loud_high_fast]

Festival sings one melody (``MELODY`` / ``LYRICS``) as: soft-low-slow (-28 dBFS, 5 semitones down, 0.7x tempo),
loud-high-fast (-12 dBFS, 5 up, 1.4x) and the song corpus's four styles (tender, joyful, sad, powerful:
``singingbot.songs.styles``). Each is driven with the arc (``drive_audio``) and printed as:

- ``logged``: the valence-arousal of the style mix the driver logged (mean over frames);
- ``read back``: the style mix fitted back from the driven blendshapes (``benchmarking.arc_readback``);
- with ``--judge``: the driven track rendered on the ICT avatar (``singingbot.avatar3d``; the face model from
  ``--face-model`` or ``$SINGINGBOT_FACE_MODEL``), read by MediaPipe (``extract_video``) and judged by the
  default EDR emotion backend (``facs``): mean valence-arousal over the frames, for the arc driver and
  for the one-style driver (``arc=False``) of the same song.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
from pathlib import Path

import numpy as np

LYRICS = "the moon is bright and the night is long we sing a song of home"
MELODY = "C4:1 D4:1 E4:1 G4:2 E4:1 D4:1 C4:2 R:1 E4:1 G4:1 A4:1 G4:1 E4:1 D4:1 E4:1 C4:3"


def performances() -> dict:
    from singingbot.songs.styles import SINGING_STYLES, SingingStyle

    return {
        "soft_low_slow": SingingStyle("soft_low_slow", 0.7, -28.0, 0.8, -5.0, 0.0, 5.0, "major"),
        "loud_high_fast": SingingStyle("loud_high_fast", 1.4, -12.0, 1.2, 5.0, 0.0, 5.0, "major"),
        **{k: SINGING_STYLES[k] for k in ("tender", "joyful", "sad", "powerful")},
    }


def sing(out: Path, only: list[str] | None = None) -> dict[str, Path]:
    from singingbot.io.audio import write_wav
    from singingbot.songs.melody import Melody
    from singingbot.songs.synth import synthesize

    melody = Melody.parse(MELODY, bpm=100)
    songs = {}
    for name, style in performances().items():
        if only and name not in only:
            continue
        x, sr = synthesize(LYRICS, melody, style=style, engine="festival")
        songs[name] = out / f"{name}.wav"
        write_wav(songs[name], x, sr)
    return songs


def judge_va(track, song: Path, work: Path, face) -> tuple[float, float, int]:
    """Render ``track`` on the ICT avatar, read it with MediaPipe, judge it: (valence, arousal, frames)."""
    from singingbot.avatar3d.video import render_avatar_video
    from singingbot.metrics.emotion_recognition.registry import open_backend
    from singingbot.sources import extract_video

    video = work / f"{song.stem}-{track.metadata['style']}-{'arc' if track.metadata['emotion_arc'] else 'one'}.mp4"
    render_avatar_video(track, video, song=song, face=face, identity=0, size=256, fps=track.fps, quiet=True)
    seen = extract_video(video, quiet=True)
    frames = open_backend("facs").predict_clip(seen.weights, seen.times)
    va = np.array([(f.valence, f.arousal) for f in frames if f is not None])
    return float(va[:, 0].mean()), float(va[:, 1].mean()), len(va)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, help="folder for the songs and videos (default: temporary)")
    ap.add_argument("--judge", action="store_true", help="also render, extract and judge (needs the ICT face model)")
    ap.add_argument("--face-model", type=Path, default=None)
    ap.add_argument("--json", type=Path)
    ap.add_argument("--only", default="", help="comma-separated performances to run (default: all)")
    args = ap.parse_args(argv)
    from singingbot.benchmarking.arc_readback import drive_and_read_back
    from singingbot.sources import drive_audio

    out = args.out or Path(tempfile.mkdtemp(prefix="singingbot-arc-"))
    out.mkdir(parents=True, exist_ok=True)
    face = None
    if args.judge:
        from singingbot.avatar3d.face_model import load_face_model

        face = load_face_model(args.face_model or os.environ.get("SINGINGBOT_FACE_MODEL"))
    rows = {}
    only = [k.strip() for k in args.only.split(",") if k.strip()]
    unknown = sorted(set(only) - set(performances()))
    if unknown:
        ap.error(f"unknown performance(s) {', '.join(unknown)}; choose from {', '.join(performances())}")
    for name, song in sing(out, only).items():
        got = drive_and_read_back(song)
        row = {
            "logged_va": got["logged_va"],
            "readback_va": got["readback_va"],
            "logged_mix": got["logged_mix"],
            "phrases": [(p["start"], p["end"], p["valence"], p["arousal"]) for p in got["phrases"]],
        }
        line = (
            f"{name:15s} logged V {got['logged_va'][0]:+.2f} A {got['logged_va'][1]:+.2f} | read back "
            f"V {got['readback_va'][0]:+.2f} A {got['readback_va'][1]:+.2f}"
        )
        if face is not None:
            v, a, n = judge_va(got["track"], song, out, face)
            one = drive_audio(song, arc=False, quiet=True)
            v1, a1, _ = judge_va(one, song, out, face)
            row.update(judge_va=(v, a), judge_frames=n, judge_va_one_style=(v1, a1))
            line += f" | judge V {v:+.2f} A {a:+.2f} (one style: V {v1:+.2f} A {a1:+.2f})"
        print(line, flush=True)
        print(
            "    phrases (start-end s: V, A): "
            + "; ".join(f"{a:.1f}-{b:.1f}: {v:+.2f}, {r:+.2f}" for a, b, v, r in row["phrases"]),
            flush=True,
        )
        rows[name] = row
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
