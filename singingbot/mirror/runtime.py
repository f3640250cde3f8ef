"""The mirror loop: newest frame -> MediaPipe -> causal smoothing -> BS2Action -> safety -> robot, per frame.

Timing. One clock (seconds from the start of the run) paces the stream source, the simulated head's
ticks and the audio. The loop always takes the newest frame; frames that arrived while it was busy
are dropped and counted. Latency is measured per processed frame from its arrival (the moment the
source made it available) to the moment the command was handed to the robot (``send_action``
returned). Latency compensation (sending commands earlier by the robot's measured lag) is not
applied: a live source has no future frames to send early.

Lockstep (``--lockstep``, stream only): every frame is processed and the run's clock is a virtual one
set to each frame's source time, so the run is deterministic (same input -> same commands and
recording) whatever the machine's load; latencies are then processing times only.

Safety and stopping. Every command goes through the robot safety layer
(:class:`~singingbot.robots.safety.SafeRobot`: clip to [0, 1], slew limit per command, watchdog). At the
end of the source, on an error (a camera that stops, a stream without a face), on Ctrl-C and on SIGTERM
the head is ramped to rest and the robot disconnected; the error is then re-raised (one line, exit 2,
by the CLI; 130 for Ctrl-C). A failed run leaves no recording.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from singingbot.errors import VideoInputError
from singingbot.mapping.bs2action import BS2Action
from singingbot.mirror.clock import VirtualClock
from singingbot.mirror.latency import LatencySummary, summarize
from singingbot.perform.clocks import Clock, SoftwareClock
from singingbot.perform.run import GIL_SWITCH_S, gil_switch_interval
from singingbot.perform.scheduler import sender_priority
from singingbot.robot_interface.robot import Robot
from singingbot.robots.safety import WATCHDOG_S, SafeRobot
from singingbot.signals import interrupts_ignored, sigterm_as_interrupt
from singingbot.smoothing.causal import CausalSmoother
from singingbot.sources.live.face import FACE, LiveFaceReader
from singingbot.sources.live.frames import FrameSource
from singingbot.tracks import BlendshapeTrack

STALL_S = 2.0
"""A live source that delivers no frame for this long is treated as gone."""


@dataclass
class FrameLog:
    """Per processed frame, in processing order (for the rerun trace and the report)."""

    index: list[int] = field(default_factory=list)
    t: list[float] = field(default_factory=list)
    latency_s: list[float] = field(default_factory=list)
    weights: list[np.ndarray] = field(default_factory=list)
    head_pose: list[np.ndarray] = field(default_factory=list)
    state: list[str] = field(default_factory=list)
    command: list[np.ndarray] = field(default_factory=list)

    def add(self, frame: Any, reading: Any, latency_s: float, command: np.ndarray) -> None:
        """Log one processed frame: its index and time, the face read from it, the latency and the command sent."""
        self.index.append(frame.index)
        self.t.append(frame.t)
        self.latency_s.append(latency_s)
        self.weights.append(reading.weights)
        self.head_pose.append(reading.head_pose)
        self.state.append(reading.state)
        self.command.append(command)


@dataclass
class MirrorResult:
    """What a mirror run did.

    Attributes
    ----------
    policy : str
        Scheduling policy the pipeline ran under (``"normal"`` or ``"SCHED_FIFO"``).
    frames_arrived, frames_processed, frames_dropped : int
        Frames the source delivered, that went through the pipeline, and that were replaced by a newer one.
    source_seconds : float
        Source time covered: last processed frame's time + one frame.
    loop_seconds : float
        Time on the run's clock from its start to the last command of the source (before the ramp to
        rest): wall seconds, or source seconds in a lockstep run.
    latency : LatencySummary
    frames_limited : int
        Commands the safety layer had to clip or rate-limit.
    ramp_frames : int
        Commands of the final ramp to rest (and the rest held before disconnecting).
    watchdog_trips : int
        Times the safety layer's watchdog returned the head toward rest (no command for 0.25 s).
    states : dict
        Processed frames per lost-face state (``face``, ``held``, ``easing``, ``rest``).
    delays_s : dict
        The causal smoother's group delays.
    log : FrameLog
    """

    policy: str
    frames_arrived: int
    frames_processed: int
    frames_dropped: int
    source_seconds: float
    loop_seconds: float
    latency: LatencySummary
    frames_limited: int
    ramp_frames: int
    watchdog_trips: int
    states: dict[str, int]
    delays_s: dict[str, float]
    log: FrameLog

    def format(self) -> str:
        return (
            f"{self.frames_processed} frames processed of {self.frames_arrived} arrived, "
            f"{self.frames_dropped} dropped; {self.loop_seconds:.2f} s wall for {self.source_seconds:.2f} s of source; "
            f"face in {self.states.get(FACE, 0)} frames; {self.frames_limited} commands slew-limited, "
            f"watchdog trips {self.watchdog_trips}; scheduling {self.policy}\n"
            f"{self.latency.format()}"
        )


def map_frame(mapper: BS2Action, weights: np.ndarray, head_pose: np.ndarray, fps: float) -> np.ndarray:
    """BS2Action on one frame (Eq. 4 + neck map + clip, no slew limit: the safety layer does that), shape (32,)."""
    return mapper.unlimited(BlendshapeTrack(weights[None, :], head_pose[None, :], fps))[0]


def _default_extractor() -> Any:
    from singingbot.sources.face_extractor import FaceExtractor, FaceExtractorOptions

    return FaceExtractor(options=FaceExtractorOptions(detection_confidence=False))  # the mirror never uses it


def run_mirror(
    source: FrameSource,
    robot: Robot,
    mapper: BS2Action,
    *,
    clock: Clock | None = None,
    extractor_factory: Callable[[], Any] | None = None,
    time_constants: Mapping[str, float] | None = None,
    on_frame: Callable[[int, float, np.ndarray], None] | None = None,
    realtime_priority: int | None = None,
) -> MirrorResult:
    """Mirror ``source`` onto ``robot`` until the source ends.

    Parameters
    ----------
    source : FrameSource
        Already opened (``open()`` / ``__enter__``); started here. A lockstep source runs on a
        :class:`~singingbot.mirror.clock.VirtualClock` and without the watchdog.
    robot : Robot
        A not yet connected backend (:func:`singingbot.robots.make_robot`); it is driven through the
        safety layer (:class:`~singingbot.robots.safety.SafeRobot`), which ramps it to rest and
        disconnects it at the end, on Ctrl-C and on any error.
    mapper : BS2Action
    clock : Clock, optional
        The playback clock (e.g. the stream's audio, :func:`singingbot.perform.clocks.make_clock`);
        default the software clock. Started and stopped here.
    extractor_factory : callable, optional
        Returns a context manager with ``detect(rgb, timestamp_ms)``; default FaceExtractor.
    time_constants : mapping, optional
        Causal smoothing time constants (s) per group.
    on_frame : callable(index, t, rgb), optional
        Called with each processed frame after its command was sent (e.g. the rerun trace).
    realtime_priority : int, optional
        Run the pipeline under SCHED_FIFO with this priority (Linux, where permitted; otherwise the
        normal policy): the calling thread switches before MediaPipe's graphs are made, so their threads
        inherit it. The simulated head's physics thread (made earlier) keeps the normal policy. Default
        off: on a shared machine it takes the CPU it needs from everything else (the kernel's RT
        throttling still leaves others 5 %).

    Raises
    ------
    VideoInputError, NoFaceError
        The source failed or showed no face; the head was ramped to rest first.
    """
    factory = extractor_factory or _default_extractor
    fps = source.fps
    lockstep = bool(getattr(source, "lockstep", False))
    if lockstep:
        clock = VirtualClock()
    elif clock is None:
        clock = SoftwareClock(np.zeros(0, dtype=np.float32), 1)
    smoother = CausalSmoother(fps, time_constants=time_constants)
    log = FrameLog()
    safe = SafeRobot(robot, fps=fps, watchdog_s=None if lockstep else WATCHDOG_S)
    ramp_frames = 0
    loop_end = 0.0
    policy = "normal"
    failed = True
    with sigterm_as_interrupt(), gil_switch_interval(GIL_SWITCH_S):
        try:
            safe.connect()
            with _priority(realtime_priority) as policy, factory() as extractor:
                reader = LiveFaceReader(extractor, name=source.name)
                reader.warm_up(source.preview())
                clock.start()
                robot.on_song_start()
                source.start(clock.position_s)
                loop_end = _mirror_frames(source, reader, smoother, mapper, safe, clock, log, on_frame)
                reader.finish()
            failed = False
        finally:
            ramp_frames = _stop_and_rest(source, clock, robot, safe, failed=failed)
    if safe.watchdog_error is not None:
        raise safe.watchdog_error
    return _result(source, safe, smoother, log, policy=policy, loop_end=loop_end, ramp_frames=ramp_frames)


def _mirror_frames(
    source: FrameSource,
    reader: LiveFaceReader,
    smoother: CausalSmoother,
    mapper: BS2Action,
    safe: SafeRobot,
    clock: Clock,
    log: FrameLog,
    on_frame: Callable[[int, float, np.ndarray], None] | None,
) -> float:
    """Send one command per newest frame until the source closes; returns the clock at the last command (s)."""
    fps = source.fps
    loop_end = 0.0
    prev_t: float | None = None
    while True:
        frame = source.take(timeout=STALL_S)
        if frame is None:
            if source.slot.closed:
                return loop_end
            raise VideoInputError(f"{source.name}: no frame for {STALL_S:g} s (disconnected?)")
        if isinstance(clock, VirtualClock):
            clock.advance_to(frame.t)
        reading = reader.read(frame)
        dt = None if prev_t is None else max(frame.t - prev_t, 1e-3)
        prev_t = frame.t
        weights, pose = smoother.step(reading.weights, reading.head_pose, dt_s=dt)
        sent = safe.send_action(map_frame(mapper, weights, pose, fps))
        latency = time.perf_counter() - frame.arrival
        loop_end = clock.position_s()
        log.add(frame, reading, latency, sent)
        if on_frame is not None:
            on_frame(frame.index, frame.t, frame.rgb)


def _stop_and_rest(source: FrameSource, clock: Clock, robot: Robot, safe: SafeRobot, *, failed: bool) -> int:
    """Stop the source and the clock, ramp the head to rest and release it; returns the ramp's commands.

    After a failed run the robot keeps no recording, and a device that fails while ramping is released anyway.
    """
    with interrupts_ignored():
        source.stop()
        clock.stop()
        if failed:  # an incomplete run leaves no recording behind (an older one stays as it was)
            robot.keep_outputs = False
        before = safe.counts.sent
        try:
            safe.close()
        except Exception:
            if not failed:
                raise
            safe.close(ramp=False)  # the device may be what failed: still release it
        return safe.counts.sent - before


def _result(
    source: FrameSource,
    safe: SafeRobot,
    smoother: CausalSmoother,
    log: FrameLog,
    *,
    policy: str,
    loop_end: float,
    ramp_frames: int,
) -> MirrorResult:
    states: dict[str, int] = {}
    for s in log.state:
        states[s] = states.get(s, 0) + 1
    return MirrorResult(
        policy=policy,
        frames_arrived=source.delivered,
        frames_processed=len(log.t),
        frames_dropped=source.dropped,
        source_seconds=(log.t[-1] + 1.0 / source.fps) if log.t else 0.0,
        loop_seconds=loop_end,
        latency=summarize(np.array(log.latency_s)),
        frames_limited=safe.counts.slew_limited,
        ramp_frames=ramp_frames,
        watchdog_trips=safe.counts.watchdog_trips,
        states=states,
        delays_s=smoother.delays_s,
        log=log,
    )


@contextmanager
def _priority(priority: int | None) -> Iterator[str]:
    if priority is None:
        yield "normal"
        return
    with sender_priority(priority) as policy:
        yield policy
