"""Shared checks for track arrays."""

import numpy as np

from singingbot.errors import InvalidTrackError


def check_matrix(values: np.ndarray, n_cols: int, what: str, columns: tuple[str, ...]) -> np.ndarray:
    """Return ``values`` as float64 (T, n_cols) after checking shape and finiteness."""
    values = np.asarray(values, dtype=np.float64)
    if values.ndim != 2 or values.shape[1] != n_cols:
        raise InvalidTrackError(f"{what}: expected shape (T, {n_cols}), got {values.shape}")
    if values.shape[0] == 0:
        raise InvalidTrackError(f"{what}: the track has no frames")
    if not np.isfinite(values).all():
        row, col = np.argwhere(~np.isfinite(values))[0]
        raise InvalidTrackError(f"{what}: non-finite value {values[row, col]} at frame {row}, column '{columns[col]}'")
    return values


def check_unit_range(values: np.ndarray, what: str, columns: tuple[str, ...], tol: float = 1e-6) -> np.ndarray:
    """Raise if any value lies outside [0, 1] by more than ``tol``; return values clipped to [0, 1]."""
    lo, hi = values.min(), values.max()
    if lo >= 0 and hi <= 1:
        return values
    bad = (values < -tol) | (values > 1 + tol)
    if bad.any():
        row, col = np.argwhere(bad)[0]
        raise InvalidTrackError(
            f"{what}: value {values[row, col]:.6g} at frame {row}, column '{columns[col]}' is outside [0, 1]"
        )
    return np.clip(values, 0.0, 1.0)


def check_fps(fps: float, what: str) -> float:
    fps = float(fps)
    if not np.isfinite(fps) or fps <= 0:
        raise InvalidTrackError(f"{what}: fps must be a positive number, got {fps}")
    return fps


def resample_linear(values: np.ndarray, fps: float, new_fps: float) -> np.ndarray:
    """Linearly resample uniformly sampled rows from ``fps`` to ``new_fps``.

    The output covers the same duration: ``round(T * new_fps / fps)`` frames (at least one),
    frame i at time i / new_fps; times past the last input frame hold its value.
    """
    n_in = values.shape[0]
    n_out = max(1, int(round(n_in * new_fps / fps)))
    t_out = np.arange(n_out) / new_fps
    pos = np.clip(t_out * fps, 0, n_in - 1)
    lo = np.floor(pos).astype(int)
    hi = np.minimum(lo + 1, n_in - 1)
    frac = (pos - lo)[:, None]
    return values[lo] * (1 - frac) + values[hi] * frac
