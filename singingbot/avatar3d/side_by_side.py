"""The avatar beside the robot: ICT avatar frames of a BlendshapeTrack, rendered in their own thread.

The robot's renderer keeps its GL context current in the playing thread; the avatar renderer is created
and used only in one worker thread (EGL contexts are current per thread), so the two never interfere and
the avatar frame of step i is rendered while the robot's physics and render of step i run.
"""

from __future__ import annotations

import time
from concurrent.futures import Future, ThreadPoolExecutor

import numpy as np

from singingbot.avatar3d.face_model import FaceModel
from singingbot.avatar3d.renderer import AvatarRenderer
from singingbot.tracks import BlendshapeTrack


class AvatarCompanion:
    """Render ``track`` frame by frame on the ICT avatar, ``size`` x ``size``, in a worker thread.

    Parameters
    ----------
    track : the blendshape track behind the robot's motor track (same fps)
    face : FaceModel
    size : frame size in pixels (the robot's)
    identity : ICT identity (0 = generic)

    Frames must be requested in order (:meth:`submit`); use as a context manager.
    """

    def __init__(self, track: BlendshapeTrack, face: FaceModel, size: int, identity: int = 0):
        self.track = track
        self.busy_seconds = 0.0
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="avatar")
        self._renderer: AvatarRenderer = self._pool.submit(AvatarRenderer, face, size, identity).result()

    def _frame(self, i: int) -> np.ndarray:
        t0 = time.perf_counter()
        k = min(i, self.track.n_frames - 1)
        frame = self._renderer.render(self.track.weights[k], self.track.head_pose[k])
        self.busy_seconds += time.perf_counter() - t0
        return frame

    def submit(self, i: int) -> Future:
        """Start rendering frame ``i`` (the last track frame past its end); ``.result()`` is (size, size, 3) uint8."""
        return self._pool.submit(self._frame, i)

    def close(self) -> None:
        self._pool.submit(self._renderer.close).result()
        self._pool.shutdown()

    def __enter__(self) -> AvatarCompanion:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
