"""Time axis shared by the track types: frame i is at i / fps seconds."""

import numpy as np


class UniformTimeline:
    """Mixin for uniformly sampled tracks; subclasses provide ``fps`` and ``n_frames``."""

    fps: float

    @property
    def n_frames(self) -> int:
        raise NotImplementedError

    @property
    def duration(self) -> float:
        """Seconds covered: n_frames / fps."""
        return self.n_frames / self.fps

    @property
    def times(self) -> np.ndarray:
        """Frame times in seconds, shape (T,)."""
        return np.arange(self.n_frames) / self.fps
