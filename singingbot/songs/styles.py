"""Singing styles: how a melody is performed (tempo, loudness, range, vibrato)."""

from dataclasses import dataclass

from singingbot.errors import SongInputError


@dataclass(frozen=True)
class SingingStyle:
    """Performance parameters applied on top of a melody.

    Attributes
    ----------
    name : str
    tempo_scale : float
        Multiplies the melody's bpm (> 1 is faster).
    rms_dbfs : float
        Target RMS loudness of the sung parts, dB relative to full scale (e.g. -20).
    range_scale : float
        Intervals around the melody's median pitch are multiplied by this (< 1 narrower).
    transpose : float
        Semitones added to every note.
    vibrato_cents : float
        Vibrato depth (peak deviation, cents); used by the vocoder engine.
    vibrato_hz : float
        Vibrato rate in Hz.
    mode : str
        Scale the corpus generator draws melodies from: ``"major"`` or ``"minor"``.
    """

    name: str
    tempo_scale: float
    rms_dbfs: float
    range_scale: float
    transpose: float
    vibrato_cents: float
    vibrato_hz: float
    mode: str


SINGING_STYLES: dict[str, SingingStyle] = {
    "neutral": SingingStyle("neutral", 1.00, -18.0, 1.0, 0.0, 0.0, 5.0, "major"),
    "tender": SingingStyle("tender", 0.75, -24.0, 0.6, 0.0, 20.0, 5.0, "major"),
    "joyful": SingingStyle("joyful", 1.30, -16.0, 1.3, 3.0, 15.0, 6.0, "major"),
    "sad": SingingStyle("sad", 0.65, -26.0, 0.7, -3.0, 30.0, 4.5, "minor"),
    "powerful": SingingStyle("powerful", 1.10, -11.0, 1.6, 2.0, 45.0, 5.5, "major"),
}

BENCHMARK_STYLES: tuple[str, ...] = ("tender", "joyful", "sad", "powerful")


def get_singing_style(style: str | SingingStyle) -> SingingStyle:
    """Look up a style by name (see :data:`SINGING_STYLES`) or pass a :class:`SingingStyle` through."""
    if isinstance(style, SingingStyle):
        return style
    try:
        return SINGING_STYLES[style]
    except KeyError:
        raise SongInputError(f"style {style!r}: expected one of {', '.join(SINGING_STYLES)}") from None
