"""Latency compensation: send each motor's commands earlier by its measured command-to-face lag."""

import numpy as np

from singingbot.mapping.slew import safe_commands
from singingbot.motor_layout import MotorLayout
from singingbot.tracks.motor_track import MotorTrack


def shift_earlier(values: np.ndarray, fps: float, lag_s: np.ndarray) -> np.ndarray:
    """Advance each column by its lag: ``out[t] = values(t + lag)``, linear between frames.

    Parameters
    ----------
    values : np.ndarray, shape (T, M)
    fps : float
    lag_s : np.ndarray, shape (M,), seconds >= 0
        Past the last frame the last value holds.

    Returns
    -------
    np.ndarray, shape (T, M). A shift never increases any per-frame step.
    """
    n = len(values)
    out = np.empty_like(values, dtype=np.float64)
    frames = np.arange(n, dtype=np.float64)
    for m in range(values.shape[1]):
        out[:, m] = np.interp(frames + lag_s[m] * fps, frames, values[:, m])
    return out


def compensate_latency(motors: MotorTrack, robot: MotorLayout, *, rest: np.ndarray | None = None) -> MotorTrack:
    """Shift commands earlier by the robot's measured per-group latency (``latency_s`` in its config).

    The shifted track is rate-limited again from ``rest`` (default: the robot's rest pose), since
    advancing a track that ramps up from rest would otherwise make its first frame jump.
    """
    lags = robot.motor_latency_s
    if not np.any(lags > 0):
        return motors
    start = robot.rest if rest is None else rest
    shifted = shift_earlier(motors.values, motors.fps, lags)
    values = safe_commands(shifted, motors.fps, robot.max_slew_per_s, start)
    meta = dict(motors.metadata, latency_compensated_s={g: v for g, v in robot.latency_s.items()})
    return MotorTrack(values, motors.fps, meta, layout=motors.layout)
