"""``synthesize``: lyrics + melody + language + style -> sung waveform, offline and deterministic."""

import numpy as np

from singingbot.errors import MissingResourceError, SongInputError
from singingbot.songs.audio_ops import normalize_loudness, resample
from singingbot.songs.espeak import ESPEAK_VOICES, sing_espeak
from singingbot.songs.festival import festival_available, sing_festival
from singingbot.songs.melody import Melody, Note, check_alignment, midi_to_hz, split_words
from singingbot.songs.styles import SingingStyle, get_singing_style

ENGINES = ("auto", "festival", "espeak")
LANGUAGES: tuple[str, ...] = tuple(ESPEAK_VOICES)
TAIL_SECONDS = 0.15


def apply_style(melody: Melody, style: SingingStyle) -> Melody:
    """Apply a style to a melody: tempo scale, range scale around the median pitch, transpose."""
    pitches = [n.midi for n in melody.notes if n.midi is not None]
    center = float(np.median(pitches)) if pitches else 0.0
    notes = tuple(
        Note(None if n.midi is None else center + (n.midi - center) * style.range_scale + style.transpose, n.beats)
        for n in melody.notes
    )
    return Melody(notes, melody.bpm * style.tempo_scale)


def melody_note_events(melody: Melody) -> list[tuple[float | None, float]]:
    """``(hz or None, seconds)`` per note."""
    spb = melody.seconds_per_beat
    return [(None if n.midi is None else midi_to_hz(n.midi), n.beats * spb) for n in melody.notes]


def choose_engine(language: str, engine: str) -> str:
    """Resolve ``"auto"``: Festival for English when installed, espeak-ng + WORLD otherwise."""
    if engine not in ENGINES:
        raise SongInputError(f"engine {engine!r}: expected one of {', '.join(ENGINES)}")
    if language not in ESPEAK_VOICES:
        raise SongInputError(f"language {language!r}: expected one of {', '.join(ESPEAK_VOICES)}")
    if engine == "festival" and language != "en":
        raise SongInputError(f"engine 'festival' sings English only, not {language!r}: use engine 'espeak'")
    if engine == "auto":
        return "festival" if language == "en" and festival_available() else "espeak"
    return engine


def check_sample_rate(sample_rate: int) -> int:
    """``sample_rate`` in Hz if the synthesizers can sing at it (8000-48000), else SongInputError."""
    if not 8000 <= int(sample_rate) <= 48000:
        raise SongInputError(f"sample rate {sample_rate} Hz: expected 8000-48000")
    return int(sample_rate)


def synthesize(
    lyrics: str,
    melody: Melody,
    *,
    language: str = "en",
    style: str | SingingStyle = "neutral",
    seed: int = 0,
    engine: str = "auto",
    sample_rate: int = 16000,
) -> tuple[np.ndarray, int]:
    """Sing ``lyrics`` on ``melody``.

    Parameters
    ----------
    lyrics : str
        Words separated by spaces, syllables by hyphens (``"hap-py day"``); exactly one syllable per sung note.
    melody : Melody
        Notes (MIDI pitch, beats) and bpm, before the style is applied.
    language : str
        ISO code, one of :data:`LANGUAGES`.
    style : str or SingingStyle
        ``neutral``, ``tender``, ``joyful``, ``sad``, ``powerful`` (tempo, loudness, range, vibrato).
    seed : int
        Seeds vibrato phases; same arguments and seed give identical samples.
    engine : str
        ``auto`` (Festival for English, else espeak-ng + WORLD), ``festival`` or ``espeak``.
    sample_rate : int
        Output rate in Hz.

    Returns
    -------
    samples : ndarray (N,) float32 in [-1, 1]
        Length ``round((performed duration + 0.15 s) * sample_rate)``.
    sample_rate : int
    """
    check_sample_rate(sample_rate)
    st = get_singing_style(style)
    check_alignment(lyrics, melody)
    eng = choose_engine(language, engine)
    played = apply_style(melody, st)
    events = melody_note_events(played)
    if any(hz is not None and not 50.0 <= hz <= 1200.0 for hz, _ in events):
        raise SongInputError("melody: after the style's range/transpose a note lies outside 50-1200 Hz")
    rng = np.random.default_rng(seed)
    if eng == "festival":
        # One token per syllable: Festival's singing mode mis-times syllables inside a multi-syllable word (in
        # "a-long" on two 1 s notes it sang "a" for 0.4 s and "long" from 0.5 s), so each syllable is its own word.
        x, sr = sing_festival([[s] for w in split_words(lyrics) for s in w], events)
        x = resample(x, sr, sample_rate)
        if st.vibrato_cents > 0:
            from singingbot.songs.vocoder import add_vibrato

            try:
                x = add_vibrato(x, sample_rate, st.vibrato_cents, st.vibrato_hz, float(rng.uniform(0, 2 * np.pi)))
            except MissingResourceError:
                pass  # Festival alone still sings the notes; vibrato needs pyworld
    else:
        sylls = [s for w in split_words(lyrics) for s in w]
        x = sing_espeak(sylls, events, language, sample_rate, st.vibrato_cents, st.vibrato_hz, rng)
    n = int(round((played.duration + TAIL_SECONDS) * sample_rate))
    x = x[:n] if len(x) >= n else np.pad(x, (0, n - len(x)))
    fade = int(0.05 * sample_rate)
    x[-fade:] *= np.linspace(1.0, 0.0, fade, dtype=np.float32)
    return normalize_loudness(x, sample_rate, st.rms_dbfs), sample_rate
