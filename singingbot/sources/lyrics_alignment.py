"""Forced alignment of known lyrics with pocketsphinx (its bundled en-us model; no network).

Free recognition fails on singing, but forced alignment of the right words still places the phones.
The audio is streamed twice through the decoder (word alignment, then phone alignment), in 10 s
blocks of 16 kHz 16-bit PCM. Words missing from the CMU dictionary are dropped and reported.

The phones then sharpen the audio driver's visemes (:func:`phone_targets`): vowel phones set the vowel
class, P/B/M force a lip closure, F/V tuck the lower lip, W/UW/OW round the lips.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from singingbot.errors import ConfigError, MissingResourceError
from singingbot.io.audio import iter_audio_blocks

PHONE_RATE = 100.0
"""pocketsphinx frames per second."""

VOWEL_OF_PHONE: dict[str, dict[str, float]] = {
    "AA": {"a": 1.0}, "AE": {"a": 0.6, "e": 0.4}, "AH": {"a": 0.6, "e": 0.4}, "AO": {"o": 0.8, "a": 0.2},
    "AW": {"a": 0.6, "u": 0.4}, "AY": {"a": 0.6, "i": 0.4}, "EH": {"e": 1.0}, "ER": {"o": 0.5, "e": 0.5},
    "EY": {"e": 0.7, "i": 0.3}, "IH": {"i": 0.6, "e": 0.4}, "IY": {"i": 1.0}, "OW": {"o": 0.8, "u": 0.2},
    "OY": {"o": 0.7, "i": 0.3}, "UH": {"u": 0.7, "o": 0.3}, "UW": {"u": 1.0}, "W": {"u": 1.0},
}  # fmt: skip
"""Vowel-class mix per ARPAbet phone (W is rounded like /u/)."""

BILABIALS = frozenset({"P", "B", "M"})
LABIODENTALS = frozenset({"F", "V"})


@dataclass(frozen=True)
class PhoneSegment:
    """One aligned phone: ARPAbet name (no stress digit), start and end in seconds, and its word."""

    phone: str
    start: float
    end: float
    word: str


LYRICS_FILE_SUFFIXES = (".txt", ".lab", ".lrc")
"""Endings that make a ``--lyrics`` value a file name, not words."""


def looks_like_path(text: str) -> bool:
    """True for one line that ends like a lyrics file or holds a path separator and no space."""
    one_line = "\n" not in text and len(text) < 1024
    has_separator = ("/" in text or "\\" in text) and not any(c.isspace() for c in text.strip())
    return one_line and (text.strip().lower().endswith(LYRICS_FILE_SUFFIXES) or has_separator)


def read_lyrics_file(path: str | Path) -> str:
    """The text of a lyrics file (UTF-8; undecodable bytes replaced); ConfigError naming it if missing, empty
    or unreadable."""
    path = Path(path)
    if not path.exists():
        raise ConfigError(f"{path}: lyrics file not found")
    if not path.is_file():
        raise ConfigError(f"{path}: lyrics file is a folder, expected a text file")
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read the lyrics file: {exc.strerror or exc}") from None
    if not text.strip():
        raise ConfigError(f"{path}: lyrics file is empty")
    return text


def read_lyrics(text_or_file: str) -> str:
    """The lyrics text: the file's content if ``text_or_file`` names an existing file, else the text itself.

    Raises
    ------
    ConfigError
        If the value looks like a file name (:func:`looks_like_path`) but no such file exists, so a
        mistyped path is not sung as words.
    """
    candidate = Path(text_or_file)
    try:
        if len(text_or_file) < 1024 and candidate.is_file():
            return read_lyrics_file(candidate)
    except OSError:
        pass
    if looks_like_path(text_or_file):
        raise ConfigError(
            f"{text_or_file}: lyrics file not found (--lyrics takes the words themselves or an existing file; "
            "--lyrics-file takes only a file)"
        )
    return text_or_file


def _words(text: str) -> list[str]:
    return re.findall(r"[a-z]+(?:'[a-z]+)?", text.lower())


def align_lyrics(song: str | Path, lyrics: str) -> tuple[list[PhoneSegment], list[str]]:
    """Align ``lyrics`` (text) to the audio of ``song``.

    Returns
    -------
    phones : list of PhoneSegment
        In time order, silences omitted.
    unknown : list of str
        Lyrics words not in the pocketsphinx dictionary (dropped before alignment).

    Raises
    ------
    MissingResourceError
        pocketsphinx is not installed.
    ConfigError
        No lyrics word is in the dictionary.
    """
    try:
        from pocketsphinx import Decoder
    except ImportError:
        raise MissingResourceError(
            "--lyrics needs pocketsphinx (its en-us model does the forced alignment); "
            "install it with 'pip install pocketsphinx==5.1.1'"
        ) from None
    decoder = Decoder(samprate=16000, bestpath=False, loglevel="FATAL")
    words = _words(lyrics)
    known = [w for w in words if decoder.lookup_word(w) is not None]
    unknown = sorted({w for w in words if decoder.lookup_word(w) is None})
    if not known:
        raise ConfigError(f"lyrics: none of the {len(words)} word(s) are in the pocketsphinx en-us dictionary")
    decoder.set_align_text(" ".join(known))
    _decode(decoder, song)
    decoder.set_alignment()
    _decode(decoder, song)
    alignment = decoder.get_alignment()
    phones: list[PhoneSegment] = []
    if alignment is None:
        return phones, unknown
    for word in alignment:
        for phone in word:
            name = re.sub(r"\d", "", phone.name).upper()
            if name in ("SIL", "+SPN+", "+NSN+") or word.name.startswith("<"):
                continue
            start = phone.start / PHONE_RATE
            phones.append(
                PhoneSegment(name, start, start + phone.duration / PHONE_RATE, re.sub(r"\(\d+\)", "", word.name))
            )
    return phones, unknown


def _decode(decoder: object, song: str | Path) -> None:
    decoder.start_utt()  # type: ignore[attr-defined]
    for block in iter_audio_blocks(song, sample_rate=16000, block_seconds=10.0):
        pcm = (np.clip(block, -1.0, 1.0) * 32767).astype("<i2").tobytes()
        decoder.process_raw(pcm, no_search=False, full_utt=False)  # type: ignore[attr-defined]
    decoder.end_utt()  # type: ignore[attr-defined]


def phone_targets(phones: list[PhoneSegment], n_frames: int, rate: float, vowels: tuple[str, ...]) -> tuple:
    """Per-frame targets from aligned phones at ``rate`` Hz.

    Returns
    -------
    vowel_mix : np.ndarray, shape (T, len(vowels))
        Vowel-class weights where a vowel-like phone is aligned, 0 elsewhere.
    has_vowel : np.ndarray of bool, shape (T,)
    closure : np.ndarray, shape (T,)
        1 over bilabial phones (their middle 80 %), 0 elsewhere.
    labiodental : np.ndarray, shape (T,)
        1 over F/V phones.
    """
    mix = np.zeros((n_frames, len(vowels)))
    closure = np.zeros(n_frames)
    labio = np.zeros(n_frames)
    index = {v: k for k, v in enumerate(vowels)}
    for seg in phones:
        a = int(np.floor(seg.start * rate))
        b = max(a + 1, int(np.ceil(seg.end * rate)))
        a, b = max(0, a), min(n_frames, b)
        if a >= b:
            continue
        if seg.phone in VOWEL_OF_PHONE:
            for v, w in VOWEL_OF_PHONE[seg.phone].items():
                mix[a:b, index[v]] = w
        elif seg.phone in BILABIALS:
            pad = int(0.1 * (b - a))
            closure[a + pad : max(a + pad + 1, b - pad)] = 1.0
        elif seg.phone in LABIODENTALS:
            labio[a:b] = 1.0
    return mix, mix.sum(axis=1) > 0, closure, labio
