"""The one safety path for motor commands: clip to [0, 1], then per-motor slew-rate limiting.

:func:`safe_commands` is what every producer of a MotorTrack applies (BS2Action, the baselines,
latency compensation); :func:`limit_step` is the same rule for one frame at a time, applied at
the wire by :class:`singingbot.robots.safety.SafeRobot` for every backend.
"""

import numpy as np

_EPS = 1e-12
MAX_PARALLEL_ROUNDS = 64


def limit_slew(
    values: np.ndarray,
    fps: float,
    max_slew_per_s: np.ndarray,
    start: np.ndarray,
    *,
    max_rounds: int = MAX_PARALLEL_ROUNDS,
) -> np.ndarray:
    """Limit every motor's change per frame to ``max_slew_per_s / fps``.

    The output is the response of an ideal rate-limited servo,
    ``out[t] = clip(values[t], out[t-1] - step, out[t-1] + step)``: it follows the input exactly
    wherever the input is slow enough and otherwise moves toward it at the maximum rate. The head
    is assumed to be at ``start`` one frame before frame 0, so a track that begins away from rest
    ramps up instead of jumping.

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
    max_rounds : int
        Rounds of the vectorized solver before finishing with the sequential loop (same result).

    Returns
    -------
    np.ndarray, shape (T, M): ``|out[0] - start| <= step`` and ``|diff(out)| <= step`` per motor.
    Values stay within the hull of ``start`` and ``values`` (so within [0, 1] if they are).
    """
    values = np.asarray(values, dtype=np.float64)
    steps = np.asarray(max_slew_per_s, dtype=np.float64) / fps
    start = np.asarray(start, dtype=np.float64)
    out = values.copy()
    n_frames = len(values)
    # The recurrence has one solution; solve it in parallel rounds: recompute only frames whose
    # equation is violated, then the successors of frames that changed. A rate-limited run of
    # L frames settles in L rounds; runs longer than max_rounds finish sequentially.
    jumps = np.abs(np.diff(values, axis=0, prepend=start[None])) > steps + _EPS
    frames, motors = np.nonzero(jumps)
    for _ in range(max_rounds):
        if not len(frames):
            return out
        prev = np.where(frames > 0, out[frames - 1, motors], start[motors])
        new = np.clip(values[frames, motors], prev - steps[motors], prev + steps[motors])
        changed = new != out[frames, motors]
        out[frames, motors] = new
        frames, motors = frames[changed] + 1, motors[changed]
        inside = frames < n_frames
        frames, motors = frames[inside], motors[inside]
    for m in np.unique(motors):
        out[:, m] = sequential_limit(values[:, m], float(steps[m]), float(start[m]))
    return out


def sequential_limit(target: np.ndarray, step: float, start: float) -> np.ndarray:
    """The same recurrence for one motor, frame by frame (reference and fallback), shape (T,)."""
    out = np.empty(len(target))
    prev = start
    for i, x in enumerate(target.tolist()):
        prev = min(max(x, prev - step), prev + step)
        out[i] = prev
    return out


def safe_commands(values: np.ndarray, fps: float, max_slew_per_s: np.ndarray, start: np.ndarray) -> np.ndarray:
    """Clip ``values`` (T, M) to [0, 1] and rate-limit them from ``start`` (M,): the track-wide safety rule.

    Returns
    -------
    np.ndarray, shape (T, M), in [0, 1], every step (from ``start`` on) within ``max_slew_per_s / fps``.
    """
    clipped = np.clip(np.asarray(values, dtype=np.float64), 0.0, 1.0)
    return np.clip(limit_slew(clipped, fps, max_slew_per_s, np.clip(start, 0.0, 1.0)), 0.0, 1.0)


def limit_step(previous: np.ndarray, target: np.ndarray, max_step: np.ndarray) -> np.ndarray:
    """One frame of the same rule: ``clip(clip(target, 0, 1), previous - max_step, previous + max_step)``.

    Parameters
    ----------
    previous : (M,) the command sent last, in [0, 1]
    target : (M,) the command wanted now (any finite values)
    max_step : (M,) largest change allowed in one frame (``max_slew_per_s / fps``)
    """
    wanted = np.clip(np.asarray(target, dtype=np.float64), 0.0, 1.0)
    return np.clip(np.clip(wanted, previous - max_step, previous + max_step), 0.0, 1.0)
