"""What calibration looks through: a face that takes a motor command and is read by the extractor.

:class:`Perception` is the interface. :class:`SimPerception` is the MuJoCo testbench (the tested
backend). :class:`CameraPerception` is the same loop for a physical head: any robot object with the
LeRobot-style ``send_action`` and any camera with ``read() -> RGB uint8``.
"""

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np


@dataclass(frozen=True)
class Reading:
    """One perceived face: ARKit weights (52,) in [0, 1] and the image they were read from."""

    weights: np.ndarray
    image: np.ndarray


class Perception(Protocol):
    """A face that can be posed and read."""

    def observe(self, command: np.ndarray) -> Reading | None:
        """Hold ``command`` (32,) in [0, 1] until settled, capture, read; None if no face was found."""
        ...


class ExtractorClock:
    """Feeds strictly increasing timestamps to a VIDEO-mode extractor over independent images."""

    def __init__(self, extractor: Any, step_ms: int = 1000):
        """``step_ms``: time between readings as the extractor sees it (strictly increasing stamps)."""
        self.extractor = extractor
        self.step_ms = step_ms
        self.now_ms = 0

    def read(self, image: np.ndarray) -> np.ndarray | None:
        self.now_ms += self.step_ms
        obs = self.extractor.detect(image, self.now_ms)
        return None if obs is None else obs.weights


class SimPerception:
    """The simulated Hobbs head, rendered off-screen and read by the blendshape extractor.

    Parameters
    ----------
    sim : object with ``settle(command, seconds)`` and ``get_observation()["image"]``
        Usually a connected :class:`singingbot.sim.SimHobbs`.
    extractor : object with ``detect(rgb, timestamp_ms)``
        Usually an open :class:`singingbot.sources.face_extractor.FaceExtractor`.
    settle_s : float
        Seconds of physics per pose before the capture.
    reads : int
        Readings of the settled image; the last one counts. MediaPipe's VIDEO-mode tracker takes a
        few frames to converge on a changed face (measured: browInnerUp 0.55, 0.43, 0.42 on one image).
    rest_command : np.ndarray, shape (32,), optional
        If given, the head returns to rest before every pose and the extractor reads the rest face
        ``prime_reads`` times, so each pose is reached and read as a move from rest whatever came
        before. Both matter: the skin is a stretch-only membrane whose folds (between a lowered brow
        and the lid) settle differently depending on the way in (same motor positions, up to 240
        grey levels apart), and the tracker carries the previous face over. The same brow_down pose
        read browDown 0.40-0.77 after four different poses without the return, 0.72-0.74 with it.
    prime_reads : int
    """

    def __init__(
        self,
        sim: Any,
        extractor: Any,
        settle_s: float = 0.4,
        reads: int = 2,
        rest_command: np.ndarray | None = None,
        prime_reads: int = 2,
    ):
        self.sim = sim
        self.clock = ExtractorClock(extractor)
        self.settle_s = settle_s
        self.reads = max(1, int(reads))
        self.rest_command = None if rest_command is None else np.clip(np.asarray(rest_command, float), 0.0, 1.0)
        self.prime_reads = max(0, int(prime_reads))

    def _return_to_rest(self) -> None:
        if self.rest_command is None:
            return
        self.sim.settle(self.rest_command, seconds=self.settle_s)
        if self.prime_reads:
            image = self.sim.get_observation()["image"]
            for _ in range(self.prime_reads):
                self.clock.read(image)

    def observe(self, command: np.ndarray) -> Reading | None:
        self._return_to_rest()
        self.sim.settle(np.clip(command, 0.0, 1.0), seconds=self.settle_s)
        image = self.sim.get_observation()["image"]
        weights = None
        for _ in range(self.reads):
            weights = self.clock.read(image)
        return None if weights is None else Reading(weights, image)


class CameraPerception:
    """A physical head filmed by a camera (not run here: there is no hardware on this machine).

    Parameters
    ----------
    robot : object with ``send_action(command)``
        A connected real head (LeRobot-style interface). Commands should already be slew-safe:
        calibration moves in small steps from the previous pose, see :meth:`observe`.
    camera : object with ``read() -> (H, W, 3) uint8``
    extractor : object with ``detect(rgb, timestamp_ms)``
    settle_s : float
        Wall-clock seconds to wait for the servos and skin to settle before capturing.
    max_step : float
        Largest command change sent at once; bigger moves are split into steps (servo safety).
    sleep : callable
        ``time.sleep`` by default; injectable for tests.
    """

    def __init__(
        self,
        robot: Any,
        camera: Any,
        extractor: Any,
        settle_s: float = 0.6,
        max_step: float = 0.1,
        sleep: Callable[[float], None] = time.sleep,
    ):
        self.robot = robot
        self.camera = camera
        self.clock = ExtractorClock(extractor)
        self.settle_s = settle_s
        self.max_step = max_step
        self.sleep = sleep
        self._last: np.ndarray | None = None

    def observe(self, command: np.ndarray) -> Reading | None:
        target = np.clip(np.asarray(command, dtype=np.float64), 0.0, 1.0)
        start = target if self._last is None else self._last
        n_steps = max(1, int(np.ceil(np.abs(target - start).max() / self.max_step)))
        for k in range(1, n_steps + 1):
            self.robot.send_action(start + (target - start) * k / n_steps)
            self.sleep(0.05)
        self._last = target
        self.sleep(self.settle_s)
        image = self.camera.read()
        weights = self.clock.read(image)
        return None if weights is None else Reading(weights, image)
