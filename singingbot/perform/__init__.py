"""Live performance: the song plays and the head moves in time with it (``singingbot perform``).

- ``clocks.py``: audio playback clocks (PortAudio, software, WAV file).
- ``scheduler.py``: one command per frame from the clock; late frames dropped and counted.
- ``run.py``: :func:`perform` (connect behind the safety layer, ramp in, schedule, ramp to rest).
- ``cli.py``: the command line.
"""

from singingbot.perform.clocks import Clock, PortAudioClock, SoftwareClock, WavOutClock, make_clock
from singingbot.perform.run import PerformResult, perform
from singingbot.perform.scheduler import ScheduleStats, run_schedule

__all__ = [
    "Clock",
    "PerformResult",
    "PortAudioClock",
    "ScheduleStats",
    "SoftwareClock",
    "WavOutClock",
    "make_clock",
    "perform",
    "run_schedule",
]
