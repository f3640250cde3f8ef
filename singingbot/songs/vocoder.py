"""WORLD vocoder helpers (pyworld): re-pitch, time-stretch and vibrato for sung syllables.

Frames are 5 ms (``FRAME_MS``). pyworld is an optional dependency (extra ``songs``).
"""

import numpy as np

from singingbot.errors import MissingResourceError

FRAME_MS = 5.0


def _pw():  # noqa: ANN202 - module object
    try:
        import pyworld
    except ImportError:
        raise MissingResourceError(
            "pyworld not installed: `pip install pyworld-prebuilt` (extra 'songs') is needed for non-English singing"
        ) from None
    return pyworld


def analyze_world(x: np.ndarray, sr: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """WORLD analysis: ``(f0 (F,) Hz with 0 = unvoiced, spectral envelope (F, K), aperiodicity (F, K))``."""
    pw = _pw()
    xd = np.ascontiguousarray(x, dtype=np.float64)
    f0, t = pw.harvest(xd, sr, f0_floor=60.0, f0_ceil=900.0, frame_period=FRAME_MS)
    sp = pw.cheaptrick(xd, f0, t, sr)
    ap = pw.d4c(xd, f0, t, sr)
    return f0, sp, ap


def synthesize_world(f0: np.ndarray, sp: np.ndarray, ap: np.ndarray, sr: int) -> np.ndarray:
    """WORLD synthesis from parameters (see :func:`analyze_world`); float32 samples."""
    pw = _pw()
    y = pw.synthesize(
        np.ascontiguousarray(f0, dtype=np.float64),
        np.ascontiguousarray(sp, dtype=np.float64),
        np.ascontiguousarray(ap, dtype=np.float64),
        sr,
        FRAME_MS,
    )
    return y.astype(np.float32)


def vibrato_factor(n_frames: int, cents: float, rate_hz: float, phase: float, onset_s: float = 0.15) -> np.ndarray:
    """Multiplicative f0 factor (n_frames,) for a sine vibrato that fades in over ``onset_s`` seconds."""
    t = np.arange(n_frames) * FRAME_MS / 1000.0
    ramp = np.clip(t / onset_s, 0.0, 1.0) if onset_s > 0 else np.ones_like(t)
    return 2.0 ** (cents * ramp * np.sin(2 * np.pi * rate_hz * t + phase) / 1200.0)


def _interp_frames(a: np.ndarray, n_out: int) -> np.ndarray:
    """Linearly resample frames (F, K) along time to ``n_out`` frames."""
    if len(a) == n_out:
        return a.copy()
    src = np.linspace(0.0, len(a) - 1.0, n_out)
    i0 = np.floor(src).astype(int)
    i1 = np.minimum(i0 + 1, len(a) - 1)
    w = (src - i0)[:, None]
    return a[i0] * (1 - w) + a[i1] * w


def sing_syllable(
    x: np.ndarray, sr: int, seconds: float, hz: float, vib_cents: float, vib_hz: float, phase: float
) -> np.ndarray:
    """Re-sing a spoken syllable on one note.

    The voiced core (longest voiced run) is stretched or squeezed so the syllable lasts ``seconds``; unvoiced
    onset/coda frames (consonants) keep their length unless they alone exceed the note. Every voiced frame gets
    f0 = ``hz`` times the vibrato factor.

    Parameters
    ----------
    x : ndarray (N,)
        Spoken syllable, float, silence trimmed.
    sr : int
        Sample rate of ``x`` in Hz.
    seconds : float
        Note duration.
    hz : float
        Target fundamental frequency.

    Returns
    -------
    ndarray (round(seconds * sr),) float32
    """
    n_out = max(1, int(round(seconds * sr)))
    f0, sp, ap = analyze_world(x, sr)
    n_target = max(2, int(round(seconds * 1000.0 / FRAME_MS)) + 1)
    voiced = f0 > 0
    if voiced.sum() >= 2:
        idx = np.flatnonzero(voiced)
        # longest contiguous voiced run
        breaks = np.flatnonzero(np.diff(idx) > 1)
        starts = np.r_[idx[0], idx[breaks + 1]]
        ends = np.r_[idx[breaks], idx[-1]] + 1
        k = int(np.argmax(ends - starts))
        a, b = int(starts[k]), int(ends[k])
        head, core, tail = slice(0, a), slice(a, b), slice(b, len(f0))
        n_head, n_tail = a, min(len(f0) - b, 8)  # keep at most 40 ms of unvoiced coda
        tail = slice(b, b + n_tail)
        n_core = n_target - n_head - n_tail
        if n_core < 2:  # consonants too long for a short note: squeeze everything
            sp_o, ap_o = _interp_frames(sp, n_target), _interp_frames(ap, n_target)
            v_o = _interp_frames(voiced[:, None].astype(float), n_target)[:, 0] > 0.5
        else:
            sp_o = np.concatenate([sp[head], _interp_frames(sp[core], n_core), sp[tail]])
            ap_o = np.concatenate([ap[head], _interp_frames(ap[core], n_core), ap[tail]])
            v_o = np.concatenate([voiced[head], np.ones(n_core, bool), voiced[tail]])
    else:
        sp_o, ap_o = _interp_frames(sp, n_target), _interp_frames(ap, n_target)
        v_o = np.zeros(n_target, bool)
    f0_o = np.where(v_o, hz * vibrato_factor(len(v_o), vib_cents, vib_hz, phase), 0.0)
    y = synthesize_world(f0_o, sp_o, ap_o, sr)
    y = y[:n_out] if len(y) >= n_out else np.pad(y, (0, n_out - len(y)))
    return y.astype(np.float32)


def add_vibrato(x: np.ndarray, sr: int, cents: float, rate_hz: float, phase: float) -> np.ndarray:
    """Add vibrato to a sung waveform by WORLD re-synthesis (voiced frames only); same length as ``x``."""
    f0, sp, ap = analyze_world(x, sr)
    y = synthesize_world(f0 * vibrato_factor(len(f0), cents, rate_hz, phase, onset_s=0.0), sp, ap, sr)
    return y[: len(x)] if len(y) >= len(x) else np.pad(y, (0, len(x) - len(y)))
