"""The methods the lip-sync benchmark compares, each returning ``(jaw, lip_close)`` on a 100 Hz grid.

- ``ours`` / ``ours+lyrics``: :func:`singingbot.sources.drive_audio` at 100 fps (lip_close = the strongest of
  mouthClose and the mean mouthPress).
- ``energy``: a loudness follower written after OpenFaceFX's ``energy`` mode (``src/openfacefx/energy.py``,
  MIT; "the single most common non-ML lip-sync mechanism": per-frame RMS over ``2/fps`` s, floored at 6 % of
  and normalized to the 95th-percentile RMS, then an attack 12 ms / release 90 ms one-pole follower). Our own
  ten lines below, not its code.
- ``pylipsync``: pylipsync 0.2.1 (MIT; uLipSync's MFCC templates of aa/ee/ih/oh/ou/silence, 64 ms windows),
  its per-frame targets turned into a jaw by the same openness per vowel the driver uses (aa 1, oh 0.7,
  ee 0.6, ih 0.35, ou 0.35). No lip channel: it closes the lips only through the jaw.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from singingbot.errors import MissingResourceError
from singingbot.io.audio import load_audio

RATE = 100.0
"""Frames per second of every method's curves."""
SR = 16000


def n_frames(samples: np.ndarray) -> int:
    return int(round(len(samples) / SR * RATE))


def level_db(samples: np.ndarray) -> np.ndarray:
    """20 ms RMS level in dB per 10 ms frame (frame k centred on k / 100 s)."""
    n = n_frames(samples)
    power = np.concatenate([[0.0], np.cumsum(samples.astype(np.float64) ** 2)])
    centres = np.round(np.arange(n) * SR / RATE).astype(int)
    lo, hi = np.clip(centres - 160, 0, len(samples)), np.clip(centres + 160, 0, len(samples))
    rms = np.sqrt((power[hi] - power[lo]) / np.maximum(hi - lo, 1))
    return 20 * np.log10(rms + 1e-6)


def energy_follower(
    samples: np.ndarray, *, gate: float = 0.06, attack_s: float = 0.012, release_s: float = 0.09
) -> tuple[np.ndarray, np.ndarray]:
    """Loudness follower (OpenFaceFX ``energy`` reference): jaw per 10 ms frame in [0, 1], lip_close zeros."""
    n = n_frames(samples)
    power = np.concatenate([[0.0], np.cumsum(samples.astype(np.float64) ** 2)])
    centres = np.round(np.arange(n) * SR / RATE).astype(int)
    half = int(SR / RATE)  # a window of 2 / fps
    lo, hi = np.clip(centres - half, 0, len(samples)), np.clip(centres + half, 0, len(samples))
    rms = np.sqrt((power[hi] - power[lo]) / np.maximum(hi - lo, 1))
    ref = float(np.percentile(rms, 95)) if n else 0.0
    if ref < 1e-3:
        return np.zeros(n), np.zeros(n)
    env = np.clip((rms - gate * ref) / ((1 - gate) * ref), 0.0, 1.0)
    a_up, a_dn = np.exp(-1 / (attack_s * RATE)), np.exp(-1 / (release_s * RATE))
    out, y = np.empty(n), 0.0
    for i, x in enumerate(env):
        a = a_up if x > y else a_dn
        y = a * y + (1 - a) * x
        out[i] = y
    return out, np.zeros(n)


PYLIPSYNC_JAW = {"aa": 1.0, "oh": 0.7, "ee": 0.6, "ih": 0.35, "ou": 0.35, "silence": 0.0}


def pylipsync_peer(samples: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """pylipsync's targets -> jaw per 10 ms frame; lip_close zeros. MissingResourceError if not installed."""
    try:
        from pylipsync import PhonemeAnalyzer
    except ImportError:
        raise MissingResourceError(
            "pylipsync is not installed: pip install --target DIR pylipsync (plus librosa) and put DIR on PYTHONPATH"
        ) from None
    analyzer = PhonemeAnalyzer()
    segs = analyzer.extract_phoneme_segments(samples.astype(np.float32), SR, fps=int(RATE))
    jaw = np.array([sum(PYLIPSYNC_JAW.get(p.name, 0.0) * float(p.target) for p in s.phonemes) for s in segs])
    n = n_frames(samples)
    jaw = np.pad(jaw[:n], (0, max(0, n - len(jaw))))
    return jaw, np.zeros(n)


def ours(wav: Path, *, lyrics: str | None = None, **options) -> tuple[np.ndarray, np.ndarray]:
    """The audio-only driver at 100 fps: (jawOpen, strongest lip-closure channel)."""
    from singingbot.sources import drive_audio

    track = drive_audio(wav, fps=RATE, lyrics=lyrics, quiet=True, **options)
    press = 0.5 * (track.channel("mouthPressLeft") + track.channel("mouthPressRight"))
    return track.channel("jawOpen"), np.maximum(track.channel("mouthClose"), press)


def read_clip(wav: Path) -> np.ndarray:
    return load_audio(wav, sample_rate=SR)
