"""The virtual clock of a lockstep run: it moves only when the runtime sets it to a frame's source time.

Real-time runs use the perform audio clocks (:mod:`singingbot.perform.clocks`): the stream's audio
playback position, or the software clock when there is no audio to play.
"""

from __future__ import annotations

import numpy as np

from singingbot.perform.clocks import Clock


class VirtualClock(Clock):
    """A :class:`~singingbot.perform.clocks.Clock` that plays nothing and stands still until told."""

    def __init__(self) -> None:
        super().__init__(np.zeros(0, dtype=np.float32), 1)
        self._t = 0.0

    def start(self) -> None:
        self._t = 0.0

    def position_s(self) -> float:
        return self._t

    def advance_to(self, t: float) -> None:
        """Move to ``t`` seconds (never backwards)."""
        self._t = max(self._t, float(t))

    def stop(self) -> None:
        pass
