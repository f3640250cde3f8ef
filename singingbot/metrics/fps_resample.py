"""Streamed frame-rate conversion to 25 fps, as ``ffmpeg -r 25`` does it (the standard LSE input).

Source frame i (time ``t_i`` s) is assigned output slot ``round(t_i * fps)``; output frame n is the last
source frame whose slot is <= n (frames sharing a slot: the later one wins, as ffmpeg's ``fps`` filter
drops the earlier; empty slots repeat the previous frame). The last source frame fills its own slot.
"""

from collections.abc import Iterator
from typing import Generic, TypeVar

import numpy as np

T = TypeVar("T")


class FrameRateConverter(Generic[T]):
    """Feed ``(time_s, item)`` in time order with :meth:`push`; get 25 fps items in order.

    Parameters
    ----------
    fps : float
        Output frame rate.
    """

    def __init__(self, fps: float = 25.0):
        self.fps = float(fps)
        self._held: T | None = None
        self._held_slot = 0
        self._next = 0  # next output index to emit
        self._have = False
        self.n_out = 0

    def _slot(self, t: float) -> int:
        return int(np.floor(t * self.fps + 0.5))

    def push(self, t: float, item: T) -> Iterator[T]:
        """Add one source frame; yield the output frames that are now decided."""
        slot = self._slot(t)
        if self._have:  # the held frame fills slots max(next, its slot) .. slot - 1
            self._next = max(self._next, self._held_slot)
            while self._next < slot:
                self.n_out += 1
                self._next += 1
                yield self._held
        self._held, self._held_slot, self._have = item, slot, True

    def flush(self) -> Iterator[T]:
        """Yield the frames still held at the end of the stream."""
        if self._have:
            self._next = max(self._next, self._held_slot)
            while self._next <= self._held_slot:
                self.n_out += 1
                yield self._held
                self._next += 1
            self._have = False
