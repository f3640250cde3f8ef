"""Per-motor slew-rate limiting: no command step may exceed what the servo can follow."""

import numpy as np

_EPS = 1e-12


def limit_slew(values: np.ndarray, fps: float, max_slew_per_s: np.ndarray, start: np.ndarray) -> np.ndarray:
    """Limit every motor's change per frame to ``max_slew_per_s / fps``.

    The output follows the input exactly wherever the input is slow enough, and otherwise moves
    toward it at the maximum rate until it catches up (the response of an ideal rate-limited servo).
    The head is assumed to be at ``start`` one frame before frame 0, so a track that begins away
    from rest ramps up instead of jumping.

    Parameters
    ----------
    values : np.ndarray, shape (T, M)
        Target commands.
    fps : float
        Frames per second.
    max_slew_per_s : np.ndarray, shape (M,)
        Largest allowed change per second, in command units.
    start : np.ndarray, shape (M,)
        Command before the first frame (usually the rest pose).

    Returns
    -------
    np.ndarray, shape (T, M): ``|out[0] - start| <= step`` and ``|diff(out)| <= step`` per motor.
    Values stay within the hull of ``start`` and ``values`` (so within [0, 1] if they are).
    """
    values = np.asarray(values, dtype=np.float64)
    steps = np.asarray(max_slew_per_s, dtype=np.float64) / fps
    start = np.asarray(start, dtype=np.float64)
    jumps = np.abs(np.diff(values, axis=0, prepend=start[None])) > steps + _EPS
    out = values.copy()
    for m in np.flatnonzero(jumps.any(axis=0)):
        out[:, m] = _limit_column(values[:, m].tolist(), np.flatnonzero(jumps[:, m]), float(steps[m]), float(start[m]))
    return out


def _limit_column(target: list[float], jump_frames: np.ndarray, step: float, start: float) -> list[float]:
    """Rate-limit one motor; loops (over plain floats) only from each jump until caught up."""
    out = list(target)
    n = len(target)
    caught_up_at = -1
    for i in jump_frames.tolist():
        if i <= caught_up_at:
            continue  # this jump happened while we were still rate-limited from an earlier one
        prev = out[i - 1] if i > 0 else start
        while i < n:
            delta = target[i] - prev
            if -step - _EPS <= delta <= step + _EPS:
                break  # caught up: from here the output follows the target again
            prev = prev + step if delta > 0 else prev - step
            out[i] = prev
            i += 1
        caught_up_at = i
    return out
