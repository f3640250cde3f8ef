"""The study manifest: question -> anonymous clip file -> song, excerpt and method (server-side only).

``STUDY/manifest.json`` sits beside the served ``STUDY/media/`` folder, never inside it; the web app
serves only the clip files the manifest names, by exact name.
"""

import hashlib
import json
import re
from dataclasses import asdict, dataclass
from pathlib import Path

from singingbot.study.errors import StudyInputError

FORMAT = "singingbot-study/1"
MANIFEST_NAME = "manifest.json"
MEDIA_DIR = "media"
CLIP_NAME = re.compile(r"^[0-9a-f]{32}\.mp4$")


@dataclass(frozen=True)
class Question:
    """One question: ``number`` (1-based), the clip file name in ``media/``, and what it shows.

    ``start_s`` and ``duration_s`` are the excerpt's window in the source run video, in seconds.
    """

    number: int
    clip: str
    song: str
    method: str
    start_s: float
    duration_s: float
    source: str


@dataclass(frozen=True)
class Manifest:
    """A made study: its questions and how they were made."""

    folder: Path
    questions: tuple[Question, ...]
    methods: tuple[str, ...]
    clip_s: float
    seed: int
    reference: bool

    @property
    def media(self) -> Path:
        return self.folder / MEDIA_DIR

    def fingerprint(self) -> str:
        """A hash of the question table: a responses database belongs to exactly one study."""
        rows = [(q.number, q.clip, q.song, q.method, q.duration_s) for q in self.questions]
        return hashlib.sha256(json.dumps(rows).encode()).hexdigest()

    def to_json(self) -> dict:
        return {
            "format": FORMAT,
            "methods": list(self.methods),
            "clip_s": self.clip_s,
            "seed": self.seed,
            "reference": self.reference,
            "questions": [asdict(q) for q in self.questions],
        }


def read_manifest(folder: str | Path, *, check_media: bool = True) -> Manifest:
    """Read and check ``folder/manifest.json`` (and, by default, that every clip file exists).

    Raises
    ------
    StudyInputError
        No manifest, malformed JSON or fields, a clip name that is not an anonymous token, a missing clip.
    """
    folder = Path(folder)
    path = folder / MANIFEST_NAME
    if not folder.is_dir():
        raise StudyInputError(f"{folder}: study folder not found")
    if not path.is_file():
        raise StudyInputError(f"{folder}: no {MANIFEST_NAME}; make the study first with `singingbot study make`")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise StudyInputError(f"{path}: not valid JSON ({exc})") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise StudyInputError(f'{path}: not a study manifest (expected "format": "{FORMAT}")')
    try:
        questions = tuple(Question(**q) for q in data["questions"])
        manifest = Manifest(
            folder,
            questions,
            tuple(str(m) for m in data["methods"]),
            float(data["clip_s"]),
            int(data["seed"]),
            bool(data["reference"]),
        )
    except (KeyError, TypeError, ValueError) as exc:
        raise StudyInputError(f"{path}: malformed manifest ({exc.__class__.__name__}: {exc})") from None
    if not questions:
        raise StudyInputError(f"{path}: the manifest lists no questions")
    if [q.number for q in questions] != list(range(1, len(questions) + 1)):
        raise StudyInputError(f"{path}: question numbers must run 1..{len(questions)} in order")
    for q in questions:
        if not CLIP_NAME.match(q.clip):
            raise StudyInputError(f"{path}: question {q.number}: clip name {q.clip!r} is not an anonymous token")
        if q.method not in manifest.methods:
            raise StudyInputError(f"{path}: question {q.number}: method {q.method!r} is not in methods")
        if check_media and not (manifest.media / q.clip).is_file():
            raise StudyInputError(f"{manifest.media / q.clip}: clip of question {q.number} is missing")
    return manifest


def write_manifest(manifest: Manifest, path: Path) -> None:
    """Write the manifest JSON (callers write to a temporary folder that is renamed when complete)."""
    path.write_text(json.dumps(manifest.to_json(), indent=2) + "\n", encoding="utf-8")
