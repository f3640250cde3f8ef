"""MotorTrack: per-frame normalized commands for the motors of one head's layout (Hobbs: 32)."""

from dataclasses import dataclass, field

import numpy as np

from singingbot.motor_layout import MotorLayout, default_layout
from singingbot.tracks._timeline import UniformTimeline
from singingbot.tracks._validate import check_fps, check_matrix, check_unit_range, resample_linear


@dataclass
class MotorTrack(UniformTimeline):
    """Motor commands over time.

    Attributes
    ----------
    values : np.ndarray, shape (T, n_motors), float64 in [0, 1]
        Normalized servo commands in the layout's column order (``layout.motor_names``).
    fps : float
        Frames per second; frame i is at time i / fps seconds.
    metadata : dict
        Free-form provenance; not written to CSV.
    layout : MotorLayout
        The head the commands are for (default: :func:`~singingbot.motor_layout.default_layout`).
    """

    values: np.ndarray
    fps: float
    metadata: dict = field(default_factory=dict)
    layout: MotorLayout = field(default=None, repr=False, compare=False)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        if self.layout is None:
            self.layout = default_layout()
        names = self.layout.motor_names
        self.fps = check_fps(self.fps, "motor track")
        self.values = check_matrix(self.values, len(names), "motor track", names)
        self.values = check_unit_range(self.values, "motor track", names)

    @property
    def n_frames(self) -> int:
        return self.values.shape[0]

    def motor(self, name: str) -> np.ndarray:
        """One motor's commands over time, shape (T,)."""
        return self.values[:, self.layout.motor_index[name]]

    def resampled(self, fps: float) -> "MotorTrack":
        """Linearly resampled to ``fps``. Linear interpolation never increases a per-second slew."""
        fps = check_fps(fps, "resample")
        if fps == self.fps:
            return self
        return MotorTrack(resample_linear(self.values, self.fps, fps), fps, dict(self.metadata), layout=self.layout)
