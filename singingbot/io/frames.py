"""The one way frames leave a video for the face extractor: decoded ahead, upright, on a clean clock.

:func:`read_frames` serves both ``extract`` (:mod:`singingbot.sources.video_source`) and ``eval``
(:mod:`singingbot.metrics.evaluator`), so both see the same frames at the same times:

- decoding runs in a background thread at most ``depth`` frames ahead of the consumer (:func:`prefetch`);
- a display rotation (portrait phone video stored as landscape frames plus a display matrix) is undone
  (:func:`display_rotation`, :func:`upright`), so faces are upright;
- frame time ``t`` is seconds after the first decoded frame, strictly increasing (a repeated or backwards
  timestamp of a broken file becomes the previous time + 1 us), and ``timestamp_ms`` is the strictly
  increasing integer millisecond clock MediaPipe's VIDEO mode requires.
"""

from __future__ import annotations

import queue
import threading
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

import numpy as np

from singingbot.io.video import iter_frames

T = TypeVar("T")


@dataclass(frozen=True)
class Frame:
    """One decoded frame: ``t`` seconds after the first frame, MediaPipe's ``timestamp_ms``, upright ``rgb``
    (H, W, 3) uint8."""

    t: float
    timestamp_ms: int
    rgb: np.ndarray


def display_rotation(path: str | Path) -> int:
    """Counter-clockwise rotation in degrees (0, 90, 180 or 270) a player applies to show the video upright.

    Read from the first decoded frame's display matrix. Returns 0 when there is none or the file cannot be
    read here (reading errors are reported by :func:`singingbot.io.video.iter_frames`).
    """
    import av

    try:
        with av.open(str(path)) as container:
            for frame in container.decode(video=0):
                return int(round((frame.rotation or 0) / 90.0)) * 90 % 360
    except Exception:  # noqa: BLE001 - any failure here is reported by iter_frames
        return 0
    return 0


def upright(rgb: np.ndarray, rotation_deg: int) -> np.ndarray:
    """Rotate a frame counter-clockwise by ``rotation_deg`` (a multiple of 90)."""
    k = (rotation_deg // 90) % 4
    return np.ascontiguousarray(np.rot90(rgb, k=k)) if k else rgb


def prefetch(items: Iterator[T], depth: int = 4) -> Iterator[T]:
    """Iterate ``items`` in a background thread, at most ``depth`` items ahead (decoding overlaps detection).

    Exceptions raised by ``items`` are re-raised here, in the consumer.
    """
    q: queue.Queue = queue.Queue(maxsize=depth)
    done = object()
    stop = threading.Event()

    def work() -> None:
        try:
            for item in items:
                while not stop.is_set():
                    try:
                        q.put((None, item), timeout=0.1)
                        break
                    except queue.Full:
                        continue
                if stop.is_set():
                    return
        except BaseException as exc:  # noqa: BLE001 - handed to the consumer
            q.put((exc, None))
            return
        q.put((None, done))

    thread = threading.Thread(target=work, name="singingbot-decode", daemon=True)
    thread.start()
    try:
        while True:
            exc, item = q.get()
            if exc is not None:
                raise exc
            if item is done:
                return
            yield item
    finally:
        stop.set()
        thread.join(timeout=5)


def read_frames(path: str | Path, *, rotation_deg: int | None = None, depth: int = 4) -> Iterator[Frame]:
    """Every frame of a video, upright, with the clock rules of the module docstring.

    Parameters
    ----------
    path : str or Path
        Any video PyAV can decode.
    rotation_deg : int, optional
        Rotation to undo (default: the file's own, :func:`display_rotation`).
    depth : int
        Frames decoded ahead.

    Raises
    ------
    VideoInputError
        Missing, empty, corrupt or frame-less video.
    """
    rotation = display_rotation(path) if rotation_deg is None else rotation_deg
    t0: float | None = None
    t_last = 0.0
    last_ms = -1
    for t_abs, rgb in prefetch(iter_frames(path), depth):
        if t0 is None:
            t0 = t_abs
        t = t_abs - t0
        if t <= t_last and last_ms >= 0:
            t = t_last + 1e-6
        t_last = t
        last_ms = max(int(round(t * 1000)), last_ms + 1)
        yield Frame(t, last_ms, upright(rgb, rotation))
