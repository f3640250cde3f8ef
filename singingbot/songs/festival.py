"""Festival singing mode engine (English, voice ``kal_diphone``): notes -> waveform via ``text2wave``."""

import shutil
import subprocess
import tempfile
from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np
import soundfile as sf

from singingbot.errors import MissingResourceError, SongInputError

FESTIVAL_SAMPLE_RATE = 16000


def festival_available() -> bool:
    """True when ``text2wave`` is on PATH."""
    return shutil.which("text2wave") is not None


def singing_xml(words: list[list[str]], events: list[tuple[float | None, float]]) -> str:
    """Build Festival SINGING markup.

    Parameters
    ----------
    words : list of list of str
        Words as syllable lists; the syllables of one word are sung on consecutive notes.
    events : list of (hz or None, seconds)
        One per note in order; ``None`` is a rest. Sung events must equal the number of syllables.

    Returns
    -------
    str
        XML using ``FREQ`` (Hz) and ``SECONDS`` attributes (so Festival's beat convention does not apply).
    """
    lines = [
        '<?xml version="1.0"?>',
        '<!DOCTYPE SINGING PUBLIC "-//SINGING//DTD SINGING mark up//EN" "Singing.v0_1.dtd" []>',
        '<SINGING BPM="60">',
    ]
    ev = iter(events)
    for word in words:
        freqs, secs = [], []
        while len(freqs) < len(word):
            try:
                hz, dur = next(ev)
            except StopIteration:
                raise SongInputError("festival: more syllables than sung notes") from None
            if hz is None:
                if freqs:
                    raise SongInputError(f"festival: a rest falls inside the word {'-'.join(word)!r}")
                lines.append(f'<REST SECONDS="{dur:.4f}"></REST>')
                continue
            freqs.append(f"{hz:.3f}")
            secs.append(f"{dur:.4f}")
        text = escape("".join(word))
        lines.append(f'<DURATION SECONDS="{",".join(secs)}"><PITCH FREQ="{",".join(freqs)}">{text}</PITCH></DURATION>')
    for hz, dur in ev:
        if hz is not None:
            raise SongInputError("festival: more sung notes than syllables")
        lines.append(f'<REST SECONDS="{dur:.4f}"></REST>')
    lines.append("</SINGING>")
    return "\n".join(lines) + "\n"


def sing_festival(words: list[list[str]], events: list[tuple[float | None, float]]) -> tuple[np.ndarray, int]:
    """Sing with Festival; returns ``(float32 mono samples in [-1, 1], 16000)``.

    Raises
    ------
    MissingResourceError
        If Festival (Debian packages ``festival`` and ``festvox-kallpc16k``) is not installed.
    """
    if not festival_available():
        raise MissingResourceError(
            "text2wave not found: install the Debian packages 'festival' and 'festvox-kallpc16k' for English singing"
        )
    with tempfile.TemporaryDirectory(prefix="singingbot-fest-") as tmp:
        xml = Path(tmp) / "song.xml"
        out = Path(tmp) / "song.wav"
        xml.write_text(singing_xml(words, events), encoding="utf-8")
        proc = subprocess.run(
            ["text2wave", "-mode", "singing", str(xml), "-o", str(out)],
            capture_output=True,
            text=True,
            timeout=120,
        )
        if proc.returncode != 0 or not out.exists() or out.stat().st_size <= 44:
            msg = (proc.stderr or proc.stdout).strip().splitlines()
            raise MissingResourceError(
                f"text2wave failed: {msg[-1] if msg else 'no output'} (is festvox-kallpc16k installed?)"
            )
        samples, sr = sf.read(str(out), dtype="float32", always_2d=True)
    return samples.mean(axis=1), int(sr)
