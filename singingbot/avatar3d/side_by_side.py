"""The avatar beside the robot: ICT avatar frames of a BlendshapeTrack, rendered in their own thread.

The robot's renderer keeps its GL context current in the playing thread; the avatar renderer is created
and used only in one worker thread (EGL contexts are current per thread), so the two never interfere and
the avatar frame of step i is rendered while the robot's physics and render of step i run. The avatar's
posing (blend shapes, normals, the faces that face the camera: numpy, no GL) runs in a second thread one
frame ahead, so the GL thread only uploads and rasterises: the avatar's frame takes the longer of the two
stages instead of their sum. The frames are the same either way.
"""

from __future__ import annotations

import time
from concurrent.futures import Future, ThreadPoolExecutor

import numpy as np

from singingbot.avatar3d.face_model import FaceModel
from singingbot.avatar3d.renderer import AvatarRenderer, PosedFrame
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
        self._pose_seconds = 0.0
        self._draw_seconds = 0.0
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="avatar")
        self._posing = ThreadPoolExecutor(max_workers=1, thread_name_prefix="avatar-pose")
        self._renderer: AvatarRenderer = self._pool.submit(AvatarRenderer, face, size, identity).result()
        self._ahead: dict[int, Future] = {}  # track frame -> its PosedFrame, started one frame early

    @property
    def busy_seconds(self) -> float:
        """Seconds spent posing and drawing avatar frames (the two overlap: posing runs a frame ahead)."""
        return self._pose_seconds + self._draw_seconds

    def _pose(self, k: int) -> PosedFrame:
        t0 = time.perf_counter()
        posed = self._renderer.pose(self.track.weights[k], self.track.head_pose[k])
        self._pose_seconds += time.perf_counter() - t0
        return posed

    def _draw(self, posed: Future) -> np.ndarray:
        frame = posed.result()
        t0 = time.perf_counter()
        self._renderer.upload(frame)
        rgb = self._renderer.draw()
        self._draw_seconds += time.perf_counter() - t0
        return rgb

    def submit(self, i: int) -> Future:
        """Start rendering frame ``i`` (the last track frame past its end); ``.result()`` is (size, size, 3) uint8."""
        last = self.track.n_frames - 1
        k = min(i, last)
        posed = self._ahead.pop(k, None) or self._posing.submit(self._pose, k)
        if min(i + 1, last) != k:
            self._ahead[k + 1] = self._posing.submit(self._pose, k + 1)
        return self._pool.submit(self._draw, posed)

    def close(self) -> None:
        self._posing.shutdown(cancel_futures=True)
        self._pool.submit(self._renderer.close).result()
        self._pool.shutdown()

    def __enter__(self) -> AvatarCompanion:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
