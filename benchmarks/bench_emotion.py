"""Known-answer emotion benchmark: does the EDR's emotion backend tell an emotional face from twitching?

The ladder (:mod:`singingbot.metrics.emotion_ladder`: still face, lips-only singing, random twitching, the
six EMFACS expressions, a valence and an arousal sweep) is rendered on the ICT avatar (``--identities``)
and played on the simulated robot (``python -m singingbot.sim play --track`` path: smoothing + BS2Action +
latency compensation + MuJoCo), each rung written as an mp4 and read back the way ``singingbot eval``
reads a video (``read_frames`` + one MediaPipe pass). Every backend then scores the same frames.

Printed per backend and face: EDR of every rung; confusion matrices of the held expressions (category,
and valence-arousal quadrant); Spearman rho of the sweeps (valence of the valence sweep, arousal of the
arousal sweep, against the sweep coordinate); the targets the default backend is held to; which expressions the robot
cannot form and which ARKit shapes the mapping drops; the backend's cost per frame.

Usage (needs the ICT face model; 2-core machine: ~10 min for 3 identities + robot)::

    SINGINGBOT_FACE_MODEL=../shared/data/ict-facekit/ict_face_model.npz MUJOCO_GL=egl \\
        python benchmarks/bench_emotion.py --identities 0 7 42 --seed 0 --json out/bench_emotion.json
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("GLOG_minloglevel", "2")

import numpy as np  # noqa: E402

from singingbot.metrics.emotion_benchmark import (  # noqa: E402
    RungReading,
    format_face_report,
    robot_formability,
    score_face,
    targets_report,
)
from singingbot.metrics.emotion_ladder import RUNGS, LadderTiming, Rung, build_ladder  # noqa: E402
from singingbot.metrics.emotion_recognition.registry import backend_names, open_backend  # noqa: E402


def _silence(path: Path, seconds: float) -> Path:
    from singingbot.io.audio import write_wav

    write_wav(path, np.zeros(int(seconds * 16000) + 1600, np.float32), 16000)
    return path


def read_video(video: Path, backends: dict) -> RungReading:
    """One MediaPipe pass over ``video`` (as ``eval`` reads it); pixel backends see each face frame now,
    blendshape backends score the whole clip later (:func:`~singingbot.metrics.emotion_benchmark.score_face`)."""
    from singingbot.io.frames import read_frames
    from singingbot.io.video import video_info
    from singingbot.sources.face_extractor import FaceExtractor

    pixel = [name for name, b in backends.items() if not getattr(b, "reads_blendshapes", False)]
    weights, found = [], []
    frames: dict[str, list] = {name: [] for name in pixel}
    seconds = dict.fromkeys(pixel, 0.0)
    with FaceExtractor() as fx:
        for frame in read_frames(video):
            obs = fx.detect(frame.rgb, frame.timestamp_ms)
            found.append(obs is not None)
            weights.append(obs.weights if obs is not None else np.full(52, np.nan))
            for name in pixel:
                if obs is None:
                    frames[name].append(None)
                    continue
                t0 = time.perf_counter()
                frames[name].append(backends[name].predict(frame.rgb, obs.landmarks))
                seconds[name] += time.perf_counter() - t0
    return RungReading(np.array(weights), np.array(found, dtype=bool), frames, seconds, video_info(video).fps)


def save_reading(path: Path, reading: RungReading) -> None:
    """Cache what a pass read (weights, faces, pixel backends' points and labels) beside the video."""
    extra = {}
    for name, frames in reading.pixel_frames.items():
        extra[f"{name}_va"] = np.array([(f.valence, f.arousal) if f else (np.nan, np.nan) for f in frames])
        extra[f"{name}_label"] = np.array([f.label if f else "" for f in frames])
        extra[f"{name}_seconds"] = np.array(reading.pixel_seconds[name])
    np.savez(path, weights=reading.weights, found=reading.found, fps=reading.fps, **extra)


def load_reading(path: Path, backends: dict) -> RungReading | None:
    """A cached reading, or None when absent or missing a pixel backend."""
    from singingbot.metrics.emotion_recognition.recognizer import EmotionFrame

    if not path.is_file():
        return None
    d = np.load(path)
    frames, seconds = {}, {}
    for name, b in backends.items():
        if getattr(b, "reads_blendshapes", False):
            continue
        if f"{name}_va" not in d:
            return None
        frames[name] = [
            EmotionFrame(float(v), float(a), str(lab), {}) if ok else None
            for (v, a), lab, ok in zip(d[f"{name}_va"], d[f"{name}_label"], d["found"], strict=True)
        ]
        seconds[name] = float(d[f"{name}_seconds"])
    return RungReading(d["weights"], d["found"].astype(bool), frames, seconds, float(d["fps"]))


def render_avatar(rung: Rung, identity: int, out: Path, face) -> Path:
    from singingbot.avatar3d.video import render_avatar_video

    render_avatar_video(rung.track, out, face=face, identity=identity, quiet=True)
    return out


def play_robot(rung: Rung, out: Path, work: Path) -> Path:
    from singingbot.mapping import retarget
    from singingbot.sim.song_video import play_song

    song = _silence(work / f"silence_{rung.name}.wav", rung.track.duration)
    play_song(song, retarget(rung.track), out, quiet=True)
    return out


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--identities", type=int, nargs="+", default=[0, 7, 42], help="ICT avatar identities")
    p.add_argument("--no-robot", action="store_true", help="skip the robot face")
    p.add_argument("--seed", type=int, default=0, help="seed of the lips and twitch rungs")
    p.add_argument("--twitch-period", type=float, default=0.2, help="seconds between the twitches' new values")
    p.add_argument("--intensity", type=float, default=1.0, help="scale of the expressions' AU intensities")
    p.add_argument(
        "--backends", nargs="+", default=None, help=f"backends to score (default: all of {list(backend_names())})"
    )
    p.add_argument("--emotion-model", type=Path, help="HSEmotion ONNX file for the hsemotion backend")
    p.add_argument(
        "--work",
        type=Path,
        help="folder for the rendered rungs and their readings (default: a temporary one); readings found there "
        "for the same ladder are reused (delete the folder to re-render)",
    )
    p.add_argument("--json", type=Path, help="write every number as JSON here")
    return p


def _open_backends(names: list[str], model: Path | None) -> tuple[dict, dict[str, str]]:
    """``({name: backend}, {name: why unavailable})``; each unavailable one is said."""
    backends, unavailable = {}, {}
    for name in names:
        opened = open_backend(name, model=model)
        if isinstance(opened, str):
            unavailable[name] = opened
        else:
            backends[name] = opened
    for name, why in unavailable.items():
        print(f"backend {name}: unavailable: {why}")
    return backends, unavailable


def _read_faces(
    faces: list[str], ladder: dict, backends: dict, work: Path, tag: str
) -> dict[str, dict[str, RungReading]]:
    """Every face's reading of every rung: rendered (or played on the robot) and read, or reused from ``work``."""
    from singingbot.avatar3d.face_model import load_face_model

    face = load_face_model(None)
    readings: dict[str, dict[str, RungReading]] = {}
    for face_name in faces:
        readings[face_name] = {}
        for rung_name in RUNGS:
            rung = ladder[rung_name]
            video = work / f"{face_name.replace(':', '_')}_{rung_name}_{tag}.mp4"
            cached = load_reading(video.with_suffix(".npz"), backends)
            if cached is not None:
                readings[face_name][rung_name] = cached
                continue
            t0 = time.perf_counter()
            if face_name == "robot":
                play_robot(rung, video, work)
            else:
                render_avatar(rung, int(face_name.split(":")[1]), video, face)
            t1 = time.perf_counter()
            readings[face_name][rung_name] = read_video(video, backends)
            save_reading(video.with_suffix(".npz"), readings[face_name][rung_name])
            print(
                f"  {face_name} {rung_name}: {rung.track.n_frames} frames, made in {t1 - t0:.1f} s, "
                f"read in {time.perf_counter() - t1:.1f} s",
                file=sys.stderr,
            )
    return readings


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    backends, unavailable = _open_backends(args.backends or list(backend_names()), args.emotion_model)
    ladder = build_ladder(
        seed=args.seed, timing=LadderTiming(twitch_period=args.twitch_period, intensity=args.intensity)
    )
    faces = [f"avatar:{i}" for i in args.identities] + ([] if args.no_robot else ["robot"])
    results: dict = {
        "seed": args.seed,
        "twitch_period": args.twitch_period,
        "intensity": args.intensity,
        "faces": {},
        "unavailable_backends": unavailable,
    }
    t_start = time.perf_counter()
    tag = f"s{args.seed}_p{args.twitch_period:g}_i{args.intensity:g}"
    with tempfile.TemporaryDirectory() as tmp:
        work = args.work or Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        readings = _read_faces(faces, ladder, backends, work, tag)
    for face_name in faces:
        results["faces"][face_name] = {}
        for name, backend in backends.items():
            scored = score_face(ladder, readings[face_name], backend, name)
            results["faces"][face_name][name] = scored
            print(format_face_report(face_name, scored))
    if not args.no_robot:
        formability = robot_formability(
            readings["robot"], ladder, [readings[f"avatar:{identity}"] for identity in args.identities]
        )
        results["robot_formability"] = formability
        print(formability["text"])
    verdict = targets_report(results, backends)
    results["targets"] = verdict
    print(verdict["text"])
    print(f"total {time.perf_counter() - t_start:.0f} s")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        tmp_json = args.json.with_suffix(".json.tmp")
        tmp_json.write_text(
            json.dumps(results, indent=1, default=lambda o: o.tolist() if hasattr(o, "tolist") else str(o))
        )
        tmp_json.replace(args.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
