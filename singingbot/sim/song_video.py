"""A song's robot video: build what :func:`~singingbot.sim.playback.play` takes (the stepped sim, the mp4 writer
with the song as audio, the optional rerun recording) and play a motor track fitted to the song into them.
"""

import contextlib
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

from singingbot.io.audio import audio_info
from singingbot.io.video import Mp4Writer
from singingbot.motor_layout import MotorLayout
from singingbot.sim.hobbs import SimHobbs
from singingbot.sim.playback import PlayResult, play
from singingbot.sim.song_fit import fit_to_song
from singingbot.tracks import MotorTrack

if TYPE_CHECKING:
    from singingbot.viz.rerun_log import RerunRecorder


def fitted_to_song(
    song: str | Path, motors: MotorTrack, *, fps: float | None = None, quiet: bool = False
) -> MotorTrack:
    """``motors`` resampled to ``fps`` (if given and different) and fitted to the song's length.

    A track shorter than the song eases to rest and holds it to the song's end
    (:func:`~singingbot.sim.song_fit.fit_to_song`); the line saying so goes to stderr unless ``quiet``.
    Reading the song's length also fails early on a missing or broken song.
    """
    song_seconds = audio_info(song).duration
    if fps is not None and abs(fps - motors.fps) > 1e-9:
        motors = motors.resampled(fps)
    motors, note = fit_to_song(motors, song_seconds)
    if note is not None and not quiet:
        print(note, file=sys.stderr)
    return motors


def sim_robot(*, size: int = 256, fps: float = 30.0, seed: int = 0, layout: MotorLayout | None = None) -> SimHobbs:
    """The stepped, rendering sim head (not yet connected): ``size`` px square frames at ``fps``, for the motor
    layout ``layout`` (default: the default robot YAML's)."""
    return SimHobbs(size=size, fps=fps, seed=seed, layout=layout)


def open_video(
    out_mp4: str | Path, *, song: str | Path, fps: float, size: int, side_by_side: bool = False
) -> Mp4Writer:
    """The H.264 writer of ``size`` px frames (2 x ``size`` wide ``side_by_side``) with ``song`` as its audio."""
    width = 2 * size if side_by_side else size
    return Mp4Writer(out_mp4, fps, width, size, audio=song)


@contextlib.contextmanager
def open_trace(rrd: str | Path | None, *, spawn: bool = False) -> Iterator["RerunRecorder | None"]:
    """A rerun recording to ``rrd`` (and/or a spawned viewer), or None without either.

    Closed when the block ends; on an error it is aborted, so no partial ``.rrd`` is left.
    """
    if rrd is None and not spawn:
        yield None
        return
    from singingbot.viz.rerun_log import RerunRecorder

    recorder = RerunRecorder(rrd, spawn=spawn)
    try:
        yield recorder
    except BaseException:
        recorder.abort()
        raise
    recorder.close()


def play_song(
    song: str | Path,
    motors: MotorTrack,
    out_mp4: str | Path,
    *,
    size: int = 256,
    seed: int = 0,
    quiet: bool = False,
    robot: SimHobbs | None = None,
) -> PlayResult:
    """Play ``motors`` (fitted to the song) on the sim head into ``out_mp4`` with ``song`` as its audio.

    ``robot``: a connected head made by :func:`sim_robot` with this ``size``, ``seed``, the track's fps and
    layout, to play on instead of a new one (model compile, renderer and rest settle skipped): it is
    :meth:`~SimHobbs.reset` first, so the frames are those of a new head, and left connected.
    ``seconds["total"]`` is the whole run's wall clock: model loading and the encoder's flush included.
    """
    t_start = time.perf_counter()
    motors = fitted_to_song(song, motors, quiet=quiet)
    if robot is None:
        with sim_robot(size=size, fps=motors.fps, seed=seed, layout=motors.layout) as robot:
            result = _play_into(robot, song, motors, out_mp4, size=size, quiet=quiet)
    else:
        wanted = (size, float(motors.fps), seed, motors.layout)
        if not robot.is_connected or (robot.size, robot.fps, robot.seed, robot.layout) != wanted:
            raise ValueError("play_song: the robot given is not connected or not for this size, fps, seed and layout")
        robot.reset()
        result = _play_into(robot, song, motors, out_mp4, size=size, quiet=quiet)
    result.seconds["total"] = time.perf_counter() - t_start
    return result


def _play_into(
    robot: SimHobbs, song: str | Path, motors: MotorTrack, out_mp4: str | Path, *, size: int, quiet: bool
) -> PlayResult:
    with open_video(out_mp4, song=song, fps=motors.fps, size=size) as writer:
        return play(robot, motors, writer, quiet=quiet)
