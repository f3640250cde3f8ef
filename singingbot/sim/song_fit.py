"""Fit a motor track to its song, so the robot video covers the whole song (not 3 s of video with 9 s of audio).

A track shorter than the song by more than one frame is extended: from its last command the head eases
to the rest pose (a half-cosine over :data:`EASE_SECONDS`, slew-limited) and holds rest to the song's end.
A longer track is kept whole (the video ends in silence). Either way one line says so.
"""

import numpy as np

from singingbot.mapping.slew import safe_commands
from singingbot.motor_layout import MotorLayout
from singingbot.tracks import MotorTrack

EASE_SECONDS = 0.5


def fit_to_song(
    motors: MotorTrack, song_seconds: float, *, robot: MotorLayout | None = None
) -> tuple[MotorTrack, str | None]:
    """The track to play with a song of ``song_seconds`` seconds, and the line that says what changed.

    Parameters
    ----------
    motors : MotorTrack
        Commands in [0, 1] at ``motors.fps``.
    song_seconds : float
        Length of the song's audio in seconds.
    robot : MotorLayout, optional
        Rest pose and slew limits (default: the track's layout).

    Returns
    -------
    (MotorTrack, str or None)
        ``round(song_seconds * fps)`` frames when the track was shorter by more than one frame (its own
        frames first, unchanged), else ``motors`` itself; the note is None when nothing is worth saying.
    """
    fps = motors.fps
    n, n_song = motors.n_frames, int(round(song_seconds * fps))
    if n_song - n > 1:
        robot = robot or motors.layout
        tail = _ease_to_rest(motors.values[-1], robot, n_song - n, fps)
        meta = dict(motors.metadata, extended_to_song_frames=n_song - n)
        note = (
            f"play: the motor track ({n / fps:.2f} s) is shorter than the song ({song_seconds:.2f} s); "
            f"the video goes on {(n_song - n) / fps:.2f} s more, the head easing to rest in {EASE_SECONDS:g} s and "
            "holding it"
        )
        return MotorTrack(np.concatenate([motors.values, tail]), fps, meta, layout=motors.layout), note
    if n - n_song > 1:
        return motors, (
            f"play: the motor track ({n / fps:.2f} s) is longer than the song ({song_seconds:.2f} s); "
            f"the video keeps all of it, its last {(n - n_song) / fps:.2f} s without sound"
        )
    return motors, None


def _ease_to_rest(last: np.ndarray, robot: MotorLayout, n_frames: int, fps: float) -> np.ndarray:
    """(n_frames, M) commands from ``last`` to rest: half-cosine over EASE_SECONDS, then rest, slew-limited."""
    ease = max(1, int(round(EASE_SECONDS * fps)))
    k = np.arange(1, n_frames + 1)
    weight = 0.5 - 0.5 * np.cos(np.pi * np.minimum(k / ease, 1.0))  # 0 -> 1 over the ease
    target = last[None] + weight[:, None] * (robot.rest - last)[None]
    return safe_commands(target, fps, robot.max_slew_per_s, last)
