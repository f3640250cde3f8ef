"""``perform()``: play a song and stream its motor track to a robot, locked to the audio, stopping safely.

Order of events: the audio clock is made first (a missing device fails before anything moves); the
robot connects behind the safety layer and ramps from where it is (or rest) to the first frame
within the slew limit; the clock starts and :func:`~singingbot.perform.scheduler.run_schedule`
sends one frame per 1/fps of audio; then the robot ramps to rest and disconnects. Ctrl-C, SIGTERM
and any exception take the same way out (ramp to rest, disconnect) before the error propagates.
"""

import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

from singingbot.io.audio import audio_info, load_audio
from singingbot.perform.clocks import Clock, make_clock
from singingbot.perform.scheduler import ScheduleStats, run_schedule
from singingbot.robot_interface.robot import Robot
from singingbot.robots.safety import WATCHDOG_S, SafeRobot, SafetyCounts
from singingbot.signals import interrupts_ignored, sigterm_as_interrupt
from singingbot.tracks import MotorTrack


@dataclass
class PerformResult:
    """A finished performance: schedule statistics, what the safety layer did, ramp-in length."""

    schedule: ScheduleStats
    safety: SafetyCounts
    ramp_in_frames: int
    clock: Clock

    def format(self) -> str:
        c = self.safety
        return (
            f"{self.schedule.format()}; ramp-in {self.ramp_in_frames} frames; safety: {c.slew_limited} frames "
            f"slew-limited, {c.range_clipped} clipped to [0, 1], watchdog trips {c.watchdog_trips}"
        )


GIL_SWITCH_S = 0.0005
"""While performing, a thread holding the GIL (sim physics, rendering) hands it over after 0.5 ms instead
of Python's default 5 ms, so the sender wakes on time (measured: p50 send jitter 5.5 ms -> see README)."""


@contextmanager
def gil_switch_interval(seconds: float) -> Iterator[None]:
    """Within the block, a thread holding the GIL hands it over after ``seconds`` (Python's default: 0.005)."""
    previous = sys.getswitchinterval()
    sys.setswitchinterval(seconds)
    try:
        yield
    finally:
        sys.setswitchinterval(previous)


def perform(
    song: str | Path,
    motors: MotorTrack,
    robot: Robot,
    *,
    audio_out: str = "device",
    audio_device: int | str | None = None,
    dry_run: bool = False,
    watchdog_s: float | None = WATCHDOG_S,
    out: TextIO | None = None,
    on_start: Callable[[], None] | None = None,
) -> PerformResult:
    """Perform ``motors`` (one row per 1/fps s of ``song``) on ``robot`` in time with the song.

    Parameters
    ----------
    song : the audio file
    motors : the command track (values in [0, 1]; the safety layer limits slew again at the wire)
    robot : a not yet connected backend (``singingbot.robots.make_robot``)
    audio_out : ``device`` (PortAudio), ``none`` (monotonic clock) or a ``.wav`` path (see ``clocks``)
    audio_device : PortAudio output device (index or name), with ``audio_out="device"``
    dry_run : print the commands to ``out`` instead of sending them (the robot is not connected)
    watchdog_s : return the head to rest when no command went out for this long (None: off)
    out : where ``dry_run`` prints (default stdout)
    on_start : called when the song starts (after the ramp-in)
    """
    info = audio_info(song)
    samples = load_audio(song, sample_rate=info.sample_rate)
    clock = make_clock(audio_out, samples, info.sample_rate, device=audio_device)
    safe = SafeRobot(robot, fps=motors.fps, watchdog_s=watchdog_s, dry_run=dry_run, out=out)
    with sigterm_as_interrupt(), gil_switch_interval(GIL_SWITCH_S):
        try:
            safe.connect()
            ramp_in = safe.ramp_to(motors.values[0])
            hooks = [h for h in (robot.on_song_start, on_start) if h is not None]
            stats = run_schedule(motors.values, motors.fps, clock, safe, on_start=lambda: [h() for h in hooks])
        except BaseException:
            robot.keep_outputs = False  # a failed or interrupted performance writes no recording / achieved CSV
            with interrupts_ignored():
                clock.stop()
                try:
                    safe.close()
                except Exception:  # the port may be the thing that failed: still release it
                    safe.close(ramp=False)
            raise
        with interrupts_ignored():
            clock.stop()
            safe.close()
    if safe.watchdog_error is not None:
        raise safe.watchdog_error
    return PerformResult(stats, safe.counts, ramp_in, clock)
