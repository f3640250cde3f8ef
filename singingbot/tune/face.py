"""The face ``singingbot tune`` shows: the MuJoCo head rendered off-screen and read by MediaPipe's extractor."""

from pathlib import Path

import numpy as np

from singingbot.calibration.perception import ExtractorClock, SimPerception


class SimFace:
    """The simulated head behind :class:`~singingbot.tune.session.TuneSession`.

    Create, :meth:`open` and use it on one thread (the renderer's OpenGL context belongs to it).

    Parameters
    ----------
    size : int
        Rendered frame size in pixels.
    settle_s : float
        Seconds of physics per change before the frame is rendered and read.
    reads : int
        Readings of each settled frame (the last counts: MediaPipe's tracker converges over a few).
    robot_config : path, optional
        Robot YAML (default: the bundled ``hobbs.yaml``).
    """

    def __init__(
        self, *, size: int = 256, settle_s: float = 0.4, reads: int = 2, robot_config: str | Path | None = None
    ):
        self.size, self.settle_s, self.reads, self.robot_config = size, settle_s, max(1, reads), robot_config
        self.sim = None
        self.extractor = None
        self.clock: ExtractorClock | None = None

    def open(self) -> "SimFace":
        """Load the model, create the renderer and open the extractor (MediaPipe's graphs take a few seconds)."""
        from singingbot.robots import SimHeadConfig, make_robot
        from singingbot.sources.face_extractor import FaceExtractor

        self.sim = make_robot("sim", SimHeadConfig(size=self.size, realtime=False, layout_file=self.robot_config))
        self.sim.connect()
        try:
            self.extractor = FaceExtractor().open()
        except BaseException:
            self.sim.disconnect()
            raise
        self.clock = ExtractorClock(self.extractor)
        return self

    def observe(self, command: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """Hold ``command`` for ``settle_s`` from the current state, render, read (see ``Face.observe``)."""
        self.sim.settle(np.clip(command, 0.0, 1.0), seconds=self.settle_s)
        image = self.sim.get_observation()["image"]
        weights = None
        for _ in range(self.reads):
            weights = self.clock.read(image)
        return image, weights

    def perception(self, rest: np.ndarray) -> SimPerception:
        """The face as ``singingbot calibrate`` reads it (each pose from rest), on this sim and extractor."""
        perception = SimPerception(self.sim, self.extractor, self.settle_s, rest_command=rest)
        perception.clock = self.clock  # one clock: the extractor's timestamps must keep increasing
        return perception

    def close(self) -> None:
        if self.extractor is not None:
            self.extractor.close()
            self.extractor = None
        if self.sim is not None:
            self.sim.disconnect()
            self.sim = None
