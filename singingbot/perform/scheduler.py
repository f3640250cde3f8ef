"""Send one motor command per frame, scheduled from an audio clock.

Frame ``i`` is due when the clock reaches ``i / fps`` (the track already holds, at frame ``i``, the
command for song time ``i / fps`` plus the robot's measured latency: latency compensation). A frame
whose successor is already due when the sender gets to it is late: it is dropped and counted, never
sent in a burst after the others.
"""

import os
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np

from singingbot.errors import AudioDeviceError
from singingbot.perform.clocks import Clock
from singingbot.robots.safety import SafeRobot

SPIN_S = 0.0005
"""The last half millisecond before a due time is waited for by polling the clock, not by sleeping."""
STALL_S = 3.0
"""An audio clock that does not move for this long (wall-clock seconds) has stalled: the run stops safely."""
KEEPALIVE_S = 0.1
"""While waiting longer than this for a due frame, the last command is re-sent (the watchdog stays quiet)."""


SENDER_PRIORITY = 10
"""SCHED_FIFO priority of the sending thread while a song plays (Linux, where permitted). It sleeps ~98 % of
the time; the priority lets it wake on time on a loaded machine (measured at load ~19 on 2 cores: p99 jitter
19 ms with the normal policy; see README)."""


@contextmanager
def sender_priority(priority: int = SENDER_PRIORITY) -> Iterator[str]:
    """Run the calling thread under SCHED_FIFO ``priority`` inside; yields the policy in force ("SCHED_FIFO"
    or "normal" where not permitted) and restores the previous one after."""
    if not hasattr(os, "sched_setscheduler"):
        yield "normal"
        return
    previous_policy, previous = os.sched_getscheduler(0), os.sched_getparam(0)
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except (OSError, PermissionError):
        yield "normal"
        return
    try:
        yield "SCHED_FIFO"
    finally:
        os.sched_setscheduler(0, previous_policy, previous)


@dataclass
class ScheduleStats:
    """What the send loop did.

    Attributes
    ----------
    n_frames : frames in the track
    sent : frames sent
    dropped : late frames dropped
    lateness_s : (sent,) clock position right after each send minus its due time, seconds
    wall_s : wall-clock seconds from the clock's start to the end of the song
    song_s : the song's length, seconds
    """

    n_frames: int
    sent: int = 0
    dropped: int = 0
    lateness_s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    wall_s: float = 0.0
    song_s: float = 0.0
    policy: str = "normal"

    def jitter_ms(self) -> tuple[float, float, float]:
        """|send time - schedule| in ms: (p50, p99, max); NaNs if nothing was sent."""
        if not len(self.lateness_s):
            return (float("nan"),) * 3
        a = np.abs(self.lateness_s) * 1000
        return float(np.percentile(a, 50)), float(np.percentile(a, 99)), float(a.max())

    def format(self) -> str:
        p50, p99, pmax = self.jitter_ms()
        rel = 100 * (self.wall_s - self.song_s) / self.song_s if self.song_s else float("nan")
        return (
            f"sent {self.sent}/{self.n_frames} frames, dropped {self.dropped} late; "
            f"send jitter p50 {p50:.2f} ms, p99 {p99:.2f} ms, max {pmax:.2f} ms; "
            f"wall {self.wall_s:.2f} s for a {self.song_s:.2f} s song ({rel:+.2f} %); sender {self.policy}"
        )


def wait_until(clock: Clock, due_s: float, safe: SafeRobot, *, sleep: Callable[[float], None] = time.sleep) -> float:
    """Block until ``clock`` reaches ``due_s``; returns the position then. Keeps the robot alive while waiting.

    Raises
    ------
    AudioDeviceError
        The clock did not move for :data:`STALL_S` seconds (audio device gone or hung).
    """
    last_pos, last_move = clock.position_s(), time.monotonic()
    while True:
        pos = clock.position_s()
        remaining = due_s - pos
        if remaining <= 0:
            return pos
        if pos != last_pos:
            last_pos, last_move = pos, time.monotonic()
        elif time.monotonic() - last_move > STALL_S:
            raise AudioDeviceError(f"audio clock stalled at {pos:.2f} s for {STALL_S:g} s (audio device gone?)")
        if safe.idle_s() > KEEPALIVE_S:
            safe.keepalive()
        if remaining > SPIN_S:
            sleep(min(remaining - SPIN_S, KEEPALIVE_S / 2))
        else:
            sleep(0)


def run_schedule(
    values: np.ndarray,
    fps: float,
    clock: Clock,
    safe: SafeRobot,
    *,
    on_start: Callable[[], None] | None = None,
    sleep: Callable[[float], None] = time.sleep,
) -> ScheduleStats:
    """Start ``clock`` and send ``values[i]`` (T, M) through ``safe`` when the clock reaches ``i / fps``.

    Returns after the clock has reached the end of the song (or of the track, if longer).
    """
    n = len(values)
    stats = ScheduleStats(n_frames=n, song_s=clock.duration_s)
    lateness = np.zeros(n)
    with sender_priority() as stats.policy:
        t0 = time.monotonic()
        clock.start()
        if on_start is not None:
            on_start()
        for i in range(n):
            due = i / fps
            wait_until(clock, due, safe, sleep=sleep)
            if i + 1 < n and clock.position_s() >= (i + 1) / fps:
                stats.dropped += 1
                continue
            safe.send_action(values[i])
            lateness[stats.sent] = clock.position_s() - due
            stats.sent += 1
        wait_until(clock, max(clock.duration_s, n / fps), safe, sleep=sleep)
        stats.wall_s = time.monotonic() - t0
    stats.lateness_s = lateness[: stats.sent]
    return stats
