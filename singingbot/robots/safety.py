"""The safety layer: one place, shared by every backend, between whoever computes commands and the wire.

:class:`SafeRobot` wraps any :class:`~singingbot.robot_interface.robot.Robot` (sim, maestro, plug-in) and

- clips every command to [0, 1] and to the slew limit of the robot config (``max_slew_per_s / fps``
  per frame, :func:`singingbot.mapping.slew.limit_step`), counting the frames it had to change;
- :meth:`ramp_to` moves from the current pose to a target within the slew limit, in real time
  (used on start: current pose or rest -> first frame; and on stop: -> rest);
- runs a watchdog thread that ramps the head back to rest if no command went out for
  ``watchdog_s`` (0.25 s: a stalled process or a blocked producer). It is armed by the caller's first
  command (``send_action``, ``ramp_to`` or ``keepalive``): until then the head holds the pose it was found
  in, so start-up work after :meth:`connect` (e.g. building MediaPipe's graphs) is not a stall;
- :meth:`close` ramps to rest and disconnects (call it from ``finally``: end of song, Ctrl-C,
  SIGTERM, any exception);
- with ``dry_run`` prints each command instead of sending it (the backend is never connected).
"""

import sys
import threading
import time
from dataclasses import dataclass
from typing import Any, TextIO

import numpy as np

from singingbot.mapping.slew import limit_step
from singingbot.robot_interface.robot import Robot

WATCHDOG_S = 0.25
"""Seconds without a command after which the watchdog returns the head to rest."""
HOLD_REST_S = 0.3
"""After the ramp to rest, rest is held this long before disconnecting (the servos arrive, then let go)."""
_EPS = 1e-9


@dataclass
class SafetyCounts:
    """What the safety layer changed or did, since connect.

    Attributes
    ----------
    sent : commands that went out (song frames, ramps and watchdog frames)
    range_clipped : song frames with a value outside [0, 1] (clipped)
    slew_limited : song frames with a step larger than the slew limit (limited)
    watchdog_trips : times the watchdog took over and ramped towards rest
    watchdog_frames : commands the watchdog sent
    """

    sent: int = 0
    range_clipped: int = 0
    slew_limited: int = 0
    watchdog_trips: int = 0
    watchdog_frames: int = 0


class SafeRobot:
    """A robot behind the safety layer.

    Parameters
    ----------
    robot : the backend (not yet connected)
    fps : command rate; the slew limit per command is ``max_slew_per_s / fps``
    watchdog_s : watchdog timeout in seconds (None: no watchdog)
    dry_run : print commands to ``out`` instead of sending them
    out : where ``dry_run`` prints (default stdout)
    clock : monotonic time source in seconds (tests may pass their own)
    """

    def __init__(
        self,
        robot: Robot,
        *,
        fps: float,
        watchdog_s: float | None = WATCHDOG_S,
        dry_run: bool = False,
        out: TextIO | None = None,
        clock: Any = time.monotonic,
    ):
        self.robot = robot
        self.layout = robot.layout
        self.fps = float(fps)
        self.max_step = self.layout.max_slew_per_s / self.fps
        self.rest = self.layout.rest
        self.watchdog_s = watchdog_s
        self.dry_run = dry_run
        self.out = out or sys.stdout
        self.clock = clock
        self.counts = SafetyCounts()
        self.last_sent: np.ndarray | None = None
        self._lock = threading.RLock()
        self._last_command_time = 0.0  # last command from the caller (not from the watchdog)
        self._armed = False  # the watchdog waits for the caller's first command (module docstring)
        self._watchdog: threading.Thread | None = None
        self._stop = threading.Event()
        self._t0 = 0.0
        self.watchdog_error: BaseException | None = None

    # ------------------------------------------------------------------ lifecycle
    @property
    def is_connected(self) -> bool:
        return self.last_sent is not None

    def connect(self) -> np.ndarray:
        """Connect the backend, read where the head is (rest if it cannot say) and start the watchdog.

        Returns the current pose (n_motors,).
        """
        if not self.dry_run:
            self.robot.connect()
        pose = self.current_pose()
        self._t0 = self.clock()
        self.last_sent = pose
        self._last_command_time = self.clock()
        self._armed = False
        if self.watchdog_s is not None:
            self._stop.clear()
            self._watchdog = threading.Thread(target=self._watch, name="singingbot-watchdog", daemon=True)
            self._watchdog.start()
        return pose

    def current_pose(self) -> np.ndarray:
        """The backend's reported motor positions, or the rest pose if it reports none."""
        if self.dry_run:
            return self.rest.copy()
        try:
            pos = self.robot.get_observation().get("motor_positions")
        except NotImplementedError:
            pos = None
        if pos is None:
            return self.rest.copy()
        pos = np.asarray(pos, dtype=float)
        if pos.shape != self.rest.shape or not np.isfinite(pos).all():
            return self.rest.copy()
        return np.clip(pos, 0.0, 1.0)

    def close(self, *, ramp: bool = True, hold_s: float = HOLD_REST_S) -> None:
        """Ramp to rest and hold it ``hold_s`` (unless ``ramp`` is False), stop the watchdog, disconnect. Idempotent."""
        if self.last_sent is None:
            return
        try:
            if ramp:
                self.ramp_to(self.rest)
                self.hold(hold_s)
        finally:
            self._stop.set()
            if self._watchdog is not None and self._watchdog is not threading.current_thread():
                self._watchdog.join(timeout=2.0)
            self._watchdog = None
            self.last_sent = None
            if not self.dry_run:
                self.robot.disconnect()

    def __enter__(self) -> "SafeRobot":
        self.connect()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ sending
    def _emit(self, command: np.ndarray) -> np.ndarray:
        """Send an already safe command (lock held)."""
        if self.dry_run:
            t = self.clock() - self._t0
            self.out.write(f"{t:9.4f} " + " ".join(f"{v:.4f}" for v in command) + "\n")
            sent = command
        else:
            sent = np.asarray(self.robot.send_action(command), dtype=float)
        self.last_sent = command.copy()
        self.counts.sent += 1
        return sent

    def send_action(self, command: np.ndarray) -> np.ndarray:
        """Clip ``command`` to [0, 1] and the slew limit from the last command, send it, return what was sent."""
        command = np.asarray(command, dtype=float)
        if command.shape != self.rest.shape:
            raise ValueError(f"motor command: expected shape {self.rest.shape}, got {command.shape}")
        if not np.isfinite(command).all():
            raise ValueError("motor command: contains NaN or infinite values")
        with self._lock:
            if self.last_sent is None:
                raise RuntimeError("SafeRobot is not connected; call connect() first")
            if command.min() < -_EPS or command.max() > 1 + _EPS:
                self.counts.range_clipped += 1
            safe = limit_step(self.last_sent, command, self.max_step)
            if np.any(np.abs(safe - np.clip(command, 0.0, 1.0)) > _EPS):
                self.counts.slew_limited += 1
            sent = self._emit(safe)
            self._commanded()
            return sent

    def _commanded(self) -> None:
        """A command from the caller went out: restart the watchdog's timeout, and arm it (module docstring)."""
        self._last_command_time = self.clock()
        self._armed = True

    def idle_s(self) -> float:
        """Seconds since the caller's last command (or keepalive)."""
        return self.clock() - self._last_command_time

    def keepalive(self) -> None:
        """Re-send the last command (the sender is alive but has nothing new yet, e.g. waiting for the audio)."""
        with self._lock:
            if self.last_sent is not None:
                self._emit(self.last_sent)
                self._commanded()

    def ramp_to(self, target: np.ndarray, *, sleep: Any = time.sleep) -> int:
        """Move to ``target`` within the slew limit, one command per 1/fps in real time; returns commands sent."""
        target = np.clip(np.asarray(target, dtype=float), 0.0, 1.0)
        n = 0
        next_t = self.clock()
        while True:
            with self._lock:
                if self.last_sent is None:
                    return n
                if np.all(np.abs(self.last_sent - target) <= _EPS):
                    return n
                self._emit(limit_step(self.last_sent, target, self.max_step))
                self._commanded()
            n += 1
            next_t += 1.0 / self.fps
            delay = next_t - self.clock()
            if delay > 0:
                sleep(delay)

    def hold(self, seconds: float, *, sleep: Any = time.sleep) -> int:
        """Re-send the last command once per frame for ``seconds``; returns commands sent."""
        n = int(round(seconds * self.fps))
        for _ in range(n):
            self.keepalive()
            sleep(1.0 / self.fps)
        return n

    # ------------------------------------------------------------------ watchdog
    def _watch(self) -> None:
        period = 1.0 / self.fps
        poll = min(0.005, self.watchdog_s / 10)
        tripped, next_step = False, 0.0
        try:
            while not self._stop.wait(poll):
                with self._lock:
                    if self.last_sent is None:
                        return
                    now = self.clock()
                    if not self._armed or now - self._last_command_time < self.watchdog_s:
                        tripped = False
                        continue
                    if np.all(np.abs(self.last_sent - self.rest) <= _EPS):
                        continue
                    if not tripped:
                        tripped, next_step = True, now
                        self.counts.watchdog_trips += 1
                    if now >= next_step:
                        self._emit(limit_step(self.last_sent, self.rest, self.max_step))
                        self.counts.watchdog_frames += 1
                        next_step += period
        except BaseException as exc:  # e.g. a port lost while returning to rest: kept for the caller to report
            self.watchdog_error = exc

    def summary(self) -> str:
        """One line: what the safety layer changed."""
        c = self.counts
        text = f"safety: {c.slew_limited} frames slew-limited, {c.range_clipped} clipped to [0, 1]"
        if c.watchdog_trips:
            text += f", watchdog returned the head to rest {c.watchdog_trips}x ({c.watchdog_frames} commands)"
        return text
