"""``--camera N``: frames from an OpenCV ``VideoCapture`` device, stamped with their arrival time.

``N`` is a device index (``0`` = ``/dev/video0``) or anything ``cv2.VideoCapture`` opens (a device path,
a URL). A camera that cannot be opened, or that stops delivering frames, raises :class:`VideoInputError`.
"""

from __future__ import annotations

import os
import time
from typing import Any

from singingbot.errors import VideoInputError
from singingbot.native_logs import silence_native_stderr
from singingbot.sources.live.frames import FrameSource, LiveFrame

DEFAULT_CAMERA_FPS = 30.0
"""Frame rate assumed when the device does not report one."""


class CameraSource(FrameSource):
    """Read a camera on a background thread; each frame's time is its arrival since the first.

    Parameters
    ----------
    device : int or str
        Camera index or a device path / URL.
    """

    def __init__(self, device: int | str):
        super().__init__()
        self.device = device
        self.name = f"camera {device}"
        self._capture: Any = None

    def open(self) -> None:
        import cv2

        if os.environ.get("SINGINGBOT_NATIVE_LOGS") != "1":  # OpenCV's own warnings would bury our one line
            cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_SILENT)
        with silence_native_stderr():  # FFmpeg's probing of a missing device prints regardless
            capture = cv2.VideoCapture(self.device)
        if not capture.isOpened():
            capture.release()
            raise VideoInputError(f"camera {self.device}: cannot open it (no such device, or it is busy)")
        fps = float(capture.get(cv2.CAP_PROP_FPS) or 0.0)
        self.fps = fps if 1.0 <= fps <= 240.0 else DEFAULT_CAMERA_FPS
        self._capture = capture

    def release(self) -> None:
        if self._capture is not None:
            self._capture.release()
            self._capture = None

    def _produce(self) -> None:
        import cv2

        first: float | None = None
        index = 0
        while not self._stop.is_set():
            ok, bgr = self._capture.read()
            arrival = time.perf_counter()
            if not ok or bgr is None:
                raise VideoInputError(
                    f"camera {self.device}: stopped delivering frames after {index} frame(s) (disconnected?)"
                )
            first = arrival if first is None else first
            rgb = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
            self.slot.put(LiveFrame(index, arrival - first, rgb, arrival))
            index += 1
