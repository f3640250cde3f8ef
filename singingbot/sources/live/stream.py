"""``--stream VIDEO``: a video file fed to the pipeline at its own frame rate, in real time.

Frames are decoded with :func:`singingbot.io.video.iter_frames` (display rotation undone) and each is
released when the playback clock reaches its timestamp, as a camera would deliver it. The clock is a
monotonic software clock from :meth:`~StreamSource.start`, or the audio playback position when the
stream's audio is played (so picture and sound stay together).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from singingbot.errors import VideoInputError
from singingbot.io.frames import display_rotation, upright
from singingbot.io.video import iter_frames, video_info
from singingbot.sources.live.frames import FrameSource, LiveFrame

MAX_SLEEP_S = 0.005
"""Longest sleep between clock checks while waiting for a frame's time (bounds the release jitter)."""


class StreamSource(FrameSource):
    """Release a video file's frames in real time.

    Parameters
    ----------
    path : str or Path
        Any video PyAV decodes.
    clock : callable returning seconds, optional
        Playback position since :meth:`start` (default: ``time.perf_counter()`` since :meth:`start`).
    lockstep : bool
        Not real time: hand over every frame as soon as the previous one was taken (nothing dropped);
        for tests and offline runs on a machine too slow for real time.

    Raises
    ------
    VideoInputError
        (from ``open``) The file is missing, empty, not a video or holds no decodable frame.
    """

    def __init__(self, path: str | Path, *, clock: Callable[[], float] | None = None, lockstep: bool = False):
        super().__init__()
        self.lockstep = bool(lockstep)
        self.path = Path(path)
        self.name = f"stream {self.path.name}"
        self._clock = clock
        self._frames: Iterator[tuple[float, np.ndarray]] | None = None
        self._first: tuple[float, np.ndarray] | None = None
        self.rotation = 0
        self.duration = 0.0
        self.has_audio = False

    def open(self) -> None:
        info = video_info(self.path)
        self.fps, self.has_audio, self.duration = info.fps, info.has_audio, info.duration
        self.rotation = display_rotation(self.path)
        self._frames = iter_frames(self.path)
        try:
            self._first = next(self._frames)
        except StopIteration:
            raise VideoInputError(f"{self.path}: the video holds no decodable frames") from None

    def release(self) -> None:
        if self._frames is not None:
            self._frames.close()  # type: ignore[attr-defined]
            self._frames = None

    def preview(self) -> np.ndarray | None:
        return None if self._first is None else upright(self._first[1], self.rotation)

    def start(self, clock: Callable[[], float] | None = None) -> None:
        if clock is not None:
            self._clock = clock
        if self._clock is None:
            t_start = time.perf_counter()
            self._clock = lambda: time.perf_counter() - t_start
        super().start()

    def _produce(self) -> None:
        assert self._frames is not None and self._first is not None and self._clock is not None
        t0 = self._first[0]
        pending: tuple[float, np.ndarray] | None = self._first
        index = 0
        while pending is not None and not self._stop.is_set():
            t_abs, rgb = pending
            t = t_abs - t0
            rgb = upright(rgb, self.rotation)
            while not self.lockstep and (wait := t - self._clock()) > 0 and not self._stop.is_set():
                time.sleep(min(wait, MAX_SLEEP_S))
            self.slot.put(LiveFrame(index, t, rgb, time.perf_counter()), block=self.lockstep, stop=self._stop)
            index += 1
            pending = next(self._frames, None)
