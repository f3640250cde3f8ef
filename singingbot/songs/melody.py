"""Melodies and lyrics: notes in scientific pitch (A4 = 440 Hz), durations in beats, hyphenated syllables."""

import re
from dataclasses import dataclass

from singingbot.errors import SongInputError

_NOTE_RE = re.compile(r"^([A-Ga-g])([#b]?)(-?\d)$")
_OFFSETS = {"C": 0, "D": 2, "E": 4, "F": 5, "G": 7, "A": 9, "B": 11}


def note_to_midi(name: str) -> int:
    """Convert a note name in scientific pitch notation to a MIDI number.

    Parameters
    ----------
    name : str
        e.g. ``"A4"`` (= 69 = 440 Hz), ``"C#5"``, ``"Bb3"``.

    Returns
    -------
    int
        MIDI note number (C4 = 60).
    """
    m = _NOTE_RE.match(name.strip())
    if not m:
        raise SongInputError(f"note {name!r}: expected a name like 'A4', 'C#5' or 'Bb3'")
    letter, accidental, octave = m.groups()
    semis = _OFFSETS[letter.upper()] + {"": 0, "#": 1, "b": -1}[accidental]
    return 12 * (int(octave) + 1) + semis


_NAMES = ("C", "C#", "D", "Eb", "E", "F", "F#", "G", "Ab", "A", "Bb", "B")


def midi_to_note(midi: int) -> str:
    """Name of an integer MIDI note in scientific pitch notation (60 -> ``"C4"``)."""
    m = int(round(midi))
    return f"{_NAMES[m % 12]}{m // 12 - 1}"


def midi_to_hz(midi: float) -> float:
    """Frequency in Hz of a (possibly fractional) MIDI note number, with A4 = 69 = 440 Hz."""
    return 440.0 * 2.0 ** ((float(midi) - 69.0) / 12.0)


def hz_to_midi(hz: float) -> float:
    """Inverse of :func:`midi_to_hz` (fractional MIDI number)."""
    import math

    if hz <= 0:
        raise SongInputError(f"frequency {hz} Hz: expected a positive number")
    return 69.0 + 12.0 * math.log2(hz / 440.0)


@dataclass(frozen=True)
class Note:
    """One note of a melody.

    Attributes
    ----------
    midi : float or None
        Pitch as a MIDI number (fractional allowed); ``None`` is a rest.
    beats : float
        Duration in beats (> 0).
    """

    midi: float | None
    beats: float

    @property
    def is_rest(self) -> bool:
        return self.midi is None


@dataclass(frozen=True)
class Melody:
    """A monophonic melody: notes and a tempo.

    Attributes
    ----------
    notes : tuple of Note
        In order; rests are notes with ``midi=None``.
    bpm : float
        Beats per minute (one beat lasts ``60 / bpm`` seconds).
    """

    notes: tuple[Note, ...]
    bpm: float = 100.0

    def __post_init__(self) -> None:
        if not self.notes:
            raise SongInputError("melody: expected at least one note")
        if not self.bpm > 0:
            raise SongInputError(f"melody bpm {self.bpm}: expected a positive number")
        for i, n in enumerate(self.notes):
            if not n.beats > 0:
                raise SongInputError(f"melody note {i}: beats {n.beats} must be > 0")

    @property
    def seconds_per_beat(self) -> float:
        return 60.0 / self.bpm

    @property
    def duration(self) -> float:
        """Total duration in seconds."""
        return sum(n.beats for n in self.notes) * self.seconds_per_beat

    @property
    def n_sung(self) -> int:
        """Number of non-rest notes (one syllable each)."""
        return sum(1 for n in self.notes if not n.is_rest)

    def onsets(self) -> list[float]:
        """Start time in seconds of every note."""
        t, out = 0.0, []
        for n in self.notes:
            out.append(t)
            t += n.beats * self.seconds_per_beat
        return out

    def to_text(self) -> str:
        """Inverse of :meth:`parse` for integer pitches: ``"C4:1 R:0.5 ..."``."""
        return " ".join(f"{'R' if n.midi is None else midi_to_note(int(n.midi))}:{n.beats:g}" for n in self.notes)

    @classmethod
    def parse(cls, text: str, bpm: float = 100.0) -> "Melody":
        """Parse ``"C4:1 E4:0.5 R:1 G4:2"`` (note:beats; ``R`` is a rest)."""
        notes = []
        for tok in text.split():
            name, _, beats = tok.partition(":")
            try:
                b = float(beats) if beats else 1.0
            except ValueError:
                raise SongInputError(f"melody token {tok!r}: expected NOTE:BEATS, e.g. 'C4:1'") from None
            notes.append(Note(None if name.upper() == "R" else float(note_to_midi(name)), b))
        return cls(tuple(notes), bpm)


def split_words(lyrics: str) -> list[list[str]]:
    """Split lyrics into words, each a list of syllables (hyphens separate syllables).

    ``"hap-py day"`` -> ``[["hap", "py"], ["day"]]``. Punctuation other than apostrophes is dropped.
    """
    words = []
    for raw in lyrics.split():
        sylls = [re.sub(r"[^\w']", "", s) for s in raw.split("-")]
        sylls = [s for s in sylls if s]
        if sylls:
            words.append(sylls)
    return words


def syllables(lyrics: str) -> list[str]:
    """Flat list of syllables of ``lyrics`` (see :func:`split_words`)."""
    return [s for w in split_words(lyrics) for s in w]


def check_alignment(lyrics: str, melody: Melody) -> None:
    """Raise :class:`SongInputError` unless there is exactly one syllable per sung note."""
    n = len(syllables(lyrics))
    if n != melody.n_sung:
        raise SongInputError(
            f"lyrics have {n} syllables but the melody has {melody.n_sung} sung notes: expected one syllable per note"
        )
