"""Small waveform operations for song synthesis: resampling, silence trimming, loudness."""

import numpy as np

from singingbot.io.audio import resample

__all__ = ["frame_rms_db", "resample", "trim_silence"]


def frame_rms_db(x: np.ndarray, sr: int, frame_s: float = 0.02) -> np.ndarray:
    """RMS level (dBFS) of consecutive ``frame_s`` frames."""
    n = max(1, int(frame_s * sr))
    m = len(x) // n
    if m == 0:
        return np.array([-120.0])
    fr = np.asarray(x[: m * n], dtype=np.float64).reshape(m, n)
    return 10 * np.log10(np.mean(fr**2, axis=1) + 1e-12)


def trim_silence(x: np.ndarray, sr: int, below_peak_db: float = 40.0) -> np.ndarray:
    """Cut leading/trailing 20 ms frames quieter than ``below_peak_db`` under the loudest frame."""
    db = frame_rms_db(x, sr)
    keep = np.flatnonzero(db > db.max() - below_peak_db)
    if len(keep) == 0:
        return x[:0]
    n = max(1, int(0.02 * sr))
    return x[keep[0] * n : min(len(x), (keep[-1] + 1) * n)]


def active_rms_dbfs(x: np.ndarray, sr: int, below_peak_db: float = 30.0) -> float:
    """RMS level in dBFS over the frames within ``below_peak_db`` of the loudest (the sung parts)."""
    db = frame_rms_db(x, sr)
    act = db[db > db.max() - below_peak_db]
    return float(10 * np.log10(np.mean(10 ** (act / 10)) + 1e-12))


def normalize_loudness(x: np.ndarray, sr: int, rms_dbfs: float, peak: float = 0.97) -> np.ndarray:
    """Scale to the target active RMS (dBFS); then, if the peak exceeds ``peak``, soft-limit with tanh."""
    y = np.asarray(x, dtype=np.float64)
    if not np.any(y):
        return y.astype(np.float32)
    y = y * 10 ** ((rms_dbfs - active_rms_dbfs(y, sr)) / 20)
    if np.max(np.abs(y)) > peak:
        y = peak * np.tanh(y / peak)
    return y.astype(np.float32)
