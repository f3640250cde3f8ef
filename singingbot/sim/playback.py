"""Play a MotorTrack on the simulated Hobbs: physics, off-screen render, H.264 mp4 with the song as audio."""

import sys
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from singingbot.io.audio import audio_info
from singingbot.io.video import Mp4Writer
from singingbot.progress import progress
from singingbot.robots import SimHeadConfig, make_robot
from singingbot.sim.hobbs import SimHobbs
from singingbot.sim.song_fit import fit_to_song
from singingbot.sim.tracking import TrackingReport, tracking_report
from singingbot.tracks import BlendshapeTrack, MotorTrack, write_motor_csv

if TYPE_CHECKING:
    from singingbot.avatar3d.side_by_side import AvatarCompanion
    from singingbot.viz.rerun_log import RerunRecorder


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
    song: str | Path,
    motors: MotorTrack,
    out_mp4: str | Path,
    *,
    size: int = 256,
    fps: float | None = None,
    motors_out: str | Path | None = None,
    achieved_out: str | Path | None = None,
    rrd: str | Path | None = None,
    spawn: bool = False,
    blendshapes: BlendshapeTrack | None = None,
    seed: int = 0,
    quiet: bool = False,
    settle_seconds: float = 0.5,
    companion: "AvatarCompanion | None" = None,
    robot: SimHobbs | None = None,
) -> PlayResult:
    """Drive the simulated head with ``motors`` and write ``out_mp4`` with ``song`` muxed as audio.

    Parameters
    ----------
    song : path of the song (any format :mod:`singingbot.io.audio` reads)
    motors : the command track; resampled to ``fps`` if that is given and differs; if it is shorter than the
        song, the head eases to rest and holds it to the song's end (:func:`~singingbot.sim.song_fit.fit_to_song`)
    out_mp4 : output video (H.264, yuv420p, ``size`` x ``size``, AAC audio)
    size : frame size in pixels (even)
    fps : output frame rate; default the track's
    motors_out, achieved_out : optional CSVs of the commanded and the achieved MotorTrack
    rrd : optional rerun recording (commands, achieved positions, frames, audio, blendshapes)
    spawn : also open the rerun viewer (needs a display)
    blendshapes : the BlendshapeTrack that produced ``motors``, logged to the rerun recording
    seed : SimHobbs seed
    quiet : no progress bar
    settle_seconds : the head moves to the first command for this long before recording starts
    companion : an :class:`~singingbot.avatar3d.side_by_side.AvatarCompanion`: its avatar frame goes left of
        the robot's (the video is 2 x ``size`` wide) and its busy time is ``seconds["avatar"]``
    robot : the stepped sim to drive, not yet connected (default: ``make_robot("sim", SimHeadConfig(size=size,
        fps=fps, seed=seed, realtime=False))``); it must render (``play`` writes what it sees)
    """
    song_seconds = audio_info(song).duration  # also fails early on a missing or broken song
    if fps is not None and abs(fps - motors.fps) > 1e-9:
        motors = motors.resampled(fps)
    motors, note = fit_to_song(motors, song_seconds)
    if note is not None and not quiet:
        print(note, file=sys.stderr)
    recorder = None
    if rrd is not None or spawn:
        from singingbot.viz.rerun_log import RerunRecorder

        recorder = RerunRecorder(rrd, spawn=spawn)
    try:
        return _play(
            song,
            motors,
            out_mp4,
            size,
            motors_out,
            achieved_out,
            recorder,
            blendshapes,
            seed,
            quiet,
            settle_seconds,
            companion,
            robot,
        )
    except BaseException:
        if recorder is not None:
            recorder.abort()  # no partial .rrd
        raise


def _play(
    song: str | Path,
    motors: MotorTrack,
    out_mp4: str | Path,
    size: int,
    motors_out: str | Path | None,
    achieved_out: str | Path | None,
    recorder: "RerunRecorder | None",
    blendshapes: BlendshapeTrack | None,
    seed: int,
    quiet: bool,
    settle_seconds: float,
    companion: "AvatarCompanion | None" = None,
    robot: SimHobbs | None = None,
) -> PlayResult:
    fps = motors.fps
    n = motors.n_frames
    achieved = np.empty((n, motors.values.shape[1]))
    saturated = np.zeros((n, motors.values.shape[1]), dtype=bool)
    timing = {"physics": 0.0, "render": 0.0, "encode": 0.0, "log": 0.0}
    t_start = time.perf_counter()
    if robot is None:
        robot = make_robot("sim", SimHeadConfig(size=size, fps=fps, seed=seed, realtime=False))
    with robot as sim, ThreadPoolExecutor(max_workers=2) as pool:
        sim.settle(motors.values[0], seconds=settle_seconds)
        width = 2 * size if companion is not None else size
        with Mp4Writer(out_mp4, fps, width, size, audio=song) as writer:
            # Three-stage pipeline: while the GL thread rasterises frame i, a worker steps the physics of
            # frame i + 1 and another encodes frame i - 1 (MuJoCo and libx264 release the GIL).
            busy = {"physics": 0.0, "encode": 0.0}

            def timed(stage: str, func: Callable[..., object], *args: object) -> object:
                t0 = time.perf_counter()
                out = func(*args)
                busy[stage] += time.perf_counter() - t0
                return out

            physics = pool.submit(timed, "physics", sim.send_action, motors.values[0])
            encoding = None
            for i in progress(range(n), total=n, desc="play", quiet=quiet):
                physics.result()
                achieved[i] = sim.motor_positions()
                saturated[i] = sim.torque_saturated()
                avatar = companion.submit(i) if companion is not None else None
                t0 = time.perf_counter()
                sim.renderer.update_scene(sim.data)
                if i + 1 < n:
                    physics = pool.submit(timed, "physics", sim.send_action, motors.values[i + 1])
                frame = sim.renderer.draw()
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
            t_close = time.perf_counter()
        timing["physics"], timing["encode"] = busy["physics"], busy["encode"]
        timing["encode"] += time.perf_counter() - t_close  # flushing the encoder and muxing the audio
    achieved_track = MotorTrack(achieved, fps, {"source": "SimHobbs achieved positions"}, layout=motors.layout)
    report = tracking_report(motors.values, achieved, saturated, motor_names=motors.layout.motor_names)
    if recorder is not None:
        t0 = time.perf_counter()
        recorder.log_motors("command", motors)
        recorder.log_motors("achieved", achieved_track)
        if blendshapes is not None:
            recorder.log_blendshapes(blendshapes)
        recorder.log_audio(song, fps)
        recorder.close()
        timing["log"] += time.perf_counter() - t0
    if motors_out is not None:
        write_motor_csv(motors, motors_out)
    if achieved_out is not None:
        write_motor_csv(achieved_track, achieved_out)
    if companion is not None:
        timing["avatar"] = companion.busy_seconds
    timing["total"] = time.perf_counter() - t_start
    return PlayResult(achieved_track, report, timing, n)
