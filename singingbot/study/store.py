"""The responses database (stdlib ``sqlite3``, WAL): participants, served clips and answers, schema-versioned.

Every answer is one ``BEGIN IMMEDIATE`` transaction that checks it (current question, watch time,
server-side timing), stores it and, on the last question, marks the participant complete; a 2xx is
only sent after the commit, so an acknowledged answer survives the server being killed.
"""

import hashlib
import json
import secrets
import sqlite3
import threading
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from singingbot.study.errors import StudyInputError
from singingbot.study.manifest import Manifest

SCHEMA_VERSION = 1
# The client reports the seconds of the clip it played (the union of HTML5 ``video.played`` ranges);
# the server accepts an answer when that and its own clock both cover this fraction of the clip.
WATCH_FRACTION = 0.9
CLOCK_SLACK_S = 1.0

_SCHEMA = """
CREATE TABLE schema_version (version INTEGER NOT NULL);
CREATE TABLE study (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE questions (
    number INTEGER PRIMARY KEY, clip TEXT NOT NULL UNIQUE, song TEXT NOT NULL, method TEXT NOT NULL,
    duration_s REAL NOT NULL);
CREATE TABLE participants (
    id TEXT PRIMARY KEY, alias TEXT NOT NULL UNIQUE, created_at REAL NOT NULL, order_seed INTEGER NOT NULL,
    question_order TEXT NOT NULL, completed_at REAL);
CREATE TABLE views (
    participant TEXT NOT NULL REFERENCES participants(id), position INTEGER NOT NULL, served_at REAL NOT NULL,
    PRIMARY KEY (participant, position));
CREATE TABLE answers (
    participant TEXT NOT NULL REFERENCES participants(id), position INTEGER NOT NULL,
    question INTEGER NOT NULL REFERENCES questions(number),
    realism INTEGER NOT NULL CHECK (realism BETWEEN 1 AND 5),
    resonance INTEGER NOT NULL CHECK (resonance BETWEEN 1 AND 5),
    lipsync INTEGER NOT NULL CHECK (lipsync BETWEEN 1 AND 5),
    watched_s REAL NOT NULL, served_at REAL NOT NULL, submitted_at REAL NOT NULL,
    PRIMARY KEY (participant, position), UNIQUE (participant, question));
"""


class Rejected(Exception):
    """An answer or request the server refuses: an HTTP status (4xx) and a message for the participant."""

    def __init__(self, status: int, message: str):
        super().__init__(message)
        self.status = status
        self.message = message


@dataclass(frozen=True)
class Participant:
    """One participant's state: their question order (manifest numbers) and how many they answered."""

    id: str
    order: tuple[int, ...]
    answered: int
    completed: bool


@dataclass(frozen=True)
class Answer:
    """One stored rating row of a complete submission (for the report and CSV export)."""

    participant: str
    question: int
    song: str
    method: str
    realism: int
    resonance: int
    lipsync: int
    watched_s: float
    submitted_at: float


def alias_of(participant_id: str) -> str:
    """The pseudonym exported for a participant (the id itself is their session secret)."""
    return "p" + hashlib.sha256(participant_id.encode()).hexdigest()[:10]


class StudyStore:
    """A responses database file.

    Parameters
    ----------
    path : the SQLite file (created with the schema if absent or empty)
    manifest : the study being served; its questions are stored on first use and must match afterwards.
        Without it (the report) the file must already be a study database.
    """

    def __init__(self, path: str | Path, manifest: Manifest | None = None):
        self.path = Path(path)
        self._write_lock = threading.Lock()
        if manifest is None and not self.path.is_file():
            raise StudyInputError(f"{self.path}: responses database not found")
        try:
            with self._connect() as db:
                self._prepare(db, manifest)
        except sqlite3.DatabaseError as exc:
            raise StudyInputError(f"{self.path}: not a usable SQLite responses database ({exc})") from None

    # -- connection and schema -----------------------------------------------------------------------------
    def _connect(self) -> sqlite3.Connection:
        db = sqlite3.connect(self.path, timeout=30.0, isolation_level=None, check_same_thread=False)
        db.execute("PRAGMA busy_timeout = 30000")
        db.execute("PRAGMA foreign_keys = ON")
        db.execute("PRAGMA synchronous = FULL")  # per connection: a commit is on disk before the 201 goes out
        return db

    @contextmanager
    def _transaction(self) -> Iterator[sqlite3.Connection]:
        with self._write_lock:
            db = self._connect()
            try:
                db.execute("BEGIN IMMEDIATE")
                yield db
                db.execute("COMMIT")
            except BaseException:
                if db.in_transaction:
                    db.execute("ROLLBACK")
                raise
            finally:
                db.close()

    def _prepare(self, db: sqlite3.Connection, manifest: Manifest | None) -> None:
        tables = {r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        if not tables:
            if manifest is None:
                raise StudyInputError(f"{self.path}: empty database, no study responses in it")
            db.execute("PRAGMA journal_mode = WAL")  # persistent: stored in the file
            db.execute("BEGIN IMMEDIATE")
            for statement in filter(str.strip, _SCHEMA.split(";")):
                db.execute(statement)
            db.execute("INSERT INTO schema_version VALUES (?)", (SCHEMA_VERSION,))
            db.execute("INSERT INTO study VALUES ('fingerprint', ?)", (manifest.fingerprint(),))
            db.executemany(
                "INSERT INTO questions VALUES (?, ?, ?, ?, ?)",
                [(q.number, q.clip, q.song, q.method, q.duration_s) for q in manifest.questions],
            )
            db.execute("COMMIT")
            return
        if "schema_version" not in tables:
            raise StudyInputError(f"{self.path}: not a study responses database (no schema_version table)")
        row = db.execute("SELECT version FROM schema_version").fetchone()
        if row is None or row[0] != SCHEMA_VERSION:
            raise StudyInputError(
                f"{self.path}: responses schema version {row[0] if row else 'missing'}, this singingbot reads version "
                f"{SCHEMA_VERSION}"
            )
        if manifest is not None:
            db.execute("PRAGMA journal_mode = WAL")
            stored = db.execute("SELECT value FROM study WHERE key = 'fingerprint'").fetchone()
            if stored is None or stored[0] != manifest.fingerprint():
                raise StudyInputError(
                    f"{self.path}: holds responses to another study (its questions differ from "
                    f"{manifest.folder}/manifest.json); use a new --db"
                )

    # -- participants ------------------------------------------------------------------------------------------
    def create_participant(self, order: Sequence[int], order_seed: int) -> str:
        """Store a consenting participant with their question order; returns their id (a session secret)."""
        pid = secrets.token_urlsafe(24)
        with self._transaction() as db:
            db.execute(
                "INSERT INTO participants VALUES (?, ?, ?, ?, ?, NULL)",
                (pid, alias_of(pid), time.time(), int(order_seed), json.dumps([int(q) for q in order])),
            )
        return pid

    def participant(self, pid: str | None) -> Participant | None:
        """A participant's state, or None for an unknown id."""
        if not pid:
            return None
        db = self._connect()
        try:
            row = db.execute("SELECT question_order, completed_at FROM participants WHERE id = ?", (pid,)).fetchone()
            if row is None:
                return None
            (answered,) = db.execute("SELECT COUNT(*) FROM answers WHERE participant = ?", (pid,)).fetchone()
        finally:
            db.close()
        return Participant(pid, tuple(json.loads(row[0])), int(answered), row[1] is not None)

    def serve(self, pid: str, position: int) -> float:
        """Record (once) when a participant's question at ``position`` was first served; returns that time."""
        with self._transaction() as db:
            db.execute("INSERT OR IGNORE INTO views VALUES (?, ?, ?)", (pid, position, time.time()))
            (served,) = db.execute(
                "SELECT served_at FROM views WHERE participant = ? AND position = ?", (pid, position)
            ).fetchone()
        return float(served)

    def submit(self, pid: str, position: int, ratings: dict[str, int], watched_s: float) -> Participant:
        """Check and store one answer in one transaction.

        Raises
        ------
        Rejected
            401 unknown participant; 409 already complete, a question answered before, or not the current one;
            422 the clip was not watched (client's watched time or the server's clock).
        """
        now = time.time()
        with self._transaction() as db:
            row = db.execute("SELECT question_order, completed_at FROM participants WHERE id = ?", (pid,)).fetchone()
            if row is None:
                raise Rejected(401, "unknown participant: open the consent page to start the study")
            order = json.loads(row[0])
            if row[1] is not None:
                raise Rejected(409, "this participant has already completed the study; answers cannot be changed")
            (answered,) = db.execute("SELECT COUNT(*) FROM answers WHERE participant = ?", (pid,)).fetchone()
            if not 0 <= position < len(order):
                raise Rejected(422, f"position {position} is outside the study's 0..{len(order) - 1}")
            if position < answered:
                raise Rejected(409, f"question {position + 1} was already answered (duplicate submission)")
            if position > answered:
                raise Rejected(409, f"question {position + 1} is not the current question ({answered + 1})")
            view = db.execute(
                "SELECT served_at FROM views WHERE participant = ? AND position = ?", (pid, position)
            ).fetchone()
            if view is None:
                raise Rejected(409, f"question {position + 1} was never served to this participant")
            number = order[position]
            (duration,) = db.execute("SELECT duration_s FROM questions WHERE number = ?", (number,)).fetchone()
            elapsed = now - view[0]
            need = WATCH_FRACTION * duration
            if watched_s < need:
                raise Rejected(
                    422, f"watched {watched_s:.2f} s of the {duration:.2f} s clip: watch the whole clip before rating"
                )
            if watched_s > duration + CLOCK_SLACK_S:
                raise Rejected(422, f"watched_s {watched_s:.2f} s is longer than the {duration:.2f} s clip")
            if elapsed < need:
                raise Rejected(
                    422,
                    f"answer came {elapsed:.2f} s after the clip was served, less than its {duration:.2f} s length",
                )
            db.execute(
                "INSERT INTO answers VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (
                    pid,
                    position,
                    number,
                    ratings["realism"],
                    ratings["resonance"],
                    ratings["lipsync"],
                    watched_s,
                    view[0],
                    now,
                ),
            )
            completed = position == len(order) - 1
            if completed:
                db.execute("UPDATE participants SET completed_at = ? WHERE id = ?", (now, pid))
        return Participant(pid, tuple(order), position + 1, completed)

    # -- reading --------------------------------------------------------------------------------------------------
    def counts(self) -> dict[str, int]:
        """``participants`` (consented), ``complete`` (all questions answered), ``answers`` (stored ratings)."""
        db = self._connect()
        try:
            (n,) = db.execute("SELECT COUNT(*) FROM participants").fetchone()
            (done,) = db.execute("SELECT COUNT(*) FROM participants WHERE completed_at IS NOT NULL").fetchone()
            (answers,) = db.execute("SELECT COUNT(*) FROM answers").fetchone()
        finally:
            db.close()
        return {"participants": int(n), "complete": int(done), "answers": int(answers)}

    def complete_answers(self) -> list[Answer]:
        """Every rating of the complete submissions, ordered by completion time, then question number."""
        db = self._connect()
        try:
            rows = db.execute(
                """SELECT p.alias, a.question, q.song, q.method, a.realism, a.resonance, a.lipsync, a.watched_s,
                          a.submitted_at
                   FROM answers a JOIN participants p ON p.id = a.participant JOIN questions q ON q.number = a.question
                   WHERE p.completed_at IS NOT NULL
                   ORDER BY p.completed_at, p.alias, a.question"""
            ).fetchall()
        except sqlite3.DatabaseError as exc:
            raise StudyInputError(f"{self.path}: cannot read answers ({exc})") from None
        finally:
            db.close()
        return [Answer(*r) for r in rows]
