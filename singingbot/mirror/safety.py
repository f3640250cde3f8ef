"""The last step before the wire: clip to [0, 1], limit the slew rate over the time since the last command.

Interim: this stands in for the perform branch's shared safety layer until it is merged.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from singingbot.robot import RobotConfig

REST_TOLERANCE = 1e-9


class SlewGuard:
    """Send commands to ``send`` never outside [0, 1] and never faster than the robot's slew limit.

    Parameters
    ----------
    robot : RobotConfig
        Rest pose and per-motor ``max_slew_per_s``.
    send : callable
        ``send_action`` of the robot; receives (32,) commands in [0, 1].
    start : np.ndarray, optional
        The head's pose before the first command (default the rest pose).
    clock : callable
        Seconds (monotonic); the slew limit is applied over its elapsed time between commands. If it
        has a ``sleep(seconds)`` method, the ramp to rest waits with it (a virtual clock advances).
    """

    def __init__(
        self,
        robot: RobotConfig,
        send: Callable[[np.ndarray], object],
        *,
        start: np.ndarray | None = None,
        clock: Callable[[], float] = time.perf_counter,
    ):
        self.robot = robot
        self._send = send
        self._clock = clock
        self._slew = robot.max_slew_per_s
        self.last = np.array(robot.rest if start is None else start, dtype=np.float64)
        self._t_last = clock()  # the head is at ``start`` now
        self.frames_limited = 0
        self.commands_sent = 0

    def send(self, command: np.ndarray, *, min_dt_s: float = 0.0) -> np.ndarray:
        """Clip, rate-limit and send one command; returns what was sent.

        The allowed step is ``max_slew_per_s * max(elapsed, min_dt_s)``, elapsed since the previous
        command (or since construction, when the head was at ``start``).
        """
        now = self._clock()
        dt = max(now - self._t_last, min_dt_s)
        target = np.clip(np.nan_to_num(np.asarray(command, dtype=np.float64), nan=0.5), 0.0, 1.0)
        step = self._slew * dt
        out = np.clip(target, self.last - step, self.last + step)
        if np.any(np.abs(out - target) > 1e-12):
            self.frames_limited += 1
        self._send(out)
        self.last, self._t_last = out, now
        self.commands_sent += 1
        return out

    def at_rest(self) -> bool:
        return bool(np.all(np.abs(self.last - self.robot.rest) <= REST_TOLERANCE))

    def ramp_to_rest(self, fps: float, *, max_seconds: float = 5.0) -> int:
        """Send commands toward rest every ``1 / fps`` s until there (within the slew limit); returns frames sent."""
        period = 1.0 / fps
        frames = 0
        while not self.at_rest() and frames < max_seconds * fps:
            t0 = self._clock()
            self.send(self.robot.rest)
            frames += 1
            left = period - (self._clock() - t0)
            getattr(self._clock, "sleep", time.sleep)(left) if left > 0 else None
        return frames
