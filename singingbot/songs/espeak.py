"""espeak-ng engine: speak each syllable, then re-sing it on its note with the WORLD vocoder."""

import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import soundfile as sf

import singingbot.songs.vocoder as vocoder
from singingbot.errors import MissingResourceError, SongInputError
from singingbot.songs.audio_ops import resample, trim_silence

ESPEAK_VOICES: dict[str, str] = {
    "en": "en-us",
    "es": "es",
    "fr": "fr-fr",
    "de": "de",
    "it": "it",
    "pt": "pt",
    "nl": "nl",
    "sv": "sv",
    "pl": "pl",
    "fi": "fi",
    "eo": "eo",
}


def espeak_available() -> bool:
    """True when ``espeak-ng`` is on PATH."""
    return shutil.which("espeak-ng") is not None


def speak(text: str, language: str, sample_rate: int, words_per_minute: int = 140) -> np.ndarray:
    """Speak ``text`` with espeak-ng; float32 mono at ``sample_rate``, leading/trailing silence trimmed."""
    if language not in ESPEAK_VOICES:
        raise SongInputError(f"language {language!r}: expected one of {', '.join(ESPEAK_VOICES)}")
    if not espeak_available():
        raise MissingResourceError("espeak-ng not found: install the Debian package 'espeak-ng'")
    with tempfile.TemporaryDirectory(prefix="singingbot-espeak-") as tmp:
        out = Path(tmp) / "s.wav"
        proc = subprocess.run(
            ["espeak-ng", "-v", ESPEAK_VOICES[language], "-s", str(words_per_minute), "-w", str(out), "--", text],
            capture_output=True,
            text=True,
            timeout=60,
        )
        if proc.returncode != 0 or not out.exists():
            raise MissingResourceError(f"espeak-ng failed on {text!r} ({language}): {proc.stderr.strip()[:200]}")
        x, sr = sf.read(str(out), dtype="float32", always_2d=True)
    x = resample(x.mean(axis=1), int(sr), sample_rate)
    x = trim_silence(x, sample_rate)
    if len(x) < int(0.03 * sample_rate):
        raise SongInputError(f"espeak-ng produced no sound for the syllable {text!r} ({language})")
    return x


def sing_espeak(
    sylls: list[str],
    events: list[tuple[float | None, float]],
    language: str,
    sample_rate: int,
    vib_cents: float,
    vib_hz: float,
    rng: np.random.Generator,
) -> np.ndarray:
    """Sing syllables on notes (one per sung event; rests are silence); float32 at ``sample_rate``."""
    cache: dict[str, np.ndarray] = {}
    parts: list[np.ndarray] = []
    it = iter(sylls)
    fade = int(0.008 * sample_rate)
    for hz, seconds in events:
        n = int(round(seconds * sample_rate))
        if hz is None:
            parts.append(np.zeros(n, np.float32))
            continue
        syl = next(it)
        if syl not in cache:
            cache[syl] = speak(syl, language, sample_rate)
        y = vocoder.sing_syllable(
            cache[syl], sample_rate, seconds, hz, vib_cents, vib_hz, float(rng.uniform(0, 2 * np.pi))
        )
        if fade and len(y) > 2 * fade:
            ramp = np.linspace(0.0, 1.0, fade, dtype=np.float32)
            y[:fade] *= ramp
            y[-fade:] *= ramp[::-1]
        parts.append(y[:n] if len(y) >= n else np.pad(y, (0, n - len(y))))
    return np.concatenate(parts).astype(np.float32)
