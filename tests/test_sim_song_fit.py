"""A motor track shorter than its song: the head eases to rest and the video covers the song, said in one line."""

import os

import numpy as np
import pytest

from singingbot.motor_layout import default_layout, load_motor_layout
from singingbot.sim.song_fit import EASE_SECONDS, fit_to_song
from singingbot.tracks import MotorTrack

FPS = 30.0


def open_jaw(seconds: float) -> MotorTrack:
    robot = load_motor_layout()
    values = np.repeat(robot.rest[None], int(round(seconds * FPS)), axis=0)
    values[:, default_layout().motor_index["jaw_open"]] = np.linspace(
        robot.rest[default_layout().motor_index["jaw_open"]], 0.8, len(values)
    )
    values[:, default_layout().motor_index["neck_yaw"]] = 0.05  # far from rest: the ease is slew-limited
    return MotorTrack(values, FPS)


def test_short_track_eases_to_rest_and_holds_it_to_the_song_end():
    robot = load_motor_layout()
    motors = open_jaw(3.0)
    fitted, note = fit_to_song(motors, 9.15)
    assert note == (
        "play: the motor track (3.00 s) is shorter than the song (9.15 s); the video goes on 6.13 s more, "
        "the head easing to rest in 0.5 s and holding it"
    )
    assert fitted.n_frames == round(9.15 * FPS) == 274 and fitted.metadata["extended_to_song_frames"] == 184
    np.testing.assert_array_equal(fitted.values[:90], motors.values)  # its own frames first, unchanged
    steps = np.abs(np.diff(fitted.values, axis=0))
    assert np.all(steps <= robot.max_slew_per_s / FPS + 1e-12)  # never faster than the servos may move
    assert fitted.values.min() >= 0 and fitted.values.max() <= 1
    ease = int(EASE_SECONDS * FPS)
    jaw = fitted.motor("jaw_open")
    assert jaw[90 + ease - 1] == pytest.approx(
        robot.rest[default_layout().motor_index["jaw_open"]], abs=1e-9
    )  # jaw: within 0.5 s
    np.testing.assert_allclose(fitted.values[-30:], np.repeat(robot.rest[None], 30, axis=0), atol=1e-9)
    assert np.all(np.diff(jaw[89:]) <= 1e-12)  # a monotone move down to rest, no overshoot


def test_equal_and_longer_tracks_are_kept():
    motors = open_jaw(3.0)
    same, note = fit_to_song(motors, 3.02)
    assert same is motors and note is None
    longer, note = fit_to_song(motors, 2.0)
    assert longer is motors
    assert note == (
        "play: the motor track (3.00 s) is longer than the song (2.00 s); the video keeps all of it, "
        "its last 1.00 s without sound"
    )


def test_play_of_a_short_track_covers_the_song(tmp_path, capsys):
    pytest.importorskip("mujoco")
    os.environ.setdefault("MUJOCO_GL", "egl")
    from singingbot.io.audio import write_wav
    from singingbot.io.video import video_info
    from singingbot.sim.__main__ import main
    from singingbot.tracks import read_motor_csv, write_motor_csv

    sr = 16000
    t = np.arange(int(2.0 * sr)) / sr
    write_wav(tmp_path / "song.wav", (0.3 * np.sin(2 * np.pi * 330 * t)).astype(np.float32), sr)
    write_motor_csv(open_jaw(0.5), tmp_path / "m.csv")
    argv = ["play", str(tmp_path / "song.wav"), "--motors", str(tmp_path / "m.csv"), "-o", str(tmp_path / "r.mp4"),
            "--size", "32", "--motors-out", str(tmp_path / "cmd.csv")]  # fmt: skip
    assert main(argv) == 0
    err = capsys.readouterr().err.splitlines()
    assert err[0] == (
        "play: the motor track (0.50 s) is shorter than the song (2.00 s); the video goes on 1.50 s more, "
        "the head easing to rest in 0.5 s and holding it"
    )
    info = video_info(tmp_path / "r.mp4")
    assert info.n_frames == 60 and info.has_audio  # 2.0 s of video for 2.0 s of song
    assert read_motor_csv(tmp_path / "cmd.csv").n_frames == 60
