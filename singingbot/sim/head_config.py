"""``SimHeadConfig``: the settings of the simulated head (``--robot sim``)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from singingbot.robot_interface.config import RobotConfig


@dataclass(kw_only=True)
class SimHeadConfig(RobotConfig):
    """The MuJoCo head's settings (plus :class:`RobotConfig`'s ``layout_file`` and ``fps``).

    Attributes
    ----------
    size : rendered frame size in pixels (square, even)
    seed : seed of the servo read-out noise
    realtime : step physics in real time in a child process (``perform``, ``mirror``), else one frame per
        ``send_action`` in the caller's process (``play``, ``calibrate``, ``latency``, ``dataset``)
    viewer : open MuJoCo's passive viewer window (needs a display, e.g. Xvfb)
    record : write what the audience saw to this mp4 (rendered from the achieved-state log)
    record_audio : the song muxed into ``record``
    achieved_out : write the achieved positions as a MotorTrack CSV (one row per frame)
    physics_nice : nice value of the real-time physics process. -10 (default) puts it ahead of everything,
        where permitted (root), so it keeps real time on a busy machine while ``perform``'s light sender waits;
        ``mirror`` uses 0, so the sim's stepping (~0.7 of a core) does not pre-empt the MediaPipe pipeline whose
        latency it measures (p99 38 vs 56 ms on the 2-core machine)
    physics_realtime_priority : SCHED_FIFO priority of the real-time physics process while it steps the live
        run (Linux, where permitted; else the nice value alone), or None. 5 (default) is below ``perform``'s
        sender (10), which only wakes to send: a nice value still loses frame slots to other processes on a
        loaded machine (39-81 of 274 at load 9), SCHED_FIFO none (docs/performance.md). The recording is
        rendered afterwards at the normal policy. ``mirror`` uses None (see ``physics_nice``)
    """

    size: int = 256
    seed: int = 0
    realtime: bool = True
    viewer: bool = False
    record: Path | None = None
    record_audio: Path | None = None
    achieved_out: Path | None = None
    physics_nice: int = -10
    physics_realtime_priority: int | None = 5
