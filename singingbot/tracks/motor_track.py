"""MotorTrack: per-frame normalized commands for the 32 Hobbs motors."""

from dataclasses import dataclass, field

import numpy as np

from singingbot.robot import MOTOR_INDEX, MOTOR_NAMES
from singingbot.tracks._timeline import UniformTimeline
from singingbot.tracks._validate import check_fps, check_matrix, check_unit_range, resample_linear


@dataclass
class MotorTrack(UniformTimeline):
    """Motor commands over time.

    Attributes
    ----------
    values : np.ndarray, shape (T, 32), float64 in [0, 1]
        Normalized servo commands in :data:`~singingbot.robot.MOTOR_NAMES` order.
    fps : float
        Frames per second; frame i is at time i / fps seconds.
    metadata : dict
        Free-form provenance; not written to CSV.
    """

    values: np.ndarray
    fps: float
    metadata: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.fps = check_fps(self.fps, "motor track")
        self.values = check_matrix(self.values, len(MOTOR_NAMES), "motor track", MOTOR_NAMES)
        self.values = check_unit_range(self.values, "motor track", MOTOR_NAMES)

    @property
    def n_frames(self) -> int:
        return self.values.shape[0]

    def motor(self, name: str) -> np.ndarray:
        """One motor's commands over time, shape (T,)."""
        return self.values[:, MOTOR_INDEX[name]]

    def resampled(self, fps: float) -> "MotorTrack":
        """Linearly resampled to ``fps``. Linear interpolation never increases a per-second slew."""
        fps = check_fps(fps, "resample")
        if fps == self.fps:
            return self
        return MotorTrack(resample_linear(self.values, self.fps, fps), fps, dict(self.metadata))
