"""Butterworth band-pass designs and zero-phase filtering in second-order sections, as ``scipy.signal`` computes them.

- :func:`butter`: the designs this project uses, stored as the coefficients ``scipy.signal.butter`` returns for
  them (``tests/test_dsp.py`` recomputes each with SciPy and compares bit for bit); any other design is handed to
  SciPy.
- :func:`sosfiltfilt`: forward then backward filtering with odd padding of ``3 * (2 * n_sections + 1)`` samples
  and steady-state initial conditions scaled by the first sample (SciPy's defaults), in SciPy's order of
  floating-point operations (transposed direct form II per section), so the output is SciPy's to the bit.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

# (order, (low Hz, high Hz), btype, fs Hz) -> sos (n_sections, 6), from scipy.signal.butter(..., output="sos").
_DESIGNS: dict[tuple, tuple[tuple[float, ...], ...]] = {
    (2, (4.0, 8.0), "bandpass", 100.0): (
        (
            0.013359200027856512,
            0.026718400055713024,
            0.013359200027856512,
            1.0,
            -1.6152279098870275,
            0.8021524166491181,
        ),
        (1.0, -2.0, 1.0, 1.0, -1.803048746159426, 0.8737700799011527),
    ),
}


def butter(order: int, band: float | Sequence[float], *, btype: str, fs: float, output: str = "sos") -> np.ndarray:
    """Second-order sections of a digital Butterworth filter, shape (n_sections, 6).

    Parameters
    ----------
    order : int
    band : float or (float, float)
        Corner frequency / frequencies in Hz.
    btype : str
        ``"bandpass"``, ``"lowpass"``, ...: as ``scipy.signal.butter``.
    fs : float
        Sampling rate, Hz.
    output : str
        Only ``"sos"``.
    """
    if output != "sos":
        raise ValueError(f"output must be 'sos', got {output!r}")
    key = (int(order), tuple(float(f) for f in np.atleast_1d(band)), btype, float(fs))
    if key in _DESIGNS:
        return np.array(_DESIGNS[key], dtype=np.float64)
    from scipy.signal import butter as scipy_butter  # a design not stored here

    return scipy_butter(order, band, btype=btype, fs=fs, output="sos")


def sosfiltfilt(sos: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Zero-phase filtering of a 1-D signal by second-order sections (``scipy.signal.sosfiltfilt`` defaults).

    Parameters
    ----------
    sos : ndarray, shape (n_sections, 6)
        Sections ``b0 b1 b2 a0 a1 a2`` with ``a0 == 1``.
    x : array_like, shape (T,)
        The signal; T must exceed the padding, ``3 * (2 * n_sections + 1)`` less the sections' zero taps.

    Returns
    -------
    ndarray of float64, shape (T,)
    """
    sos = np.asarray(sos, dtype=np.float64)
    x = np.asarray(x, dtype=np.float64)
    if sos.ndim != 2 or sos.shape[1] != 6:
        raise ValueError("sos array must be shape (n_sections, 6)")
    if not np.all(sos[:, 3] == 1):
        raise ValueError("sos[:, 3] should be all ones")
    if x.ndim != 1:
        raise ValueError("x must be 1-D")
    n_sections = sos.shape[0]
    ntaps = 2 * n_sections + 1 - min(int((sos[:, 2] == 0).sum()), int((sos[:, 5] == 0).sum()))
    edge = 3 * ntaps
    if x.shape[0] <= edge:
        raise ValueError(f"The length of the input vector x must be greater than padlen, which is {edge}.")
    ext = np.concatenate((2 * x[:1] - x[edge:0:-1], x, 2 * x[-1:] - x[-2 : -(edge + 2) : -1]))
    zi = _sosfilt_zi(sos)
    y = _sosfilt(sos, ext, zi * ext[0])
    y = _sosfilt(sos, y[::-1], zi * y[-1])[::-1]
    return y[edge:-edge]


def _lfilter_zi(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Steady-state state of one section for a unit step (``scipy.signal.lfilter_zi``)."""
    if a[0] != 1.0:
        b = b / a[0]
        a = a / a[0]
    n = max(a.shape[0], b.shape[0])
    companion = np.zeros((n - 1, n - 1), dtype=a.dtype)
    companion[0] = -a[1:] / (1.0 * a[0])
    companion[1:, :-1] = np.eye(n - 2, dtype=a.dtype)
    i_minus_a = np.eye(n - 1) - companion.T
    return np.linalg.solve(i_minus_a, b[1:] - a[1:] * b[0])


def _sosfilt_zi(sos: np.ndarray) -> np.ndarray:
    zi = np.empty((sos.shape[0], 2), dtype=sos.dtype)
    scale = 1.0
    for section in range(sos.shape[0]):
        b, a = sos[section, :3], sos[section, 3:]
        zi[section] = scale * _lfilter_zi(b, a)
        scale *= np.sum(b) / np.sum(a)
    return zi


def _sosfilt(sos: np.ndarray, x: np.ndarray, zi: np.ndarray) -> np.ndarray:
    """Transposed direct form II, section after section per sample, in SciPy's operation order."""
    coeffs = sos.tolist()
    state = zi.tolist()
    out = []
    for value in x.tolist():
        for s, (b0, b1, b2, _, a1, a2) in enumerate(coeffs):
            z = state[s]
            new = b0 * value + z[0]
            z[0] = b1 * value - a1 * new + z[1]
            z[1] = b2 * value - a2 * new
            value = new
        out.append(value)
    return np.asarray(out, dtype=np.float64)
