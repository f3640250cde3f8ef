"""The run's clock: seconds since the run started, either the wall clock or a virtual one (``--lockstep``)."""

from __future__ import annotations

import time


class WallClock:
    """Monotonic seconds since :meth:`start` (``time.perf_counter``)."""

    def __init__(self) -> None:
        self._t0 = time.perf_counter()

    def start(self) -> None:
        self._t0 = time.perf_counter()

    def __call__(self) -> float:
        return time.perf_counter() - self._t0

    def sleep(self, seconds: float) -> None:
        if seconds > 0:
            time.sleep(seconds)


class VirtualClock:
    """A clock that only moves when told: the runtime sets it to each frame's source time (lockstep runs)."""

    def __init__(self) -> None:
        self._t = 0.0

    def start(self) -> None:
        self._t = 0.0

    def __call__(self) -> float:
        return self._t

    def advance_to(self, t: float) -> None:
        self._t = max(self._t, float(t))

    def sleep(self, seconds: float) -> None:
        self._t += max(seconds, 0.0)
