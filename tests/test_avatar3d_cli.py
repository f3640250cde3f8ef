"""``singingbot avatar --renderer ict``: end to end on a short track, and every bad input as one line, exit 2."""

import os

import numpy as np
import pytest
import soundfile as sf

os.environ.setdefault("MUJOCO_GL", "egl")

from singingbot.cli import main as cli_main  # noqa: E402
from singingbot.errors import MissingResourceError  # noqa: E402
from singingbot.tracks import BlendshapeTrack, write_blendshape_csv  # noqa: E402
from singingbot.vocabulary import ARKIT_INDEX  # noqa: E402


@pytest.fixture(scope="module")
def face_path():
    from singingbot.avatar3d.face_model import locate_face_model

    try:
        return locate_face_model()
    except MissingResourceError as exc:
        pytest.skip(str(exc))


@pytest.fixture
def inputs(tmp_path):
    song = tmp_path / "song.wav"
    t = np.arange(int(0.5 * 44100)) / 44100
    sf.write(str(song), 0.3 * np.sin(2 * np.pi * 220 * t), 44100)
    w = np.zeros((15, 52))
    w[:, ARKIT_INDEX["jawOpen"]] = np.linspace(0, 1, 15)
    track = tmp_path / "track.csv"
    write_blendshape_csv(BlendshapeTrack(w, np.zeros((15, 3)), 30.0), track)
    return song, track


def one_error_line(capsys):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def test_track_to_video_with_song(face_path, inputs, tmp_path, capsys):
    from singingbot.io.video import iter_frames, video_info

    song, track = inputs
    out = tmp_path / "sub" / "avatar.mp4"
    code = cli_main(["avatar", str(song), "--renderer", "ict", "--track", str(track), "--size", "64", "-o", str(out)])
    assert code == 0
    captured = capsys.readouterr()
    assert captured.out.strip() == str(out)
    assert (
        "avatar: 15 frames (0.50 s at 30 fps, 64 px, identity 0, msaa 0) in " in captured.err
        and "x real time" in captured.err
    )
    info = video_info(out)
    assert (info.n_frames, info.width, info.height, info.has_audio) == (15, 64, 64, True)
    frames = [f for _, f in iter_frames(out)]
    mouth = [f[38:52, 24:40].astype(float).mean() for f in (frames[0], frames[-1])]
    assert abs(mouth[1] - mouth[0]) > 5  # the jaw opened over the clip
    assert [p.name for p in out.parent.iterdir()] == ["avatar.mp4"]  # no partial file left


def test_missing_face_model(inputs, tmp_path, capsys):
    song, track = inputs
    args = ["avatar", str(song), "--renderer", "ict", "--track", str(track), "-o", str(tmp_path / "a.mp4")]
    assert cli_main([*args, "--face-model", str(tmp_path / "none.npz")]) == 2
    line = one_error_line(capsys)
    assert line.startswith(f"singingbot avatar: error: {tmp_path / 'none.npz'}: face model not found (--face-model); ")
    assert "https://github.com/ICT-VGL/ICT-FaceKit" in line
    assert not (tmp_path / "a.mp4").exists()


def test_corrupt_face_model(inputs, tmp_path, capsys):
    song, track = inputs
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"\x00" * 100)
    args = ["avatar", str(song), "--renderer", "ict", "--track", str(track), "-o", str(tmp_path / "a.mp4")]
    assert cli_main([*args, "--face-model", str(bad)]) == 2
    assert (
        one_error_line(capsys)
        == f"singingbot avatar: error: {bad}: not an npz face model (not a zip archive; truncated or another format?)"
    )


def test_track_with_nan(inputs, tmp_path, capsys):
    song, track = inputs
    lines = track.read_text().splitlines()
    cells = lines[3].split(",")
    cells[1 + ARKIT_INDEX["jawOpen"]] = "nan"
    lines[3] = ",".join(cells)
    track.write_text("\n".join(lines) + "\n")
    assert (
        cli_main(["avatar", str(song), "--renderer", "ict", "--track", str(track), "-o", str(tmp_path / "a.mp4")]) == 2
    )
    assert one_error_line(capsys) == (
        f"singingbot avatar: error: {track}: row 4, column 'jawOpen': value is nan, expected a finite number"
    )


@pytest.mark.parametrize("identity", ["-1", "1000"])
def test_identity_out_of_range(inputs, tmp_path, capsys, identity):
    song, track = inputs
    args = ["avatar", str(song), "--renderer", "ict", "--track", str(track), "-o", str(tmp_path / "a.mp4")]
    assert cli_main([*args, "--identity", identity]) == 2
    assert one_error_line(capsys) == (
        f"singingbot avatar: error: --identity: expected an integer in 0..999 (0 = ICT's generic face), got {identity}"
    )


def test_msaa_must_be_a_sample_count(inputs, tmp_path, capsys):
    song, track = inputs
    args = ["avatar", str(song), "--renderer", "ict", "--track", str(track), "-o", str(tmp_path / "a.mp4")]
    with pytest.raises(SystemExit) as exc:
        cli_main([*args, "--msaa", "3"])
    assert exc.value.code == 2
    assert one_error_line(capsys) == (
        "singingbot avatar: error: argument --msaa: invalid choice: 3 (choose from 0, 2, 4, 8) (see --help)"
    )
    assert not (tmp_path / "a.mp4").exists()


def test_hallo3_options_rejected_with_ict(inputs, tmp_path, capsys):
    song, _ = inputs
    assert (
        cli_main(["avatar", str(song), "--renderer", "ict", "--portrait", "p.png", "-o", str(tmp_path / "a.mp4")]) == 2
    )
    assert one_error_line(capsys) == "singingbot avatar: error: --portrait: only used by --renderer hallo3"


def test_output_must_be_mp4_and_not_the_song(inputs, tmp_path, capsys):
    song, track = inputs
    assert (
        cli_main(["avatar", str(song), "--renderer", "ict", "--track", str(track), "-o", str(tmp_path / "a.avi")]) == 2
    )
    assert (
        one_error_line(capsys)
        == f"singingbot avatar: error: {tmp_path / 'a.avi'}: -o/--output: expected a .mp4 file name"
    )


def test_play_side_by_side(face_path, inputs, tmp_path, capsys):
    from singingbot.io.video import iter_frames, video_info
    from singingbot.sim.__main__ import main as sim_main

    song, track = inputs
    out = tmp_path / "both.mp4"
    assert sim_main(["play", str(song), "--track", str(track), "--side-by-side", "--size", "64", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "64 px, side by side) in " in err and "x real time, avatar busy " in err
    info = video_info(out)
    assert (info.width, info.height, info.has_audio) == (128, 64, True) and info.n_frames == 15
    frames = [f for _, f in iter_frames(out)]
    first, last = frames[0].astype(float), frames[-1].astype(float)
    assert np.abs(last[38:52, 24:40] - first[38:52, 24:40]).mean() > 5  # the avatar (left) opened its mouth
    assert first[:, 64:].mean() > 10  # the robot is drawn on the right


def test_side_by_side_needs_a_face_track(inputs, tmp_path, capsys):
    from singingbot.sim.__main__ import main as sim_main
    from singingbot.tracks import MotorTrack, write_motor_csv

    song, _ = inputs
    motors = tmp_path / "m.csv"
    write_motor_csv(MotorTrack(np.full((5, 32), 0.5), 30.0), motors)
    assert sim_main(["play", str(song), "--motors", str(motors), "--side-by-side", "-o", str(tmp_path / "o.mp4")]) == 2
    assert one_error_line(capsys).endswith(
        "error: --side-by-side needs a face track (--track, --video or the song's driver), not --motors"
    )
