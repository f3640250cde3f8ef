"""Polyphase resampling by a rational factor: ``scipy.signal.resample_poly``'s numbers for a 1-D float64 signal.

The filter is SciPy's default: a linear-phase low-pass FIR of ``2 * 10 * max(up, down) + 1`` taps, cut off at
``1 / max(up, down)`` of Nyquist, Kaiser window (beta 5), gain ``up``, zero padding at the ends. Output sample ``y``
of the up-filtered-down signal is the sum over the filter's phase ``(y * down) % up`` of input samples times taps,
added in SciPy's order (the oldest input first), so the result is SciPy's to the bit.
"""

from __future__ import annotations

import functools
import math

import numpy as np

KAISER_BETA = 5.0


def resample_poly(x: np.ndarray, up: int, down: int) -> np.ndarray:
    """``x`` (T,) resampled by ``up / down``: ``ceil(T * up / down)`` samples, float64.

    Parameters
    ----------
    x : array_like, shape (T,)
        The signal (float64).
    up, down : int
        Positive integers; reduced by their greatest common divisor.
    """
    x = np.asarray(x, dtype=np.float64)
    if x.ndim != 1:
        raise ValueError("x must be 1-D")
    if up != int(up) or down != int(down) or up < 1 or down < 1:
        raise ValueError("up and down must be integers >= 1")
    g = math.gcd(int(up), int(down))
    up, down = int(up) // g, int(down) // g
    if up == down == 1:
        return x.copy()
    n_in = x.shape[0]
    n_out = n_in * up
    n_out = n_out // down + bool(n_out % down)
    taps, pre_remove = _polyphase(up, down, n_in)
    per_phase = taps.shape[0]
    # Output y = q * up + r sees input samples first - per_phase + 1 .. first, first = q * down + (r * down) // up,
    # through filter phase (r * down) % up: a (q, r) grid, one input column and one tap row per tap j.
    n_rows = -(-(pre_remove + n_out) // up)
    r = np.arange(up)
    offset = (r * down) // up
    row_taps = taps[:, (r * down) % up]
    width = down + per_phase + offset[-1]
    padded = np.zeros(per_phase - 1 + (n_rows - 1) * down + width)
    padded[per_phase - 1 : per_phase - 1 + n_in] = x
    rows = np.lib.stride_tricks.as_strided(padded, shape=(n_rows, width), strides=(down * 8, 8), writeable=False)
    out = np.zeros((n_rows, up))
    term = np.empty((n_rows, up))
    for j in range(per_phase):  # oldest input first, as SciPy's loop adds them
        np.multiply(rows[:, offset + j], row_taps[j], out=term)
        out += term
    return out.reshape(-1)[pre_remove : pre_remove + n_out]


@functools.lru_cache(maxsize=8)
def _polyphase(up: int, down: int, n_in: int) -> tuple[np.ndarray, int]:
    """The filter's taps (taps per phase, up): row j holds each phase's j-th tap (oldest input first); and the
    leading output samples dropped."""
    half_len = 10 * max(up, down)
    h = _lowpass(2 * half_len + 1, 1.0 / max(up, down))
    h *= up
    pre_pad = down - half_len % down
    pre_remove = (half_len + pre_pad) // down
    n_out = n_in * up // down + bool(n_in * up % down)
    post_pad = 0
    while _output_len(h.shape[0] + pre_pad + post_pad, n_in, up, down) < n_out + pre_remove:
        post_pad += 1
    h = np.concatenate((np.zeros(pre_pad), h, np.zeros(post_pad)))
    h = np.concatenate((h, np.zeros(-len(h) % up)))
    return np.ascontiguousarray(h.reshape(-1, up)[::-1]), pre_remove


def _output_len(len_h: int, n_in: int, up: int, down: int) -> int:
    n = (n_in + (len_h + (-len_h % up)) // up - 1) * up
    return n // down + bool(n % down)


def _lowpass(numtaps: int, cutoff: float) -> np.ndarray:
    """``scipy.signal.firwin(numtaps, cutoff, window=("kaiser", 5.0))``: windowed sinc, unit gain at DC."""
    alpha = 0.5 * (numtaps - 1)
    m = np.arange(0, numtaps, dtype=np.float64) - alpha
    right = np.float64(cutoff)
    h = right * np.sinc(right * m)
    h *= _kaiser(numtaps, KAISER_BETA)
    h /= np.sum(h)
    return h


def _kaiser(n: int, beta: float) -> np.ndarray:
    from scipy.special import i0  # scipy.special is light beside scipy.signal (and ndimage imports it)

    k = np.arange(0, n, dtype=np.float64)
    alpha = (n - 1) / 2.0
    return i0(beta * np.sqrt(1 - ((k - alpha) / alpha) ** 2.0)) / i0(np.asarray(beta, dtype=np.float64))
