"""Newest-wins frame hand-over between a producer thread (camera, stream) and the mirror loop.

A producer :meth:`~LatestFrameSlot.put` s every frame the moment it arrives; the consumer
:meth:`~LatestFrameSlot.take` s the newest one. A frame still waiting when the next arrives is
dropped (the pipeline could not keep up) and counted in :attr:`~LatestFrameSlot.dropped`.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from types import TracebackType

import numpy as np


@dataclass(frozen=True)
class LiveFrame:
    """One frame as it arrived.

    Attributes
    ----------
    index : int
        Frame number in the source (0 = first frame; a dropped frame leaves a hole).
    t : float
        Source time in seconds since the first frame (the stream's timestamps, the camera's arrival times).
    rgb : np.ndarray, shape (H, W, 3), uint8
    arrival : float
        ``time.perf_counter()`` when the frame became available to the pipeline.
    """

    index: int
    t: float
    rgb: np.ndarray
    arrival: float


class LatestFrameSlot:
    """A one-frame mailbox: put replaces (and counts as dropped) a frame nobody took yet."""

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._frame: LiveFrame | None = None
        self._closed = False
        self._error: BaseException | None = None
        self.delivered = 0
        self.dropped = 0

    def put(self, frame: LiveFrame, *, block: bool = False, stop: threading.Event | None = None) -> None:
        """Hand over ``frame``; ``block``: first wait until the previous one was taken (or ``stop`` is set)."""
        with self._cond:
            while block and self._frame is not None and not (stop is not None and stop.is_set()):
                self._cond.wait(0.05)
            if self._frame is not None:
                self.dropped += 1
            self._frame = frame
            self.delivered += 1
            self._cond.notify_all()

    def close(self, error: BaseException | None = None) -> None:
        """No more frames; ``error`` (if any) is raised by :meth:`take` once the last frame was taken."""
        with self._cond:
            self._closed = True
            self._error = error
            self._cond.notify_all()

    def take(self, timeout: float | None = None) -> LiveFrame | None:
        """The newest frame, waiting for one; None when the source ended (or ``timeout`` passed).

        Raises the producer's error after its last frame.
        """
        deadline = None if timeout is None else time.monotonic() + timeout
        with self._cond:
            while self._frame is None and not self._closed:
                remaining = None if deadline is None else deadline - time.monotonic()
                if remaining is not None and remaining <= 0:
                    return None
                self._cond.wait(remaining)
            frame, self._frame = self._frame, None
            self._cond.notify_all()
            if frame is None and self._error is not None:
                raise self._error
            return frame

    @property
    def closed(self) -> bool:
        with self._cond:
            return self._closed and self._frame is None


class FrameSource:
    """Base of live sources: a producer thread feeding a :class:`LatestFrameSlot`.

    Subclasses set :attr:`fps`, :attr:`name` and implement :meth:`_produce` (runs in the thread; returns
    at the end of the source; raises a SingingBotError if the source fails, which :meth:`take` re-raises).
    Use as a context manager: ``__enter__`` opens (errors there are raised at once), :meth:`start`
    starts the clock.
    """

    fps: float = 30.0
    name: str = "source"

    def __init__(self) -> None:
        self.slot = LatestFrameSlot()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def open(self) -> None:
        """Acquire the device or file (raises on failure)."""

    def release(self) -> None:
        """Release the device or file (the thread has stopped)."""

    def _produce(self) -> None:
        raise NotImplementedError

    def _run(self) -> None:
        try:
            self._produce()
        except BaseException as exc:  # noqa: BLE001 - handed to the consumer
            self.slot.close(exc)
            return
        self.slot.close()

    def preview(self) -> np.ndarray | None:
        """A representative frame available before :meth:`start` (to warm up the detector), or None."""
        return None

    def start(self, clock: Callable[[], float] | None = None) -> None:
        """Start delivering frames on a background thread; ``clock`` (seconds since start) paces file sources."""
        self._thread = threading.Thread(target=self._run, name=f"singingbot-{self.name}", daemon=True)
        self._thread.start()

    def take(self, timeout: float | None = None) -> LiveFrame | None:
        """The newest frame (see :meth:`LatestFrameSlot.take`)."""
        return self.slot.take(timeout)

    @property
    def dropped(self) -> int:
        return self.slot.dropped

    @property
    def delivered(self) -> int:
        return self.slot.delivered

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5)
            self._thread = None

    def __enter__(self) -> FrameSource:
        self.open()
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.stop()
        self.release()
