"""The paper's Table I, Table III and style study, reproduced in the MuJoCo sim.

Every method drives the simulated head on every clip of the song corpus; each performance is scored
in-process by ``singingbot.metrics.evaluate`` (what ``singingbot eval`` runs). Rows of Table I: RT, NNR,
Zhu et al. (``singingbot.baselines``, trained on sim pairs from ``singingbot.dataset``), Ours audio-driven
(``drive_audio`` -> ``retarget``), Ours avatar-driven (``extract_video`` of ``--avatars DIR/<clip>.mp4``;
"needs avatar videos" without them; labelled by what made the videos) and one row per ``--mapping NAME=PATH``.
Table III's "w/o Diffusion Prior" is computed as the paper defines it: the driver's blendshapes rendered on
the 3D ICT-FaceKit avatar (``singingbot.avatar3d``, with the song) -> ``extract_video`` -> ``retarget`` -> sim
-> eval (needs the ICT face model: ``--face-model`` / ``SINGINGBOT_FACE_MODEL``). All audio-driven rows share
the same ``drive_audio(clip, fps=30, seed, style="neutral")`` track, so they differ only in the
blendshape -> motor step; that track is also the reference for closed-loop fidelity. Ours goes through
``retarget`` (smoothing, mapping, slew limit, the robot's measured latency compensation); the baselines
through ``Baseline.map`` (same smoothing, clip and slew limit, no latency compensation).

Outputs in ``--out`` (default ``out/table1/``): ``table1.md``, ``table1.json``, ``plots/`` (VA hulls per
method for two clips, VA hulls per style for one clip, motor traces per method for one clip), and the
cache: ``runs/<method>/<clip>.{csv,mp4,json}`` (a run is reused when its JSON's key -- method, model and
song hashes, sim model hash, metric options -- matches), ``data/sim-<hash>/`` (paired data chunks and
baseline models, per sim model version), ``corpus*/`` (the songs). Interrupt at any time and rerun the
same command to resume.

Quick check (4 clips, one per style, languages rotating; 500 pairs; Zhu 60 epochs; < 10 min on 2 cores)::

    MUJOCO_GL=egl python benchmarks/table1.py --quick

Full run (40 clips, 10,000 pairs, Zhu up to 300 epochs; > 40 min here, resumable)::

    MUJOCO_GL=egl nice -n 19 python benchmarks/table1.py --out out/table1

Options: ``--avatars DIR``, ``--mapping calibrated=singingbot/data/configs/bs2action_calibrated.yaml`` (repeatable),
``--syncnet-weights syncnet_v2.model`` (LSE-D/LSE-C), ``--emotion-model <HSEmotion VA onnx>``.

Parallelism: the paired data and the play + eval runs both go through :func:`singingbot.executor.run_tasks`
on ``--workers`` workers (spawned processes; ``--executor ray`` for Ray, ``--ray-address HOST:PORT`` for a
cluster). Each worker builds the methods once; the per-run cache makes the order irrelevant. The log line
after the runs gives the wall time, the speed-up over the runs' summed busy time and each worker's peak memory.
"""

from __future__ import annotations

import argparse
import datetime as dt
import functools
import json
import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")

from singingbot.benchmarking import (  # noqa: E402
    PAPER_TABLE1,
    check_ordering,
    file_sha256,
    format_ordering,
    load_cached,
    markdown_table,
    run_key,
    save_result,
    summarize_row,
    va_centroid,
    write_json,
)
from singingbot.benchmarking.aggregate import extract, stat  # noqa: E402
from singingbot.benchmarking.paper import PAPER_AUDIO_DRIVEN, PAPER_TABLE3  # noqa: E402
from singingbot.benchmarking.selection import spread_indices  # noqa: E402
from singingbot.benchmarking.tables import fmt_mean_std, markdown_grid, short_reason  # noqa: E402
from singingbot.errors import ConfigError, SingingBotError  # noqa: E402
from singingbot.metrics.emotion_recognition.registry import DEFAULT_BACKEND, backend_names  # noqa: E402
from singingbot.paths import configs_dir, models_dir, project_root  # noqa: E402
from singingbot.progress import progress  # noqa: E402
from singingbot.tracks import BlendshapeTrack, MotorTrack  # noqa: E402
from singingbot.vocabulary import EXPRESSION_STYLES  # noqa: E402

N_CORPUS = 40
STYLES = EXPRESSION_STYLES
FPS = 30.0
SIM_MODEL = models_dir() / "hobbs" / "hobbs.xml"


@dataclass
class Method:
    """One row's way from a clip to motor commands."""

    key: str
    label: str
    make: Callable[[BlendshapeTrack], MotorTrack]
    spec: dict[str, Any]
    style: str = "neutral"
    arc: bool = True
    avatar: bool = False
    via_ict: bool = False
    results: dict[str, dict] = field(default_factory=dict)
    status: str = ""


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="4 clips, 500 pairs, Zhu 60 epochs (< 10 min)")
    p.add_argument("--out", type=Path, default=project_root() / "out" / "table1", help="output + cache folder")
    p.add_argument("--corpus", type=Path, default=None, help="existing corpus folder with manifest.json")
    p.add_argument("--n-clips", type=int, default=None, help=f"clips (default {N_CORPUS}; quick 4)")
    p.add_argument("--pairs", type=Path, default=None, help="existing pairs.npz (default: build it)")
    p.add_argument("--n-pairs", type=int, default=None, help="pairs to build (default 10000; quick 500)")
    p.add_argument("--zhu-epochs", type=int, default=None, help="Zhu et al. max epochs (default 300; quick 60)")
    p.add_argument("--workers", type=int, default=2, help="worker processes for pairs and runs (default 2)")
    p.add_argument("--executor", choices=("process", "ray"), default="process", help="where workers run")
    p.add_argument("--ray-address", default=None, help="with --executor ray: a running cluster, e.g. auto")
    p.add_argument("--avatars", type=Path, default=None, help="folder of <clip stem>.mp4 avatar videos")
    p.add_argument(
        "--mapping",
        action="append",
        default=[],
        metavar="NAME=PATH",
        help="extra mapping config as its own row (repeatable)",
    )
    p.add_argument("--styles", default=",".join(STYLES), help=f"drive_audio styles (default {','.join(STYLES)})")
    p.add_argument("--syncnet-weights", type=Path, default=None, help="syncnet_v2.model for LSE-D/LSE-C")
    p.add_argument("--emotion-model", type=Path, default=None, help="HSEmotion VA ONNX (selects the hsemotion backend)")
    p.add_argument(
        "--emotion-backend",
        default=None,
        help=f"EDR's emotion backend: {', '.join(backend_names())} (default {DEFAULT_BACKEND}; "
        "singingbot.metrics.emotion_recognition.registry)",
    )
    p.add_argument(
        "--face-model", type=Path, default=None, help="ICT face model for the 'w/o Diffusion Prior' row (npz or folder)"
    )
    p.add_argument("--identity", type=int, default=0, help="ICT avatar identity for that row (default 0)")
    p.add_argument("--msaa", type=int, default=None, help="ICT avatar anti-aliasing samples (default the renderer's)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--size", type=int, default=256, help="render size in pixels")
    p.add_argument("--quiet", action="store_true")
    args = p.parse_args(argv)
    args.n_clips = args.n_clips or (4 if args.quick else N_CORPUS)
    args.n_pairs = args.n_pairs or (500 if args.quick else 10000)
    args.zhu_epochs = args.zhu_epochs or (60 if args.quick else 300)
    from singingbot.avatar3d.scene import MSAA_SAMPLES, RENDER_VERSION

    args.msaa = MSAA_SAMPLES if args.msaa is None else args.msaa
    args.render_version = RENDER_VERSION
    args.styles = tuple(s.strip() for s in args.styles.split(",") if s.strip())
    if "neutral" not in args.styles:
        args.styles = ("neutral", *args.styles)
    args.mappings = []
    for item in args.mapping:
        name, sep, path = item.partition("=")
        if not sep or not name.strip() or not path.strip():
            raise ConfigError(
                f"--mapping {item!r}: expected NAME=PATH, e.g. calibrated=singingbot/data/configs/bs2action_calibrated.yaml"
            )
        name, path = name.strip(), path.strip()
        if not Path(path).is_file():
            raise ConfigError(f"--mapping {name}: mapping config {path} not found")
        args.mappings.append((name, Path(path)))
    return args


def load_face(args: argparse.Namespace) -> None:
    """The ICT face model for the 'w/o Diffusion Prior' row, or the reason it is unavailable (in ``args``)."""
    from singingbot.avatar3d.face_model import load_face_model, locate_face_model

    args.face, args.face_model_hash, args.face_model_reason = None, None, ""
    try:
        where = locate_face_model(args.face_model)
        args.face = load_face_model(where)
        args.face_model_hash = file_sha256(where) if where.is_file() else f"folder:{where}"
    except SingingBotError as exc:
        args.face_model_reason = str(exc)


def log(args: argparse.Namespace, text: str) -> None:
    if not args.quiet:
        print(f"[table1] {text}", file=sys.stderr, flush=True)


# -- inputs ---------------------------------------------------------------------------------------------------------
def ensure_corpus(args: argparse.Namespace) -> tuple[Path, list[dict]]:
    """The clips (manifest rows); sung into ``out/corpus[_quick]`` unless ``--corpus`` is given."""
    import json

    from singingbot.songs.corpus import corpus_specs, render_clip, write_corpus_manifest
    from singingbot.songs.lyrics import LYRICS
    from singingbot.songs.styles import BENCHMARK_STYLES

    if args.corpus is not None:
        folder = args.corpus
        try:
            rows = json.loads((folder / "manifest.json").read_text(encoding="utf-8"))["clips"]
        except (OSError, ValueError, KeyError) as exc:
            raise ConfigError(f"{folder}/manifest.json: expected a `singingbot songs` manifest ({exc})") from None
        return folder, rows[: args.n_clips]
    folder = args.out / ("corpus_quick" if args.quick else f"corpus_{args.n_clips}")
    specs = corpus_specs(N_CORPUS, seed=args.seed)
    if args.quick:
        chosen = [specs[i] for i in spread_indices(args.n_clips, len(LYRICS), len(BENCHMARK_STYLES), N_CORPUS)]
    else:
        chosen = specs[: args.n_clips]
    manifest = folder / "manifest.json"
    if manifest.is_file():
        rows = json.loads(manifest.read_text(encoding="utf-8"))["clips"]
        if [r["index"] for r in rows] == [s.index for s in chosen] and all(
            (folder / r["file"]).is_file() for r in rows
        ):
            return folder, rows
    folder.mkdir(parents=True, exist_ok=True)
    if args.workers > 1 and len(chosen) > 1:  # the clips are independent: sing them on the workers
        from singingbot.executor import run_tasks

        tasks = [(spec, str(folder)) for spec in chosen]
        results = run_tasks(
            _sing_clip,
            tasks,
            workers=min(args.workers, len(chosen)),
            executor=args.executor,
            ray_address=args.ray_address,
        )
        by_index = {
            r.value["index"]: r.value
            for r in progress(results, total=len(chosen), desc="songs", quiet=args.quiet, unit="clip")
        }
        rows = [by_index[spec.index] for spec in chosen]
    else:
        rows = [
            render_clip(s, folder)
            for s in progress(chosen, total=len(chosen), desc="songs", quiet=args.quiet, unit="clip")
        ]
    write_corpus_manifest(rows, folder)
    return folder, rows


def _sing_clip(task: tuple) -> dict:
    """In a worker: sing one corpus clip (``render_clip``) into its folder; returns the manifest row."""
    from singingbot.songs.corpus import render_clip

    spec, folder = task
    return render_clip(spec, Path(folder))


def ensure_baselines(args: argparse.Namespace, sim_hash: str) -> tuple[dict[str, Path], dict]:
    """Paired data (built or given) and the three trained baselines; cached per sim model version."""
    import json

    from singingbot.baselines import DirectRegression, train_baselines
    from singingbot.dataset import build_dataset, load_pairs

    data_dir = args.out / "data" / f"sim-{sim_hash[:12]}"
    if args.pairs is not None:
        pairs_path, tag = args.pairs, f"given-{(file_sha256(args.pairs) or 'missing')[:12]}"
    else:
        pairs_path, tag = data_dir / f"pairs_{args.n_pairs}.npz", f"n{args.n_pairs}"
    model_dir = data_dir / f"models_{tag}_zhu{args.zhu_epochs}_seed{args.seed}"
    paths = {k: model_dir / f"{k}.npz" for k in ("rt", "nnr", "zhu")}
    report_file = model_dir / "report.json"
    if all(p.is_file() for p in paths.values()) and report_file.is_file():
        return paths, json.loads(report_file.read_text(encoding="utf-8"))
    t0 = time.perf_counter()
    if args.pairs is not None:
        data = load_pairs(args.pairs)
    else:
        from singingbot.dataset.rig import SimRig

        log(args, f"paired data: {args.n_pairs} pairs -> {pairs_path} (resumable chunks)")
        data = build_dataset(
            args.n_pairs,
            pairs_path,
            functools.partial(SimRig, size=args.size),
            workers=args.workers,
            seed=args.seed,
            resume=True,
            chunk_size=50 if args.n_pairs <= 1000 else 100,
            executor=args.executor,
            quiet=args.quiet,
            ray_address=args.ray_address,
        )
    t_data = time.perf_counter() - t0
    reports = train_baselines(data, model_dir, methods=("rt", "nnr"), seed=args.seed)
    zhu = DirectRegression(epochs=args.zhu_epochs, seed=args.seed)
    reports["zhu"] = zhu.fit(data)
    reports["zhu"]["path"] = str(zhu.save(paths["zhu"]))
    reports["_data"] = {
        "pairs": str(pairs_path),
        "n": len(data),
        "n_detected": data.n_detected,
        "seconds": round(t_data, 1),
        "build_meta": data.meta,
    }
    write_json(reports, report_file, make_parents=True)
    return paths, reports


# -- methods --------------------------------------------------------------------------------------------------------
def build_methods(args: argparse.Namespace, baseline_paths: dict[str, Path]) -> dict[str, Method]:
    from singingbot.baselines import baseline_labels, load_baseline
    from singingbot.mapping import load_mapping, retarget

    default_map = configs_dir() / "bs2action.yaml"
    ours_spec = {
        "kind": "ours",
        "mapping": file_sha256(default_map),
        "robot": file_sha256(configs_dir() / "hobbs.yaml"),
    }
    methods: dict[str, Method] = {}
    labels = baseline_labels()
    for key in ("rt", "nnr", "zhu"):
        model = load_baseline(baseline_paths[key])
        spec = {"kind": key, "model": file_sha256(baseline_paths[key])}
        methods[key] = Method(key, labels[key], model.map, spec)
    mapper = load_mapping(default_map)
    methods["ours"] = Method("ours", "Ours (audio-driven BS2Action)", lambda t: retarget(t, config=mapper), ours_spec)
    methods["ours_avatar"] = Method(
        "ours_avatar",
        "Ours (avatar-driven)",
        lambda t: retarget(t, config=mapper),
        {**ours_spec, "source": "avatar"},
        avatar=True,
    )
    methods["wo_diffusion"] = Method(
        "wo_diffusion",
        "w/o Diffusion Prior (driver -> 3D ICT avatar video -> extract)",
        lambda t: retarget(t, config=mapper),
        {
            **ours_spec,
            "source": "ict_avatar",
            "face_model": args.face_model_hash,
            "identity": args.identity,
            "renderer": args.render_version,
            "msaa": args.msaa,
        },
        via_ict=True,
    )
    for name, path in args.mappings:
        m = load_mapping(path)
        spec = {**ours_spec, "mapping": file_sha256(path), "name": name}
        methods[f"map_{name}"] = Method(
            f"map_{name}", f"Ours (audio-driven, mapping {name})", functools.partial(retarget, config=m), spec
        )
    methods["ours_one_style"] = Method(
        "ours_one_style",
        "Ours audio-driven, one style (no emotional arc)",
        lambda t: retarget(t, config=mapper),
        {**ours_spec, "arc": False},
        arc=False,
    )
    methods["ours_nosmooth"] = Method(
        "ours_nosmooth",
        "Ours (audio-driven) w/o smoothing",
        lambda t: retarget(t, config=mapper, smooth=False),
        {**ours_spec, "smooth": False},
    )
    for style in args.styles:
        if style != "neutral":
            methods[f"style_{style}"] = Method(
                f"style_{style}", f"Ours, --style {style}", lambda t: retarget(t, config=mapper), ours_spec, style=style
            )
    return methods


# -- one (method, clip) --------------------------------------------------------------------------------------------
def driving_track(args: argparse.Namespace, wav: Path, stem: str, method: Method) -> Path | None:
    """The method's driving track CSV (the audio driver's is written once per invocation by :func:`prepare_drivers`,
    or here if it was not); None if an avatar-driven method has no avatar video."""
    from singingbot.sources import drive_audio, extract_video
    from singingbot.tracks import write_blendshape_csv

    if method.avatar:
        video = None if args.avatars is None else args.avatars / f"{stem}.mp4"
        if video is None or not video.is_file():
            return None
        path = args.out / "runs" / "_drivers" / "avatar" / f"{stem}.csv"
        if not path.is_file() or path.stat().st_mtime < video.stat().st_mtime:
            _write_atomic(extract_video(video, quiet=True), path, write_blendshape_csv)
        method.label = f"Ours (avatar-driven: {avatar_origin(video)})"
        return path
    path = driver_path(args, method.style, stem, arc=method.arc)
    if not (getattr(args, "drivers_ready", False) and path.is_file()):  # main() computes them once per invocation
        track = drive_audio(wav, fps=FPS, seed=args.seed, style=method.style, arc=method.arc, quiet=True)
        _write_atomic(track, path, write_blendshape_csv)
    if method.via_ict:
        return ict_avatar_track(args, wav, path, method)
    return path


def driver_path(args: argparse.Namespace, style: str, stem: str, *, arc: bool = True) -> Path:
    """Where the audio driver's track of one clip and style lives (``STYLE-one-style/`` without the emotional arc)."""
    return args.out / "runs" / "_drivers" / (style if arc else f"{style}-one-style") / f"{stem}.csv"


def prepare_drivers(args: argparse.Namespace, corpus_dir: Path, clips: list[dict], methods: dict[str, Method]) -> int:
    """Write each (clip, style)'s ``drive_audio`` track once, before the runs (every audio-driven row of a clip
    shares it; recomputed per invocation, so never stale). Returns the number of tracks written."""
    from singingbot.sources import drive_audio
    from singingbot.tracks import write_blendshape_csv

    variants = sorted({(m.style, m.arc) for m in methods.values() if not m.avatar})
    for clip in clips:
        wav = corpus_dir / clip["file"]
        for style, arc in variants:
            track = drive_audio(wav, fps=FPS, seed=args.seed, style=style, arc=arc, quiet=True)
            _write_atomic(track, driver_path(args, style, wav.stem, arc=arc), write_blendshape_csv)
    args.drivers_ready = True
    return len(clips) * len(variants)


def avatar_origin(video: Path) -> str:
    """What made an avatar video, from the tag ``singingbot avatar --renderer ict`` writes into the mp4."""
    from singingbot.avatar3d.video import video_origin

    return video_origin(video) or "given videos (origin not tagged; e.g. Hallo3)"


def ict_avatar_track(args: argparse.Namespace, wav: Path, driver_csv: Path, method: Method) -> Path | None:
    """Table III 'w/o Diffusion Prior': the driver track rendered on the ICT avatar (with the song), re-read.

    The video (``runs/_drivers/ict_avatar/<clip>.mp4``, usable as an ``--avatars`` folder) and its extracted
    track are reused while the driver track, face model and renderer settings are unchanged.
    """
    import json

    from singingbot.avatar3d.video import render_avatar_video
    from singingbot.sources import extract_video
    from singingbot.tracks import read_blendshape_csv, write_blendshape_csv

    if args.face is None:
        method.status = f"needs the ICT face model ({short_reason(args.face_model_reason)})"
        return None
    folder = args.out / "runs" / "_drivers" / "ict_avatar"
    folder.mkdir(parents=True, exist_ok=True)
    video, track, key_file = folder / f"{wav.stem}.mp4", folder / f"{wav.stem}.csv", folder / f"{wav.stem}.key.json"
    key = {"driver": file_sha256(driver_csv), "wav": file_sha256(wav), "face_model": args.face_model_hash,
           "identity": args.identity, "size": args.size, "renderer": args.render_version, "msaa": args.msaa}  # fmt: skip
    old = json.loads(key_file.read_text()) if key_file.is_file() else None
    if old != key or not video.is_file() or not track.is_file():
        render_avatar_video(
            read_blendshape_csv(driver_csv), video, song=wav, face=args.face, identity=args.identity,
            size=args.size, msaa=args.msaa, quiet=True,
        )  # fmt: skip
        write_blendshape_csv(extract_video(video, quiet=True), track)
        key_file.write_text(json.dumps(key))
    return track


def _write_atomic(track: BlendshapeTrack, path: Path, writer: Callable[[BlendshapeTrack, Path], Any]) -> None:
    """Write to a per-process temporary name and rename: parallel workers may write the same (identical) file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")
    writer(track, tmp)
    os.replace(tmp, path)


@dataclass(frozen=True)
class RunTask:
    """One (method, clip) run as a worker receives it."""

    method: str
    wav: str
    common: dict


@dataclass
class _Worker:
    args: argparse.Namespace
    methods: dict[str, Method]
    sims: _SimCache = field(default_factory=lambda: _SimCache())


class _SimCache:
    """One connected sim head per worker, reused (reset) by every run of the same size, fps, seed, layout and model."""

    def __init__(self) -> None:
        self.key: tuple | None = None
        self.robot = None

    def get(self, motors: MotorTrack, *, size: int, seed: int, sim_hash: str):
        from singingbot.sim.song_video import sim_robot

        key = (size, float(motors.fps), seed, motors.layout, sim_hash)
        if self.robot is None or self.key != key:
            self.close()
            self.robot = sim_robot(size=size, fps=motors.fps, seed=seed, layout=motors.layout)
            self.robot.connect()
            self.key = key
        return self.robot

    def close(self) -> None:
        if self.robot is not None:
            self.robot.disconnect()
        self.robot, self.key = None, None


def _init_run_worker(args: argparse.Namespace, baseline_paths: dict[str, Path]) -> _Worker:
    return _Worker(args, build_methods(args, baseline_paths))


def _run_task(task: RunTask) -> tuple[str, str, dict | None, bool, float, str, str]:
    """In a worker: driving track, then :func:`run_one`.

    Returns (method, clip stem, result, computed?, seconds, label, status): the label and status a worker's
    :func:`driving_track` sets (e.g. what made the avatar videos) travel back with the result.
    """
    from singingbot.executor import worker_context

    ctx = worker_context()
    method, wav = ctx.methods[task.method], Path(task.wav)
    t0 = time.perf_counter()
    track = driving_track(ctx.args, wav, wav.stem, method)
    if track is None:
        return task.method, wav.stem, None, False, 0.0, method.label, method.status
    result, computed = run_one(ctx.args, method, wav, track, task.common, sims=ctx.sims)
    return task.method, wav.stem, result, computed, time.perf_counter() - t0, method.label, method.status


def run_one(
    args: argparse.Namespace,
    method: Method,
    wav: Path,
    track_csv: Path,
    common: dict,
    *,
    sims: _SimCache | None = None,
) -> tuple[dict, bool]:
    """Map, play and score one clip; returns (result dict, computed?). ``sims``: reuse a worker's sim head."""
    from singingbot.metrics import evaluate
    from singingbot.sim import play_song
    from singingbot.tracks import read_blendshape_csv, write_motor_csv

    stem = wav.stem
    folder = args.out / "runs" / method.key
    # the style is keyed "emotion" so that cached runs keep their keys
    parts = {"method": method.spec, "emotion": method.style, "track": file_sha256(track_csv), **common}
    sim_hash = file_sha256(SIM_MODEL)
    cached = load_cached(folder / f"{stem}.json", run_key({**parts, "sim_model": sim_hash}))
    if cached is not None:
        return cached, False
    rescored = rescore_emotion(args, folder / f"{stem}.json", {**parts, "sim_model": sim_hash}, wav)
    if rescored is not None:
        return rescored, True
    t0 = time.perf_counter()
    folder.mkdir(parents=True, exist_ok=True)
    motors = method.make(read_blendshape_csv(track_csv))
    write_motor_csv(motors, folder / f"{stem}.csv")
    for _ in range(3):  # the sim model may be rewritten while we render: render again on the new one
        robot = sims.get(motors, size=args.size, seed=args.seed, sim_hash=sim_hash) if sims is not None else None
        play_song(wav, motors, folder / f"{stem}.mp4", size=args.size, seed=args.seed, quiet=True, robot=robot)
        after = file_sha256(SIM_MODEL)
        if after == sim_hash:
            break
        sim_hash = after
    key = run_key({**parts, "sim_model": sim_hash})
    result = evaluate(
        folder / f"{stem}.mp4",
        wav,
        track=track_csv,
        syncnet_weights=args.syncnet_weights,
        emotion_model=args.emotion_model,
        emotion_backend=args.emotion_backend,
        quiet=True,
    ).to_dict()
    info = {"method": method.key, "clip": stem, "sim_model": sim_hash, "seconds": round(time.perf_counter() - t0, 2)}
    info["key_parts"] = {**parts, "sim_model": sim_hash}
    return save_result(folder / f"{stem}.json", result, key, **info), True


def rescore_emotion(args: argparse.Namespace, path: Path, parts: dict, wav: Path) -> dict | None:
    """A cached run that differs only in the emotion backend, with its EDR scored again on its video (no replay);
    None when there is no such run."""
    from singingbot.metrics import evaluate

    try:
        old = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    old_parts = dict(old.get("bench", {}).get("key_parts") or {})
    video = path.with_suffix(".mp4")
    if not video.is_file() or not old_parts:
        return None
    same = {k: v for k, v in parts.items() if k != "emotion_backend"}
    if {
        k: v for k, v in json.loads(json.dumps(old_parts, default=str)).items() if k != "emotion_backend"
    } != json.loads(json.dumps(same, default=str)):
        return None
    t0 = time.perf_counter()
    edr = evaluate(
        video, wav, emotion_model=args.emotion_model, emotion_backend=args.emotion_backend, metrics=("edr",), quiet=True
    ).to_dict()
    result = {k: v for k, v in old.items() if k != "bench"}
    result.update({k: v for k, v in edr.items() if k.startswith("edr")})
    info = {**old["bench"], "key_parts": parts, "rescored_edr_seconds": round(time.perf_counter() - t0, 2)}
    info.pop("key", None)
    return save_result(path, result, run_key(parts), **info)


def emotion_backend_key(args: argparse.Namespace) -> str:
    """The EDR backend (and the facs backend's version) for the run cache: another backend or version rescores."""
    from singingbot.metrics.emotion_recognition.backends.facs import BACKEND_VERSION
    from singingbot.metrics.emotion_recognition.registry import backend_name

    name = backend_name(args.emotion_backend, model=args.emotion_model)
    return f"facs:{BACKEND_VERSION}" if name == "facs" else name


# -- tables ---------------------------------------------------------------------------------------------------------
def summarize(methods: dict[str, Method], key: str, *, label: str | None = None, paper: dict | None = None) -> dict:
    m = methods[key]
    status = "needs avatar videos" if m.avatar and not m.results else (m.status if not m.results else "")
    return summarize_row(label or m.label, list(m.results.values()), status=status, paper=paper)


def style_rows(methods: dict[str, Method], styles: tuple[str, ...]) -> list[dict]:
    rows = []
    for style in styles:
        m = methods["ours" if style == "neutral" else f"style_{style}"]
        results = list(m.results.values())
        edr = stat([extract(r)["edr"] for r in results])
        sync = stat([extract(r)["envelope_sync_r0"] for r in results])
        rows.append(
            {
                "style": style,
                "edr": edr,
                "envelope_sync_r0": sync,
                "va_centroid": va_centroid(results),
                "n_clips": len(results),
            }
        )
    return rows


def style_markdown(rows: list[dict]) -> str:
    body = []
    for r in rows:
        c = r["va_centroid"]
        body.append(
            [
                r["style"],
                fmt_mean_std(r["edr"]["mean"], r["edr"]["std"], 4),
                fmt_mean_std(c["valence"], c["valence_std"], 3),
                fmt_mean_std(c["arousal"], c["arousal_std"], 3),
                fmt_mean_std(r["envelope_sync_r0"]["mean"], r["envelope_sync_r0"]["std"], 3),
                str(r["n_clips"]),
            ]
        )
    return markdown_grid(["--style", "EDR", "valence centroid", "arousal centroid", "env-sync r@0", "clips"], body)


def make_plots(
    args: argparse.Namespace, methods: dict[str, Method], table_keys: list[str], stems: list[str]
) -> list[str]:
    from singingbot.benchmarking.plots import plot_motor_traces
    from singingbot.metrics.compare_plot import compare_plot
    from singingbot.tracks import read_motor_csv

    plots = args.out / "plots"
    written, notes = [], []

    def hulls(keys: list[str], stem: str, out: Path, labels: dict[str, str] | None = None) -> None:
        have = [k for k in keys if stem in methods[k].results and methods[k].results[stem].get("edr_va_points")]
        if not have:
            notes.append(f"{out.name}: no VA points for clip {stem}")
            return
        jsons = [args.out / "runs" / k / f"{stem}.json" for k in have]
        try:
            compare_plot(jsons, out, labels=[(labels or {}).get(k, methods[k].label) for k in have])
            written.append(str(out))
        except SingingBotError as exc:
            notes.append(f"{out.name}: {exc}")

    for stem in stems[:2]:
        hulls(table_keys, stem, plots / f"va_hulls_{stem}.png")
    style_keys = ["ours" if e == "neutral" else f"style_{e}" for e in args.styles]
    style_labels = {k: f"--style {e}" for k, e in zip(style_keys, args.styles, strict=True)}
    hulls(style_keys, stems[0], plots / f"va_hulls_styles_{stems[0]}.png", style_labels)
    tracks = {
        methods[k].label: read_motor_csv(args.out / "runs" / k / f"{stems[0]}.csv")
        for k in table_keys
        if stems[0] in methods[k].results
    }
    out = plots / f"motor_traces_{stems[0]}.png"
    plot_motor_traces(tracks, out, title=f"Motor commands per method, {stems[0]}")
    written.append(str(out))
    return written + [f"(not drawn) {n}" for n in notes]


def header_info(args, corpus_dir, clips, reports, all_results, sim_hash, wall, counts) -> dict:
    """What ran, on what, with which backends: the ``header`` of ``table1.json``."""
    lse_reasons = {r.get("lse_reason") for r in all_results if r.get("lse_d") is None and r.get("lse_reason")}
    edr_backends = sorted({r.get("edr_backend") for r in all_results if r.get("edr_backend")})
    comparable = sorted({bool(r.get("edr_paper_comparable")) for r in all_results if r.get("edr_backend")})
    sync_names = sorted({(r.get("envelope_sync") or {}).get("name") for r in all_results if r.get("envelope_sync")})
    data = reports.get("_data", {})
    zhu = reports.get("zhu", {})
    sims = sorted({str(r.get("bench", {}).get("sim_model")) for r in all_results})
    if args.syncnet_weights:
        lse = f"SyncNet {args.syncnet_weights} (sha256 {str(file_sha256(args.syncnet_weights))[:12]})"
    else:
        lse = "unavailable: " + ("; ".join(sorted(lse_reasons)) or "no SyncNet weights given")
    info = {
        "date_utc": dt.datetime.now(dt.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "mode": "quick" if args.quick else "full",
        "wall_seconds": round(wall, 1),
        "runs_computed": counts["computed"],
        "runs_cached": counts["cached"],
        "runs_wall_seconds": counts.get("runs_wall_seconds"),
        "runs_busy_seconds": counts.get("runs_busy_seconds"),
        "workers": f"{args.workers} {args.executor}",
        "worker_peak_rss_mb": counts.get("worker_peak_rss_mb"),
        "load_average_1min": round(os.getloadavg()[0], 1),
        "clips": len(clips),
        "corpus": str(corpus_dir),
        "languages": sorted({c["language"] for c in clips}),
        "corpus_styles": sorted({c["style"] for c in clips}),
        "pairs": data.get("pairs"),
        "pairs_n": data.get("n"),
        "pairs_with_face": data.get("n_detected"),
        "zhu_val_rmse": zhu.get("val_rmse"),
        "zhu_epochs_max": args.zhu_epochs,
        "zhu_epochs_run": zhu.get("epochs_run"),
        "nnr_report": {k: v for k, v in reports.get("nnr", {}).items() if isinstance(v, (int, float, str))},
        "sim_model_sha256": sim_hash,
        "sim_models_rendered": sims,
        "render_px": args.size,
        "backend_lse": lse,
        "backend_sync": "; ".join(n for n in sync_names if n) or "unavailable",
        "backend_edr": ", ".join(edr_backends) or "unavailable",
        "edr_paper_comparable": comparable == [True],
        "backend_fidelity": "closed loop: MediaPipe blendshapes re-read from the render vs the driving track, "
        "mean over channels of Pearson r at the best lag",
    }
    return info


def header_lines(args, corpus_dir, clips, reports, all_results, sim_hash, wall, counts) -> tuple[list[str], dict]:
    """The header of ``table1.md`` (one line per fact) and :func:`header_info`."""
    info = header_info(args, corpus_dir, clips, reports, all_results, sim_hash, wall, counts)
    lse, sims = info["backend_lse"], info["sim_models_rendered"]
    zrmse = f"{info['zhu_val_rmse']:.3f}" if info["zhu_val_rmse"] is not None else "n/a"
    lines = [
        f"- run {info['date_utc']}, mode {info['mode']}, wall time {info['wall_seconds']:.1f} s measured for this "
        f"invocation ({counts['computed']} runs computed, {counts['cached']} reused from cache; runs "
        f"{info['runs_wall_seconds']} s wall on {info['workers']} workers for {info['runs_busy_seconds']} s busy, peak "
        f"memory per worker {info['worker_peak_rss_mb']} MB; load average {info['load_average_1min']})",
        f"- clips: {len(clips)} from {corpus_dir} (languages {','.join(info['languages'])}; styles "
        f"{','.join(info['corpus_styles'])}); driver drive_audio(fps={FPS:g}, seed={args.seed}, style=neutral)",
        f"- paired data: {info['pairs_n']} pairs, {info['pairs_with_face']} with a face ({info['pairs']}); "
        f"Zhu et al. validation RMSE {zrmse} (max {args.zhu_epochs} epochs, ran {info['zhu_epochs_run']})",
        f"- sim: singingbot/data/models/hobbs/hobbs.xml sha256 {sim_hash[:12]} at start (paired data + baselines), {args.size} px; "
        + (
            f"runs rendered on {len(sims)} model versions ({', '.join(s[:12] for s in sims)}): the file changed "
            "during or between runs, so rows may mix sim versions"
            if len(sims) > 1
            else f"all runs rendered on {', '.join(s[:12] for s in sims) or '-'}"
        ),
        f"- LSE-D/LSE-C backend: {lse}",
        f"- env-sync backend: {info['backend_sync']}; r@0 = correlation at zero offset (the alignment score), "
        "best r = best correlation over offsets -15..+15 frames at 25 fps, with that offset",
        f"- EDR backend: {info['backend_edr']} (paper-comparable: {'yes' if info['edr_paper_comparable'] else 'no'})",
        f"- fidelity: {info['backend_fidelity']}",
        "- paper columns: Table I of the paper; for the audio-driven row, Table III 'w/o Avatar-driven' "
        "(EmoTalk blendshapes + piecewise mapping); the paper's 'Ours' is avatar-driven",
    ]
    return lines, info


def run_all(
    args: argparse.Namespace, methods: dict[str, Method], tasks: list[RunTask], baseline_paths: dict, *, t_start: float
) -> dict:
    """Every (method, clip) run on the workers, results into ``methods``; returns the run counts and timings."""
    from singingbot.executor import run_tasks, summarize_workers

    counts: dict[str, Any] = {"computed": 0, "cached": 0}
    t_runs, busy, finished = time.perf_counter(), 0.0, []
    results = run_tasks(
        _run_task,
        tasks,
        workers=args.workers,
        executor=args.executor,
        initializer=_init_run_worker,
        initargs=(args, baseline_paths),
        ray_address=args.ray_address,
    )
    for res in progress(results, total=len(tasks), desc="table1 runs", quiet=args.quiet, unit="run"):
        key, stem, result, computed, seconds, label, status = res.value
        finished.append(res)
        busy += seconds
        methods[key].label, methods[key].status = label, status or methods[key].status
        if result is None:
            continue
        methods[key].results[stem] = result
        counts["computed" if computed else "cached"] += 1
    runs_wall = time.perf_counter() - t_runs
    peaks = summarize_workers(finished)
    counts["runs_wall_seconds"] = round(runs_wall, 1)
    counts["runs_busy_seconds"] = round(busy, 1)
    counts["worker_peak_rss_mb"] = [round(mb) for mb in peaks.values()]
    log(
        args,
        f"runs done ({counts['computed']} computed, {counts['cached']} cached) in {runs_wall:.1f} s on {args.workers} "
        f"{args.executor} worker(s): busy {busy:.1f} s, speed-up vs 1 worker {busy / max(runs_wall, 1e-9):.2f}x; "
        f"peak memory per worker {', '.join(f'{mb:.0f}' for mb in peaks.values()) or '-'} MB; load average "
        f"{os.getloadavg()[0]:.1f} ({time.perf_counter() - t_start:.1f} s since start)",
    )
    return counts


def ablation_rows(methods: dict[str, Method]) -> list[dict]:
    """Table III analogue: Ours with and without each part."""
    return [
        summarize(
            methods,
            "ours",
            label="Ours audio-driven, with smoothing (paper: w/o Avatar-driven)",
            paper=PAPER_AUDIO_DRIVEN,
        ),
        summarize(methods, "ours_one_style", label="Ours audio-driven, one style (no emotional arc)"),
        summarize(methods, "ours_nosmooth", label="Ours audio-driven, w/o smoothing"),
        summarize(methods, "ours_avatar", label="Ours avatar-driven (paper: Ours)", paper=PAPER_TABLE3["Ours"]),
        summarize(methods, "wo_diffusion", paper=PAPER_TABLE3["w/o Diffusion Prior"]),
    ]


def report_markdown(
    lines: list[str], table1: dict, checks: list, ablation: list[dict], styles: list[dict], plots: list
) -> str:
    """``table1.md``: the header lines, Table I, the ordering check, Table III, the style study, the plots."""
    md = ["# Table I analogue: the paper's methods in the MuJoCo sim", "", *lines, ""]
    md += [markdown_table(list(table1.values())), ""]
    md += ["Ordering check (means; the paper: Ours best on sync and EDR, RT worst on sync):", ""]
    md += [*format_ordering(checks), ""]
    md += ["## Table III analogue: ablations", "", markdown_table(ablation), ""]
    md += ["## Style study: the same clips under each --style (Ours, audio-driven)", ""]
    md += [style_markdown(styles), ""]
    md += ["## Plots", "", *[f"- {p}" for p in plots], ""]
    notes = sorted({short_reason(r) for r in (c["metrics"]["lse_d"]["reason"] for c in table1.values()) if r})
    if notes:
        md += [f"LSE-D/LSE-C unavailable: {'; '.join(notes)}.", ""]
    return "\n".join(md)


def main(argv: list[str] | None = None) -> int:
    t_start = time.perf_counter()
    args = parse_args(argv)
    load_face(args)
    args.out.mkdir(parents=True, exist_ok=True)
    sim_hash = file_sha256(SIM_MODEL) or "missing"
    corpus_dir, clips = ensure_corpus(args)
    log(args, f"corpus: {len(clips)} clips in {corpus_dir} ({time.perf_counter() - t_start:.1f} s)")
    baseline_paths, reports = ensure_baselines(args, sim_hash)
    log(args, f"baselines ready ({time.perf_counter() - t_start:.1f} s)")
    methods = build_methods(args, baseline_paths)
    common = {
        "wav": None,
        "robot": file_sha256(configs_dir() / "hobbs.yaml"),
        "size": args.size,
        "seed": args.seed,
        "syncnet": file_sha256(args.syncnet_weights),
        "emotion_model": file_sha256(args.emotion_model),
        "emotion_backend": emotion_backend_key(args),
    }
    t_drivers = time.perf_counter()
    n_drivers = prepare_drivers(args, corpus_dir, clips, methods)
    log(
        args,
        f"driver tracks: {n_drivers} (clip, style) tracks computed once in {time.perf_counter() - t_drivers:.1f} s",
    )
    tasks = []
    for clip in clips:  # clip-major: the workers start on different songs
        wav = corpus_dir / clip["file"]
        tasks += [RunTask(m.key, str(wav), {**common, "wav": file_sha256(wav)}) for m in methods.values()]
    counts = run_all(args, methods, tasks, baseline_paths, t_start=t_start)

    table_keys = ["rt", "nnr", "zhu", "ours", "ours_avatar", *[f"map_{n}" for n, _ in args.mappings]]
    paper = {**PAPER_TABLE1, "ours": PAPER_AUDIO_DRIVEN}
    table1 = {k: summarize(methods, k, paper=paper.get(k)) for k in table_keys}
    ablation = ablation_rows(methods)
    styles = style_rows(methods, args.styles)
    checks = check_ordering(table1, "ours", ["rt", "nnr", "zhu"], worst="rt")
    if not table1["ours_avatar"]["status"]:
        checks += [
            c for c in check_ordering(table1, "ours_avatar", ["rt", "nnr", "zhu"], worst="rt") if c["claim"] == "best"
        ]
    stems = [Path(c["file"]).stem for c in clips]
    plots = make_plots(args, methods, [k for k in table_keys if methods[k].results], stems)
    all_results = [r for m in methods.values() for r in m.results.values()]
    wall = time.perf_counter() - t_start
    lines, info = header_lines(args, corpus_dir, clips, reports, all_results, sim_hash, wall, counts)
    text = report_markdown(lines, table1, checks, ablation, styles, plots)
    (args.out / "table1.md").write_text(text, encoding="utf-8")
    per_clip = {k: {s: extract(r) for s, r in m.results.items()} for k, m in methods.items()}
    write_json(
        {
            "header": info,
            "table1": table1,
            "ordering": checks,
            "ablation": ablation,
            "styles": styles,
            "plots": plots,
            "per_clip": per_clip,
            "baseline_reports": {k: v for k, v in reports.items() if k != "_data"},
        },
        args.out / "table1.json",
        make_parents=True,
    )
    print(text)
    print(f"wrote {args.out / 'table1.md'} and {args.out / 'table1.json'}; wall time {wall:.1f} s")
    return 0


if __name__ == "__main__":
    from singingbot.cli import run_guarded

    sys.exit(run_guarded("table1", main, None))
