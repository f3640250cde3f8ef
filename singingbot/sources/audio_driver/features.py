"""Frame-level acoustic features of a song at 100 frames per second, computed block by block.

Every frame is a 32 ms Hann window (512 samples at 16 kHz) every 10 ms, its mean (DC offset) removed;
frame ``i`` is centred on ``i / 100`` seconds. Per frame:

- ``level_db``: windowed RMS level, dB re full scale (a 0 dBFS sine gives about -3 dB);
- ``periodicity``: peak of the window-corrected normalized autocorrelation for lags of 1/1000 .. 1/70 s
  (0 = noise, 1 = perfectly periodic); ``f0`` the matching pitch in Hz (NaN where periodicity < 0.45).
  The shortest lag within 90 % of the best peak wins, which keeps octave-down errors rare;
- ``f1``, ``f2``: the two lowest LPC resonances (order 10 on the pre-emphasized 0-4 kHz band, bandwidth
  < 400 Hz, 200-3500 Hz) in Hz, NaN if not found or the frame is unvoiced;
- ``hf_ratio``: share of the power above 4 kHz (fricatives and bursts are high, voiced nasals low);
- ``centroid``: spectral centroid in Hz;
- ``flux``: positive spectral flux of 16 log-spaced bands (dB), the onset strength;
- ``bands``: those 16 band levels (dB, 100-7800 Hz, log-spaced edges), shape (T, 16), float32.

Memory is bounded by the block size: only these few floats per frame are kept.
"""

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

SR = 16000
HOP = 160
WIN = 512
NFFT = 1024
FRAME_RATE = SR / HOP
MIN_F0, MAX_F0 = 70.0, 1000.0
VOICED_PERIODICITY = 0.45
LPC_ORDER = 10

_WINDOW = np.hanning(WIN).astype(np.float64)
_WIN_POWER = float(np.mean(_WINDOW**2))
_WIN_ACF = np.correlate(_WINDOW, _WINDOW, mode="full")[WIN - 1 :]
_WIN_ACF = _WIN_ACF / _WIN_ACF[0]
_FREQS = np.fft.rfftfreq(NFFT, 1.0 / SR)
_LAG_LO, _LAG_HI = int(SR / MAX_F0), int(SR / MIN_F0)
_BAND_EDGES = np.geomspace(100.0, 7800.0, 17)
_BAND_IDX = np.searchsorted(_FREQS, _BAND_EDGES)
_N8 = 257  # rfft bins up to 4 kHz: treated as the spectrum of an 8 kHz signal
_PRE = (1 + 0.94**2 - 2 * 0.94 * np.cos(np.pi * np.arange(_N8) / (_N8 - 1))).astype(np.float64)


@dataclass
class Features:
    """Per-frame features, shape (T,) (``bands``: (T, 16)), at :data:`FRAME_RATE` Hz (see module docstring)."""

    level_db: np.ndarray
    periodicity: np.ndarray
    f0: np.ndarray
    f1: np.ndarray
    f2: np.ndarray
    hf_ratio: np.ndarray
    centroid: np.ndarray
    flux: np.ndarray
    bands: np.ndarray

    @property
    def n_frames(self) -> int:
        return len(self.level_db)

    @property
    def voiced(self) -> np.ndarray:
        return np.isfinite(self.f0)


def _levinson(r: np.ndarray, order: int) -> np.ndarray:
    """Batched Levinson-Durbin: autocorrelations (N, order+1) -> LPC polynomials (N, order+1), a[:, 0] = 1."""
    n = r.shape[0]
    a = np.zeros((n, order + 1))
    a[:, 0] = 1.0
    err = r[:, 0].copy()
    for i in range(1, order + 1):
        acc = r[:, i] + np.einsum("nj,nj->n", a[:, 1:i], r[:, i - 1 : 0 : -1]) if i > 1 else r[:, i].copy()
        k = -acc / np.maximum(err, 1e-12)
        prev = a[:, 1:i].copy()
        a[:, 1:i] = prev + k[:, None] * prev[:, ::-1]
        a[:, i] = k
        err = err * (1 - k**2)
    return a


def _formants(power: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """F1, F2 (Hz) of frames from their power spectra (N, NFFT//2+1)."""
    n = power.shape[0]
    f1 = np.full(n, np.nan)
    f2 = np.full(n, np.nan)
    if n == 0:
        return f1, f2
    r = np.fft.irfft(power[:, :_N8] * _PRE, n=2 * (_N8 - 1))[:, : LPC_ORDER + 1]
    r[:, 0] *= 1.0 + 1e-6  # white-noise correction keeps the recursion stable
    a = _levinson(r, LPC_ORDER)
    comp = np.zeros((n, LPC_ORDER, LPC_ORDER))
    comp[:, 0, :] = -a[:, 1:]
    comp[:, np.arange(1, LPC_ORDER), np.arange(LPC_ORDER - 1)] = 1.0
    roots = np.linalg.eigvals(comp)
    fs8 = 8000.0
    freq = np.angle(roots) * fs8 / (2 * np.pi)
    bw = -np.log(np.maximum(np.abs(roots), 1e-9)) * fs8 / np.pi
    ok = (roots.imag > 0) & (freq > 200) & (freq < 3500) & (bw < 400)
    freq = np.where(ok, freq, np.inf)
    freq.sort(axis=1)
    f1 = np.where(np.isfinite(freq[:, 0]), freq[:, 0], np.nan)
    f2 = np.where(np.isfinite(freq[:, 1]), freq[:, 1], np.nan)
    return f1, f2


def analyze_frames(frames: np.ndarray, *, prev_bands: np.ndarray | None = None) -> tuple[dict, np.ndarray]:
    """Features of a batch of frames (N, WIN) float; returns (dict of (N,) arrays, last band levels)."""
    x = (frames - frames.mean(axis=1, keepdims=True)) * _WINDOW  # a DC offset is not sound
    spec = np.fft.rfft(x, NFFT)
    power = spec.real**2 + spec.imag**2
    energy = np.mean(x**2, axis=1) / _WIN_POWER
    level_db = 10 * np.log10(energy + 1e-12)
    acf = np.fft.irfft(power, NFFT)[:, : _LAG_HI + 2]
    norm = acf / np.maximum(acf[:, :1], 1e-12) / _WIN_ACF[None, : _LAG_HI + 2]
    seg = norm[:, _LAG_LO : _LAG_HI + 1]
    best = seg.max(axis=1)
    # local maxima within 90 % of the best peak; take the shortest lag
    is_peak = np.zeros_like(seg, dtype=bool)
    is_peak[:, 1:-1] = (seg[:, 1:-1] >= seg[:, :-2]) & (seg[:, 1:-1] >= seg[:, 2:])
    cand = is_peak & (seg >= 0.9 * best[:, None])
    cand[~cand.any(axis=1), :] = True  # fall back to argmax-like choice
    first = np.argmax(cand, axis=1)
    lag = first + _LAG_LO
    # parabolic refinement
    y0 = norm[np.arange(len(lag)), np.maximum(lag - 1, 0)]
    y1 = norm[np.arange(len(lag)), lag]
    y2 = norm[np.arange(len(lag)), lag + 1]
    denom = y0 - 2 * y1 + y2
    shift = np.where(np.abs(denom) > 1e-9, 0.5 * (y0 - y2) / np.where(np.abs(denom) > 1e-9, denom, 1), 0.0)
    periodicity = np.clip(best, 0.0, 1.0)
    voiced = (periodicity >= VOICED_PERIODICITY) & (level_db > -60)
    f0 = np.where(voiced, SR / (lag + np.clip(shift, -0.5, 0.5)), np.nan)
    total = power.sum(axis=1) + 1e-20
    hf_ratio = power[:, _FREQS >= 4000].sum(axis=1) / total
    centroid = (power * _FREQS).sum(axis=1) / total
    csum = np.concatenate([np.zeros((power.shape[0], 1)), np.cumsum(power, axis=1)], axis=1)
    bands = 10 * np.log10(csum[:, _BAND_IDX[1:]] - csum[:, _BAND_IDX[:-1]] + 1e-10)
    prev = bands[:1] if prev_bands is None else prev_bands[None, :]
    flux = np.maximum(np.diff(np.vstack([prev, bands]), axis=0), 0).mean(axis=1)
    f1 = np.full(len(lag), np.nan)
    f2 = np.full(len(lag), np.nan)
    if voiced.any():
        f1[voiced], f2[voiced] = _formants(power[voiced])
    out = {
        "level_db": level_db,
        "periodicity": periodicity,
        "f0": f0,
        "f1": f1,
        "f2": f2,
        "hf_ratio": hf_ratio,
        "centroid": centroid,
        "flux": flux,
        "bands": bands.astype(np.float32),
    }
    return out, bands[-1]


def analyze(blocks: Iterable[np.ndarray]) -> Features:
    """Stream mono 16 kHz blocks through :func:`analyze_frames`; frame i is centred on i / 100 s.

    The signal is padded with half a window at each end (its first / last sample repeated), so a file
    of ``n`` samples gives ``n // 160 + 1`` frames.
    """
    carry: np.ndarray | None = None
    parts: list[dict] = []
    prev_bands = None
    n_samples = 0
    for block in blocks:
        block = np.asarray(block, dtype=np.float64)
        if len(block) == 0:
            continue
        if carry is None:  # pad with the first sample, so a DC offset does not start with a step
            carry = np.full(WIN // 2, block[0])
        n_samples += len(block)
        buf = np.concatenate([carry, block])
        n = (len(buf) - WIN) // HOP + 1 if len(buf) >= WIN else 0
        if n > 0:
            idx = np.arange(WIN)[None, :] + HOP * np.arange(n)[:, None]
            feats, prev_bands = analyze_frames(buf[idx], prev_bands=prev_bands)
            parts.append(feats)
            carry = buf[n * HOP :]
        else:
            carry = buf
    n_total = n_samples // HOP + 1
    done = sum(len(p["level_db"]) for p in parts)
    if carry is None:
        carry = np.zeros(WIN // 2)
    tail = np.concatenate([carry, np.full(WIN, carry[-1] if len(carry) else 0.0)])
    need = n_total - done
    if need > 0:
        idx = np.arange(WIN)[None, :] + HOP * np.arange(need)[:, None]
        idx = idx[idx[:, -1] < len(tail)]
        if len(idx):
            feats, prev_bands = analyze_frames(tail[idx], prev_bands=prev_bands)
            parts.append(feats)
    keys = ("level_db", "periodicity", "f0", "f1", "f2", "hf_ratio", "centroid", "flux", "bands")
    if not parts:
        return Features(*(np.zeros(0) for _ in keys[:-1]), np.zeros((0, len(_BAND_IDX) - 1), np.float32))
    merged = {k: np.concatenate([p[k] for p in parts])[:n_total] for k in keys}
    return Features(**merged)
