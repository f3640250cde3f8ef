"""Live face reading: MediaPipe on each frame's own timestamp, head pose made relative, lost faces handled.

- Detection: :class:`~singingbot.sources.face_extractor.FaceExtractor` (VIDEO mode) is given each frame
  with the frame's own source time in milliseconds (kept strictly increasing), so its tracker sees the
  real spacing of the frames that got through, dropped ones included.
- Head pose is relative to a reference: the median absolute pose of the first
  :data:`REFERENCE_FRAMES` frames with a face (0.5 s at 30 fps; until then, of those seen so far).
  Offline extraction uses the whole clip's median instead, which a live source cannot know.
- Lost face: the last reading is held for :data:`HOLD_S` (0.25 s, the longest gap offline extraction
  bridges, :data:`~singingbot.sources.gaps.MAX_INTERPOLATED_GAP_S`), then eased to rest (all weights
  and head angles to 0) over :data:`EASE_S` (0.5 s, smoothstep), and held at rest until a face returns.
- No face at all within :data:`FACE_TIMEOUT_S` (3 s) of the first frame, or in a shorter stream:
  :class:`~singingbot.errors.NoFaceError`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from singingbot.errors import NoFaceError
from singingbot.sources.face_extractor import FaceObservation
from singingbot.sources.gaps import MAX_INTERPOLATED_GAP_S
from singingbot.sources.live.frames import LiveFrame
from singingbot.vocabulary import ARKIT_NAMES

HOLD_S = MAX_INTERPOLATED_GAP_S
"""Seconds a lost face's last reading is held before easing to rest."""
EASE_S = 0.5
"""Seconds of the ease from the held reading to rest."""
FACE_TIMEOUT_S = 3.0
"""Seconds from the first frame within which a face must appear."""
REFERENCE_FRAMES = 15
"""Frames with a face whose median head pose is the zero of the relative head pose."""

FACE, HELD, EASING, REST = "face", "held", "easing", "rest"


@dataclass(frozen=True)
class FaceReading:
    """What the pipeline uses for one frame.

    Attributes
    ----------
    weights : np.ndarray, shape (52,), in [0, 1]
    head_pose : np.ndarray, shape (3,), radians, relative to the reference pose
    state : str
        ``"face"`` (seen in this frame), ``"held"``, ``"easing"`` or ``"rest"`` (lost-face rule).
    observation : FaceObservation or None
        The raw detection of this frame.
    """

    weights: np.ndarray
    head_pose: np.ndarray
    state: str
    observation: FaceObservation | None


def ease_out(u: float) -> float:
    """1 at u <= 0, 0 at u >= 1, smoothstep between (no velocity jump at either end)."""
    u = min(max(u, 0.0), 1.0)
    return 1.0 - u * u * (3.0 - 2.0 * u)


class LiveFaceReader:
    """Turn live frames into :class:`FaceReading` s (see the module docstring for the rules).

    Parameters
    ----------
    extractor : object with ``detect(rgb, timestamp_ms) -> FaceObservation | None``, already open
    name : str
        The source's name for error messages.
    hold_s, ease_s, face_timeout_s : float
        The lost-face times (defaults :data:`HOLD_S`, :data:`EASE_S`, :data:`FACE_TIMEOUT_S`).
    """

    def __init__(
        self,
        extractor: Any,
        *,
        name: str = "source",
        hold_s: float = HOLD_S,
        ease_s: float = EASE_S,
        face_timeout_s: float = FACE_TIMEOUT_S,
    ):
        self.extractor = extractor
        self.name = name
        self.hold_s, self.ease_s, self.face_timeout_s = float(hold_s), float(ease_s), float(face_timeout_s)
        self._last_ms = -1
        self._poses: list[np.ndarray] = []
        self._reference = np.zeros(3)
        self._last: tuple[np.ndarray, np.ndarray] | None = None
        self._last_seen_t = 0.0
        self.frames_read = 0
        self.frames_with_face = 0

    @property
    def reference_pose(self) -> np.ndarray:
        """The absolute head pose (radians) that reads as 0."""
        return self._reference.copy()

    def warm_up(self, rgb: np.ndarray | None) -> None:
        """Run the detector once (at timestamp 0) on ``rgb`` (or a black frame) so the first live frame
        does not pay for building MediaPipe's graphs; the result is not used."""
        if rgb is None:
            rgb = np.zeros((256, 256, 3), dtype=np.uint8)
        self.extractor.detect(rgb, 0)
        self._last_ms = 0

    def read(self, frame: LiveFrame) -> FaceReading:
        """Detect the face in ``frame`` and apply the rules."""
        ms = max(int(round(frame.t * 1000.0)), self._last_ms + 1)
        self._last_ms = ms
        return self.update(frame.t, self.extractor.detect(frame.rgb, ms))

    def update(self, t: float, observation: FaceObservation | None) -> FaceReading:
        """Apply the rules to a detection (or None) at source time ``t`` seconds."""
        self.frames_read += 1
        rest_w, rest_p = np.zeros(len(ARKIT_NAMES)), np.zeros(3)
        if observation is not None:
            self.frames_with_face += 1
            if len(self._poses) < REFERENCE_FRAMES:
                self._poses.append(np.asarray(observation.head_pose, dtype=np.float64))
                self._reference = np.median(np.array(self._poses), axis=0)
            pose = np.asarray(observation.head_pose, dtype=np.float64) - self._reference
            weights = np.asarray(observation.weights, dtype=np.float64)
            self._last, self._last_seen_t = (weights, pose), t
            return FaceReading(weights, pose, FACE, observation)
        if self._last is None:
            if t >= self.face_timeout_s:
                raise NoFaceError(f"{self.name}: no face in the first {self.face_timeout_s:g} s of frames")
            return FaceReading(rest_w, rest_p, REST, None)
        gap = t - self._last_seen_t
        if gap <= self.hold_s:
            return FaceReading(self._last[0].copy(), self._last[1].copy(), HELD, None)
        scale = ease_out((gap - self.hold_s) / self.ease_s) if self.ease_s > 0 else 0.0
        if scale <= 0.0:
            return FaceReading(rest_w, rest_p, REST, None)
        return FaceReading(self._last[0] * scale, self._last[1] * scale, EASING, None)

    def finish(self) -> None:
        """At the end of a source: raise NoFaceError if no frame had a face."""
        if self.frames_with_face == 0:
            raise NoFaceError(f"{self.name}: no face in any of the {self.frames_read} frames read")
