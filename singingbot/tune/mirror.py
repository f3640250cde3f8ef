"""``singingbot tune --robot maestro``: a real head that follows the tuned pose, through the safety layer."""

import threading
import time

import numpy as np

from singingbot.robot_interface.robot import Robot
from singingbot.robots.safety import SafeRobot


class RobotMirror:
    """Streams the latest tuned command to a robot at ``fps`` (a thread), behind :class:`SafeRobot`.

    Every frame goes through the safety layer: clipped to [0, 1] and to the robot config's slew limit (a
    slider jump becomes a ramp), and the watchdog returns the head to rest if this process stalls. The
    command is re-sent each frame so an idle page is not a stall. :meth:`close` ramps to rest and disconnects.

    Parameters
    ----------
    robot : Robot
        The backend (not yet connected), e.g. ``make_robot("maestro", MaestroConfig(port=...))``.
    fps : float
        Command rate.
    """

    def __init__(self, robot: Robot, *, fps: float = 30.0):
        self.safe = SafeRobot(robot, fps=fps)
        self.fps = float(fps)
        self._target: np.ndarray | None = None
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.error: BaseException | None = None

    def open(self) -> "RobotMirror":
        """Connect (the head holds where it is until the first command) and start streaming."""
        self._target = self.safe.connect()
        self._thread = threading.Thread(target=self._run, name="singingbot-tune-mirror", daemon=True)
        self._thread.start()
        return self

    def move_to(self, command: np.ndarray) -> None:
        """The pose the head should go to (it gets there within the slew limit)."""
        with self._lock:
            self._target = np.clip(np.asarray(command, dtype=float), 0.0, 1.0)

    def _run(self) -> None:
        next_t = time.monotonic()
        try:
            while not self._stop.is_set():
                with self._lock:
                    target = self._target
                self.safe.send_action(target)
                next_t += 1.0 / self.fps
                self._stop.wait(max(0.0, next_t - time.monotonic()))
        except BaseException as exc:  # a lost port: shown on the page, reported on close
            self.error = exc

    def status(self) -> str:
        """One line for the page: where the head is, or what went wrong."""
        if self.error is not None:
            return f"{self.safe.robot.name}: stopped: {self.error}"
        return f"{self.safe.robot.name}: following ({self.safe.counts.sent} commands, {self.safe.counts.slew_limited} slew-limited)"

    def close(self) -> None:
        """Stop streaming, ramp to rest, disconnect."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
        self.safe.close(ramp=self.error is None)
