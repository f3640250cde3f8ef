"""BlendshapeTrack: per-frame ARKit-52 weights plus head pose, uniformly sampled."""

from dataclasses import dataclass, field

import numpy as np

from singingbot.errors import InvalidTrackError
from singingbot.tracks._timeline import UniformTimeline
from singingbot.tracks._validate import check_fps, check_matrix, check_unit_range, resample_linear
from singingbot.vocabulary import ARKIT_INDEX, ARKIT_NAMES, HEAD_POSE_NAMES


@dataclass
class BlendshapeTrack(UniformTimeline):
    """Face expression over time.

    Attributes
    ----------
    weights : np.ndarray, shape (T, 52), float64 in [0, 1]
        ARKit blendshape weights in :data:`~singingbot.vocabulary.ARKIT_NAMES` order.
    head_pose : np.ndarray, shape (T, 3), radians
        Head pitch, yaw, roll (see :data:`~singingbot.vocabulary.HEAD_POSE_NAMES`).
    fps : float
        Frames per second; frame i is at time i / fps seconds.
    confidence : np.ndarray or None, shape (T,), in [0, 1]
        Per-frame face detection confidence, when the track comes from a detector.
    metadata : dict
        Free-form provenance (source file, gaps, driver settings); not written to CSV.
    """

    weights: np.ndarray
    head_pose: np.ndarray
    fps: float
    confidence: np.ndarray | None = None
    metadata: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.fps = check_fps(self.fps, "blendshape track")
        self.weights = check_matrix(self.weights, len(ARKIT_NAMES), "blendshape track", ARKIT_NAMES)
        self.weights = check_unit_range(self.weights, "blendshape track", ARKIT_NAMES)
        self.head_pose = check_matrix(self.head_pose, 3, "blendshape track head pose", HEAD_POSE_NAMES)
        if self.head_pose.shape[0] != self.weights.shape[0]:
            raise_len("head_pose", self.head_pose.shape[0], self.weights.shape[0])
        if self.confidence is not None:
            conf = check_matrix(
                np.asarray(self.confidence).reshape(-1, 1), 1, "blendshape track confidence", ("confidence",)
            )
            if conf.shape[0] != self.weights.shape[0]:
                raise_len("confidence", conf.shape[0], self.weights.shape[0])
            check_unit_range(conf, "blendshape track confidence", ("confidence",))
            self.confidence = conf[:, 0]

    @property
    def n_frames(self) -> int:
        return self.weights.shape[0]

    def channel(self, name: str) -> np.ndarray:
        """One blendshape's weights over time, shape (T,)."""
        return self.weights[:, ARKIT_INDEX[name]]

    @classmethod
    def rest(cls, n_frames: int, fps: float) -> "BlendshapeTrack":
        """A neutral face (all weights 0, head still) of ``n_frames`` frames."""
        return cls(np.zeros((n_frames, len(ARKIT_NAMES))), np.zeros((n_frames, 3)), fps)

    def resampled(self, fps: float) -> "BlendshapeTrack":
        """The same track linearly resampled to ``fps`` (same duration)."""
        fps = check_fps(fps, "resample")
        if fps == self.fps:
            return self
        conf = None if self.confidence is None else resample_linear(self.confidence[:, None], self.fps, fps)[:, 0]
        return BlendshapeTrack(
            resample_linear(self.weights, self.fps, fps),
            resample_linear(self.head_pose, self.fps, fps),
            fps,
            conf,
            dict(self.metadata),
        )


def raise_len(what: str, got: int, expected: int) -> None:
    raise InvalidTrackError(f"blendshape track: {what} has {got} frames but weights have {expected}")
