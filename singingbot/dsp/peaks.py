"""Peaks of a 1-D signal by height, distance and prominence: ``scipy.signal.find_peaks``'s numbers.

The steps and their order are SciPy's: local maxima (a flat top counts once, at its middle sample, rounded
down), then the height condition, then the distance condition (peaks taken highest first; each removes the
lower ones closer than ``ceil(distance)`` samples; equal heights in the order ``np.argsort`` gives), then
prominence (how far the peak rises above the higher of the lowest points on either side, searched until a
higher sample or the window ``wlen`` ends).
"""

from __future__ import annotations

import math
import warnings

import numpy as np

Condition = float | np.ndarray | tuple | list | None


class PeakPropertyWarning(RuntimeWarning):
    """A peak's property is unexpected (a prominence of 0), as ``scipy.signal.PeakPropertyWarning``."""


def find_peaks(
    x: np.ndarray,
    *,
    height: Condition = None,
    distance: float | None = None,
    prominence: Condition = None,
    wlen: float | None = None,
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Indices of the peaks of ``x`` that meet every given condition, and their properties.

    Parameters
    ----------
    x : array_like, shape (T,)
        The signal (converted to float64).
    height, prominence : float, array (T,) or (min, max), optional
        Required peak height / prominence, in the units of ``x``; an array gives a per-sample minimum.
    distance : float, optional
        Minimum distance between kept peaks, in samples (>= 1).
    wlen : float, optional
        Window (samples) the prominence's bases are searched in, centred on the peak; default the whole signal.

    Returns
    -------
    peaks : ndarray of intp, shape (P,)
    properties : dict
        ``peak_heights`` (with ``height``), ``prominences``, ``left_bases``, ``right_bases`` (with ``prominence``),
        each (P,), as SciPy names them.
    """
    x = np.asarray(x, order="C", dtype=np.float64)
    if x.ndim != 1:
        raise ValueError("`x` must be a 1-D array")
    if distance is not None and distance < 1:
        raise ValueError("`distance` must be greater or equal to 1")
    peaks = _local_maxima(x)
    properties: dict[str, np.ndarray] = {}
    if height is not None:
        heights = x[peaks]
        keep = _select_by_property(heights, *_condition_bounds(height, x, peaks))
        peaks = peaks[keep]
        properties["peak_heights"] = heights
        properties = {key: array[keep] for key, array in properties.items()}
    if distance is not None:
        keep = _select_by_distance(peaks, x[peaks], distance)
        peaks = peaks[keep]
        properties = {key: array[keep] for key, array in properties.items()}
    if prominence is not None:
        prominences, left, right = _prominences(x, peaks, _window_length(wlen))
        properties.update(prominences=prominences, left_bases=left, right_bases=right)
        keep = _select_by_property(prominences, *_condition_bounds(prominence, x, peaks))
        peaks = peaks[keep]
        properties = {key: array[keep] for key, array in properties.items()}
    return peaks, properties


def _local_maxima(x: np.ndarray) -> np.ndarray:
    """Middle sample (rounded down) of every local maximum or flat top; the ends never count."""
    values = x.tolist()
    peaks: list[int] = []
    i, i_max = 1, len(values) - 1
    while i < i_max:
        if values[i - 1] < values[i]:
            ahead = i + 1
            while ahead < i_max and values[ahead] == values[i]:
                ahead += 1
            if values[ahead] < values[i]:
                peaks.append((i + ahead - 1) // 2)
                i = ahead
        i += 1
    return np.asarray(peaks, dtype=np.intp)


def _condition_bounds(interval: Condition, x: np.ndarray, peaks: np.ndarray) -> tuple:
    """``(min, max)`` of a condition (each None, a number or the values at ``peaks`` of a per-sample array)."""
    try:
        lo, hi = interval  # as SciPy: anything of two items is (min, max)
    except (TypeError, ValueError):
        lo, hi = interval, None
    bounds = []
    for bound in (lo, hi):
        if isinstance(bound, np.ndarray):
            if bound.size != x.size:
                raise ValueError("array size of lower interval border must match x")
            bound = bound[peaks]
        bounds.append(bound)
    return tuple(bounds)


def _select_by_property(values: np.ndarray, low: Condition, high: Condition) -> np.ndarray:
    keep = np.ones(values.size, dtype=bool)
    if low is not None:
        keep &= low <= values
    if high is not None:
        keep &= values <= high
    return keep


def _select_by_distance(peaks: np.ndarray, priority: np.ndarray, distance: float) -> np.ndarray:
    """Keep the highest peaks first; each removes the not-yet-removed peaks closer than ``ceil(distance)``."""
    reach = math.ceil(distance)
    keep = [True] * len(peaks)
    where = peaks.tolist()
    for j in reversed(np.argsort(priority).tolist()):
        if not keep[j]:
            continue
        k = j - 1
        while k >= 0 and where[j] - where[k] < reach:
            keep[k] = False
            k -= 1
        k = j + 1
        while k < len(where) and where[k] - where[j] < reach:
            keep[k] = False
            k += 1
    return np.asarray(keep, dtype=bool)


def _window_length(wlen: float | None) -> int:
    if wlen is None:
        return -1
    if wlen > 1:
        return math.ceil(wlen)
    raise ValueError(f"`wlen` must be larger than 1, was {wlen}")


def _prominences(x: np.ndarray, peaks: np.ndarray, wlen: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Prominence and the left / right base of each peak (SciPy's search: until a higher sample or the window)."""
    values = x.tolist()
    n = len(peaks)
    prominences = np.empty(n, dtype=np.float64)
    left_bases = np.empty(n, dtype=np.intp)
    right_bases = np.empty(n, dtype=np.intp)
    zero = False
    for p, peak in enumerate(peaks.tolist()):
        i_min, i_max = 0, len(values) - 1
        if not i_min <= peak <= i_max:
            raise ValueError(f"peak {peak} is not a valid index for `x`")
        if wlen >= 2:
            i_min = max(peak - wlen // 2, i_min)
            i_max = min(peak + wlen // 2, i_max)
        top = values[peak]
        i = left = peak
        left_min = top
        while i_min <= i and values[i] <= top:
            if values[i] < left_min:
                left_min, left = values[i], i
            i -= 1
        i = right = peak
        right_min = top
        while i <= i_max and values[i] <= top:
            if values[i] < right_min:
                right_min, right = values[i], i
            i += 1
        prominences[p] = top - max(left_min, right_min)
        left_bases[p], right_bases[p] = left, right
        zero = zero or prominences[p] == 0
    if zero:
        warnings.warn("some peaks have a prominence of 0", PeakPropertyWarning, stacklevel=3)
    return prominences, left_bases, right_bases
