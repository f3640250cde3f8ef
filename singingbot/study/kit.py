"""``study make``: a runs folder -> a study folder (anonymous clips in ``media/`` + a server-side manifest)."""

import os
import secrets
import shutil
from pathlib import Path

from singingbot.progress import progress
from singingbot.study.clips import cut_clip
from singingbot.study.design import plan_questions
from singingbot.study.errors import StudyInputError
from singingbot.study.manifest import MANIFEST_NAME, MEDIA_DIR, Manifest, Question, write_manifest
from singingbot.study.runs import find_study_runs

MIN_CLIP_S = 0.5


def _check_target(out: Path, runs_dir: Path) -> None:
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise StudyInputError(f"{out}: already exists and is not an empty folder; choose a new study folder")
    parent = out.resolve().parent
    if not parent.is_dir() or not os.access(parent, os.W_OK):
        raise StudyInputError(f"{out}: parent folder {parent} does not exist or is not writable")
    if out.resolve().is_relative_to(runs_dir.resolve()):
        raise StudyInputError(f"{out}: is inside the runs folder {runs_dir}; write the study elsewhere")


def make_study(
    runs_dir: str | Path,
    out: str | Path,
    *,
    questions: int = 16,
    clip_s: float = 7.0,
    seed: int = 0,
    methods: tuple[str, ...] | None = None,
    reference: str | Path | None = None,
    quiet: bool = False,
) -> Manifest:
    """Cut the study's clips and write its manifest.

    Parameters
    ----------
    runs_dir : folder of ``<method>/<song>.mp4`` (``benchmarks/table1.py``'s ``runs/``)
    out : study folder to create (must not exist or be empty); built under a temporary name, renamed at the end
    questions : number of questions, a multiple of the number of methods
    clip_s : clip length in seconds (the paper: 7)
    seed : seeds the songs, excerpts and question order (clip file names are random tokens, never seeded)
    methods : method folder names (default: see :func:`~singingbot.study.runs.find_study_runs`)
    reference : optional folder of ``<song>.mp4`` reference (avatar) videos shown left of each clip

    Returns
    -------
    Manifest
    """
    runs_dir, out = Path(runs_dir), Path(out)
    if not clip_s >= MIN_CLIP_S:
        raise StudyInputError(f"--clip-s {clip_s:g}: clips must be at least {MIN_CLIP_S:g} s long")
    if not runs_dir.is_dir():
        raise StudyInputError(f"{runs_dir}: runs folder not found")
    _check_target(out, runs_dir)
    runs = find_study_runs(runs_dir, methods=methods, clip_s=clip_s)
    plan = plan_questions(runs.methods, runs.durations, questions=questions, clip_s=clip_s, fps=runs.fps, seed=seed)
    refs = {}
    if reference is not None:
        reference = Path(reference)
        for item in plan:
            path = reference / f"{item.song}.mp4"
            if not path.is_file():
                raise StudyInputError(f"{path}: reference video for song {item.song!r} not found (--reference)")
            refs[item.song] = path
    tmp = out.with_name(f".{out.name}.partial-{secrets.token_hex(4)}")
    (tmp / MEDIA_DIR).mkdir(parents=True)
    try:
        rows = []
        for number, item in enumerate(
            progress(plan, total=len(plan), desc="study clips", quiet=quiet, unit="clip"), start=1
        ):
            name = f"{secrets.token_hex(16)}.mp4"
            src = runs.video(item.method, item.song)
            length = cut_clip(
                src, tmp / MEDIA_DIR / name, start_s=item.start_s, clip_s=clip_s, reference=refs.get(item.song)
            )
            rel = src.relative_to(runs_dir).as_posix()
            rows.append(Question(number, name, item.song, item.method, item.start_s, length, rel))
        manifest = Manifest(out, tuple(rows), runs.methods, clip_s, seed, reference is not None)
        write_manifest(manifest, tmp / MANIFEST_NAME)
        if out.exists():
            out.rmdir()
        os.replace(tmp, out)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp)
    return manifest
