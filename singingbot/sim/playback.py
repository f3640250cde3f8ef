"""Play a MotorTrack on a stepped robot that renders: physics, render and encoding overlapped, frame by frame.

:func:`play` takes what it uses: a connected :class:`FrameRobot` (the stepped
:class:`~singingbot.sim.hobbs.SimHobbs`), a :class:`FrameWriter` (an :class:`~singingbot.io.video.Mp4Writer`)
and, optionally, a :class:`TraceRecorder` (a :class:`~singingbot.viz.rerun_log.RerunRecorder`). It opens,
closes and names no file: :mod:`singingbot.sim.song_video` builds those objects for a song and an output path.
"""

import time
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from singingbot.progress import progress
from singingbot.sim.tracking import TrackingReport, tracking_report
from singingbot.tracks import MotorTrack


class FrameRobot(Protocol):
    """A connected robot stepped one frame per command that renders what it does (:class:`SimHobbs`)."""

    def settle(self, cmd: np.ndarray, *, seconds: float = 0.5) -> None:
        """Hold ``cmd`` for ``seconds`` of physics."""

    def send_action(self, cmd: np.ndarray) -> np.ndarray:
        """Command the motors (normalized [0, 1]) and advance one frame."""

    def motor_positions(self) -> np.ndarray:
        """Achieved positions now, (n_motors,) normalized."""

    def torque_saturated(self) -> np.ndarray:
        """(n_motors,) bool: servos at their torque limit now."""

    def begin_render(self) -> Callable[[], np.ndarray]:
        """Copy the scene now; the returned function draws it as (H, W, 3) uint8 while the physics steps on."""


class FrameWriter(Protocol):
    """Takes the video's frames in order (:class:`~singingbot.io.video.Mp4Writer`)."""

    def write(self, rgb: np.ndarray) -> None:
        """Append one (H, W, 3) uint8 frame."""


class TraceRecorder(Protocol):
    """Takes the run's frames and motor tracks (:class:`~singingbot.viz.rerun_log.RerunRecorder`)."""

    def log_frame(self, index: int, t: float, rgb: np.ndarray) -> None:
        """Log frame ``index`` at ``t`` seconds."""

    def log_motors(self, kind: str, track: MotorTrack) -> None:
        """Log a whole MotorTrack as ``kind`` (``"command"`` or ``"achieved"``)."""


class FrameCompanion(Protocol):
    """Renders a frame to put left of the robot's (:class:`~singingbot.avatar3d.side_by_side.AvatarCompanion`)."""

    busy_seconds: float

    def submit(self, i: int) -> Future:
        """Start rendering frame ``i``; ``.result()`` is (H, H, 3) uint8."""


@dataclass
class PlayResult:
    """What a run produced.

    Attributes
    ----------
    achieved : MotorTrack of the achieved (normalized) servo positions, one row per frame
    report : TrackingReport of achieved versus command
    seconds : busy seconds per stage: ``physics``, ``render``, ``encode``, ``log`` (rerun); and wall-clock
        ``total``. Physics and encoding run in worker threads overlapping the render, so the stages can
        add up to more than ``total``.
    n_frames : int
    """

    achieved: MotorTrack
    report: TrackingReport
    seconds: dict[str, float] = field(default_factory=dict)
    n_frames: int = 0

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall-clock second (> 1 is faster than real time)."""
        return self.achieved.duration / self.seconds["total"] if self.seconds.get("total") else float("nan")


def play(
    robot: FrameRobot,
    motors: MotorTrack,
    writer: FrameWriter,
    *,
    recorder: TraceRecorder | None = None,
    companion: FrameCompanion | None = None,
    settle_seconds: float = 0.5,
    quiet: bool = False,
) -> PlayResult:
    """Drive ``robot`` with ``motors``, one frame per row, and hand each rendered frame to ``writer``.

    Parameters
    ----------
    robot : FrameRobot
        Connected, stepping at ``motors.fps``; left connected.
    motors : MotorTrack
        The commands, played as they are (fit them to the song first: :mod:`singingbot.sim.song_video`).
    writer : FrameWriter
        Gets ``motors.n_frames`` frames; left open (its owner closes it).
    recorder : TraceRecorder, optional
        Gets every frame, then the ``"command"`` and ``"achieved"`` tracks; left open.
    companion : FrameCompanion, optional
        Its frame i goes left of the robot's frame i; its busy time is ``seconds["avatar"]``.
    settle_seconds : float
        The head moves to the first command for this long before the first frame.
    quiet : bool
        No progress bar.
    """
    n, fps = motors.n_frames, motors.fps
    achieved = np.empty((n, motors.values.shape[1]))
    saturated = np.zeros((n, motors.values.shape[1]), dtype=bool)
    timing = {"physics": 0.0, "render": 0.0, "encode": 0.0, "log": 0.0}
    t_start = time.perf_counter()
    robot.settle(motors.values[0], seconds=settle_seconds)
    busy = {"physics": 0.0, "encode": 0.0}

    def timed(stage: str, func: Callable[..., object], *args: object) -> object:
        t0 = time.perf_counter()
        out = func(*args)
        busy[stage] += time.perf_counter() - t0
        return out

    # Three-stage pipeline: while this thread rasterises frame i, a worker steps the physics of frame i + 1
    # and another encodes frame i - 1 (MuJoCo and libx264 release the GIL).
    with ThreadPoolExecutor(max_workers=2) as pool:
        physics = pool.submit(timed, "physics", robot.send_action, motors.values[0])
        encoding = None
        for i in progress(range(n), total=n, desc="play", quiet=quiet):
            physics.result()
            achieved[i] = robot.motor_positions()
            saturated[i] = robot.torque_saturated()
            avatar = companion.submit(i) if companion is not None else None
            t0 = time.perf_counter()
            draw = robot.begin_render()
            if i + 1 < n:
                physics = pool.submit(timed, "physics", robot.send_action, motors.values[i + 1])
            frame = draw()
            t1 = time.perf_counter()
            if avatar is not None:
                frame = np.hstack([avatar.result(), frame])
            if encoding is not None:
                encoding.result()
            encoding = pool.submit(timed, "encode", writer.write, frame)
            t2 = time.perf_counter()
            if recorder is not None:
                recorder.log_frame(i, i / fps, frame)
            timing["render"] += t1 - t0
            timing["log"] += time.perf_counter() - t2
        if encoding is not None:
            encoding.result()
    timing["physics"], timing["encode"] = busy["physics"], busy["encode"]
    achieved_track = MotorTrack(achieved, fps, {"source": "SimHobbs achieved positions"}, layout=motors.layout)
    report = tracking_report(motors.values, achieved, saturated, motor_names=motors.layout.motor_names)
    if recorder is not None:
        t0 = time.perf_counter()
        recorder.log_motors("command", motors)
        recorder.log_motors("achieved", achieved_track)
        timing["log"] += time.perf_counter() - t0
    if companion is not None:
        timing["avatar"] = companion.busy_seconds
    timing["total"] = time.perf_counter() - t_start
    return PlayResult(achieved_track, report, timing, n)
