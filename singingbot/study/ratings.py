"""The ratings of complete submissions, from the responses database or from a responses CSV, and CSV export.

CSV: one row per rating, ``participant,question,song,method,realism,resonance,lipsync,watched_s,submitted_at``
(participant = pseudonym, question = manifest number, ratings integers 1-5, watched_s seconds,
submitted_at ISO 8601 UTC).
"""

import csv
import datetime as dt
import math
from dataclasses import dataclass
from pathlib import Path

from singingbot.io.outputs import atomic_output
from singingbot.study.errors import StudyInputError
from singingbot.study.paper import method_order
from singingbot.study.store import Answer, StudyStore

CSV_COLUMNS = (
    "participant",
    "question",
    "song",
    "method",
    "realism",
    "resonance",
    "lipsync",
    "watched_s",
    "submitted_at",
)
RATING_COLUMNS = ("realism", "resonance", "lipsync")


@dataclass(frozen=True)
class Ratings:
    """Every rating of the complete submissions.

    Attributes
    ----------
    rows : tuple of Answer
    methods : method names, the paper's rows first
    participants : pseudonyms of the complete submissions, in order of first appearance
    n_questions : questions per complete submission
    dropped : participants left out as incomplete (CSV input only; the database query keeps only complete ones)
    source : where the ratings came from
    """

    rows: tuple[Answer, ...]
    methods: tuple[str, ...]
    participants: tuple[str, ...]
    n_questions: int
    dropped: int
    source: str


def _bundle(rows: list[Answer], source: str, dropped: int = 0) -> Ratings:
    if not rows:
        raise StudyInputError(f"{source}: no complete submissions to report")
    participants = tuple(dict.fromkeys(r.participant for r in rows))
    n_questions = len({r.question for r in rows})
    return Ratings(
        tuple(rows), tuple(method_order([r.method for r in rows])), participants, n_questions, dropped, source
    )


def iso_utc(epoch_s: float) -> str:
    """``2026-12-15T06:30:00.123Z``."""
    return dt.datetime.fromtimestamp(epoch_s, dt.UTC).isoformat(timespec="milliseconds").replace("+00:00", "Z")


def load_ratings(*, db: str | Path | None = None, csv_path: str | Path | None = None) -> Ratings:
    """Ratings of the complete submissions in a responses database or a responses CSV (exactly one of them)."""
    if (db is None) == (csv_path is None):
        raise StudyInputError("give exactly one of --db and --from-csv")
    if db is not None:
        return _bundle(StudyStore(db).complete_answers(), str(db))
    return read_ratings_csv(csv_path)


def _cell_int(path: Path, line: int, column: str, text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise StudyInputError(f"{path} line {line}: {column} {text!r} is not an integer 1-5") from None
    if not 1 <= value <= 5:
        raise StudyInputError(f"{path} line {line}: {column} {value} is outside 1-5")
    return value


def read_ratings_csv(path: str | Path) -> Ratings:
    """Read a responses CSV (the ``--export-csv`` format); participants missing any question are dropped."""
    path = Path(path)
    if not path.is_file():
        raise StudyInputError(f"{path}: responses CSV not found")
    try:
        with path.open(newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            header = next(reader, None)
            if header is None or tuple(h.strip() for h in header) != CSV_COLUMNS:
                raise StudyInputError(
                    f"{path}: expected the header {','.join(CSV_COLUMNS)}, got {','.join(header or [])}"
                )
            rows, seen, method_of = [], set(), {}
            for line, cells in enumerate(reader, start=2):
                if not cells or all(not c.strip() for c in cells):
                    continue
                if len(cells) != len(CSV_COLUMNS):
                    raise StudyInputError(f"{path} line {line}: {len(cells)} cells, expected {len(CSV_COLUMNS)}")
                cell = dict(zip(CSV_COLUMNS, (c.strip() for c in cells), strict=True))
                try:
                    question = int(cell["question"])
                    watched = float(cell["watched_s"])
                    submitted = dt.datetime.fromisoformat(cell["submitted_at"]).timestamp()
                except ValueError as exc:
                    raise StudyInputError(f"{path} line {line}: {exc}") from None
                if not math.isfinite(watched):
                    raise StudyInputError(f"{path} line {line}: watched_s {cell['watched_s']!r} is not finite")
                ratings = [_cell_int(path, line, c, cell[c]) for c in RATING_COLUMNS]
                key = (cell["participant"], question)
                if key in seen:
                    raise StudyInputError(f"{path} line {line}: participant {key[0]} rated question {question} twice")
                seen.add(key)
                if method_of.setdefault(question, cell["method"]) != cell["method"]:
                    raise StudyInputError(
                        f"{path} line {line}: question {question} is {cell['method']!r} here but "
                        f"{method_of[question]!r} before"
                    )
                rows.append(
                    Answer(cell["participant"], question, cell["song"], cell["method"], *ratings, watched, submitted)
                )
    except UnicodeDecodeError:
        raise StudyInputError(f"{path}: not a UTF-8 text CSV") from None
    n_questions = len(method_of)
    count: dict[str, int] = {}
    for r in rows:
        count[r.participant] = count.get(r.participant, 0) + 1
    complete = {p for p, n in count.items() if n == n_questions}
    return _bundle([r for r in rows if r.participant in complete], str(path), len(count) - len(complete))


def write_ratings_csv(ratings: Ratings, path: str | Path) -> None:
    """Write one row per rating (written under a temporary name, renamed when complete)."""
    path = Path(path)
    with atomic_output(path) as tmp, tmp.open("w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(CSV_COLUMNS)
        for r in ratings.rows:
            writer.writerow(
                [
                    r.participant,
                    r.question,
                    r.song,
                    r.method,
                    r.realism,
                    r.resonance,
                    r.lipsync,
                    f"{r.watched_s:.3f}",
                    iso_utc(r.submitted_at),
                ]
            )
