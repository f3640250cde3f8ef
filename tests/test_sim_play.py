"""`python -m singingbot.sim play`: video with audio, CSVs, rerun recording, tracking report, errors."""

import os
import re

import numpy as np
import pytest

pytest.importorskip("mujoco")
os.environ.setdefault("MUJOCO_GL", "egl")

from singingbot.io.audio import write_wav  # noqa: E402
from singingbot.io.video import iter_frames, video_info  # noqa: E402
from singingbot.motor_layout import default_layout, load_motor_layout  # noqa: E402
from singingbot.sim.__main__ import main  # noqa: E402
from singingbot.sim.tracking import best_lag, tracking_report  # noqa: E402
from singingbot.tracks import BlendshapeTrack, MotorTrack, read_motor_csv, write_blendshape_csv, write_motor_csv  # noqa: E402
from singingbot.vocabulary import ARKIT_INDEX  # noqa: E402

FPS = 30.0


@pytest.fixture()
def song(tmp_path):
    sr = 16000
    t = np.arange(int(1.5 * sr)) / sr  # as long as jaw_track(): play extends shorter tracks to the song
    path = tmp_path / "song.wav"
    write_wav(path, (0.3 * np.sin(2 * np.pi * 330 * t)).astype(np.float32), sr)
    return path


def jaw_track(seconds: float = 1.5) -> MotorTrack:
    rest = load_motor_layout().rest
    n = int(seconds * FPS)
    values = np.repeat(rest[None], n, axis=0)
    t = np.arange(n) / FPS
    values[:, default_layout().motor_index["jaw_open"]] = 0.35 - 0.35 * np.cos(2 * np.pi * 1.5 * t)
    return MotorTrack(values, FPS)


def test_play_motors_writes_video_audio_csvs_and_rrd(tmp_path, song, capsys):
    motors = jaw_track()
    write_motor_csv(motors, tmp_path / "m.csv")
    out = tmp_path / "robot.mp4"
    argv = [
        "play", str(song), "--motors", str(tmp_path / "m.csv"), "-o", str(out), "--size", "96",
        "--motors-out", str(tmp_path / "cmd.csv"), "--achieved-out", str(tmp_path / "ach.csv"),
        "--rrd", str(tmp_path / "trace.rrd"),
    ]  # fmt: skip
    assert main(argv) == 0
    info = video_info(out)
    assert (info.width, info.height, info.fps, info.n_frames, info.has_audio) == (96, 96, FPS, motors.n_frames, True)
    cmd = read_motor_csv(tmp_path / "cmd.csv")
    assert np.allclose(cmd.values, motors.values, atol=1e-6)
    ach = read_motor_csv(tmp_path / "ach.csv")
    assert ach.n_frames == motors.n_frames
    j = default_layout().motor_index["jaw_open"]
    # the jaw follows the 1.5 Hz command closely and a few frames late
    assert np.corrcoef(ach.values[5:, j], motors.values[5:, j])[0, 1] > 0.95
    assert (
        np.abs(
            ach.values[:, default_layout().motor_index["brow_down_l"]]
            - motors.values[:, default_layout().motor_index["brow_down_l"]]
        ).max()
        < 0.02
    )
    err = capsys.readouterr().err
    assert re.search(r"played 45 frames \(1\.50 s at 30 fps, 96 px\)", err)
    assert "sim-to-command: mean RMS error" in err and "jaw_open" in err
    # the rerun recording holds every motor trace (command and achieved), the frames and the audio
    import rerun.chunk as rrc

    rows: dict[str, int] = {}
    for line in str(rrc.RrdReader(tmp_path / "trace.rrd").store().summary()).splitlines():
        m = re.match(r"(\S+) rows=(\d+)", line)
        if m:  # one line per chunk: add them up per entity
            rows[m.group(1)] = rows.get(m.group(1), 0) + int(m.group(2))
    for entity in ("/motors/command/jaw_open", "/motors/achieved/neck_roll", "/robot/frame"):
        assert rows.get(entity) == 45, (entity, rows.get(entity))
    assert rows.get("/audio/song") == 1 and rows.get("/audio/envelope", 0) >= 45
    # frames really move: the mouth region of the first and the widest-open frame differ
    frames = [f for _, f in iter_frames(out)]
    k = int(np.argmax(motors.values[:, j]))
    assert np.abs(frames[k].astype(float) - frames[0].astype(float)).mean() > 0.5


def test_play_track_goes_through_the_mapping(tmp_path, song):
    n = int(1.0 * FPS)
    w = np.zeros((n, 52))
    w[:, ARKIT_INDEX["jawOpen"]] = np.linspace(0, 0.8, n)
    write_blendshape_csv(BlendshapeTrack(w, np.zeros((n, 3)), FPS), tmp_path / "t.csv")
    argv = ["play", str(song), "--track", str(tmp_path / "t.csv"), "-o", str(tmp_path / "r.mp4"), "--size", "64",
            "--motors-out", str(tmp_path / "cmd.csv"), "--quiet"]  # fmt: skip
    assert main(argv) == 0
    cmd = read_motor_csv(tmp_path / "cmd.csv")
    assert cmd.n_frames == 45  # the 1 s track, then easing to rest to the end of the 1.5 s song
    assert (
        cmd.values[n - 1, default_layout().motor_index["jaw_open"]]
        > cmd.values[0, default_layout().motor_index["jaw_open"]] + 0.2
    )


def test_missing_song_is_one_line_and_exit_2(tmp_path, capsys):
    write_motor_csv(jaw_track(0.2), tmp_path / "m.csv")
    code = main(
        ["play", str(tmp_path / "nope.wav"), "--motors", str(tmp_path / "m.csv"), "-o", str(tmp_path / "r.mp4")]
    )
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert err == f"singingbot.sim play: error: {tmp_path / 'nope.wav'}: audio file not found"


def test_output_must_be_mp4(tmp_path, song, capsys):
    write_motor_csv(jaw_track(0.2), tmp_path / "m.csv")
    code = main(["play", str(song), "--motors", str(tmp_path / "m.csv"), "-o", str(tmp_path / "r.avi")])
    assert code == 2
    assert capsys.readouterr().err.strip().endswith("r.avi: -o/--output: expected a .mp4 file name")


def test_sources_are_exclusive_and_size_checked(tmp_path, song):
    with pytest.raises(SystemExit) as exc:
        main(["play", str(song), "--motors", "a.csv", "--track", "b.csv", "-o", "r.mp4"])
    assert exc.value.code == 2
    with pytest.raises(SystemExit) as exc:
        main(["play", str(song), "--motors", "a.csv", "-o", "r.mp4", "--size", "255"])
    assert exc.value.code == 2


def test_best_lag_recovers_a_known_delay():
    t = np.arange(200) / FPS
    command = np.sin(2 * np.pi * 0.7 * t) + 0.3 * np.sin(2 * np.pi * 2.1 * t)
    for lag in (0, 2, 5):
        achieved = np.concatenate([np.full(lag, command[0]), command[: len(command) - lag]])
        assert best_lag(command, achieved) == lag
    assert best_lag(np.zeros(50), np.zeros(50)) == -1


def test_tracking_report_numbers():
    command = np.zeros((10, 32))
    achieved = command.copy()
    achieved[:, 0] = 0.1
    sat = np.zeros((10, 32), bool)
    sat[:3, 1] = True
    rep = tracking_report(command, achieved, sat)
    assert rep.rms_error[0] == pytest.approx(0.1) and rep.rms_error[1] == 0
    assert rep.saturation[1] == pytest.approx(0.3)
    assert "brow_inner_up_l" in rep.format()


def test_spawn_without_display_says_so_and_still_writes(tmp_path, monkeypatch, capsys):
    from singingbot.viz.rerun_log import RerunRecorder

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    rec = RerunRecorder(tmp_path / "t.rrd", spawn=True)
    rec.log_motors("command", jaw_track(0.2))
    rec.close()
    assert "rerun: --spawn needs a display" in capsys.readouterr().err
    assert (tmp_path / "t.rrd").read_bytes()[:4] == b"RRF2"


def test_a_rerun_without_audio_assets_skips_the_song_in_one_line(tmp_path, song, monkeypatch, capsys):
    """rerun-sdk 0.24-0.26 (LeRobot 0.4's range) have no ``rr.AssetAudio``: the rest is recorded, no traceback."""
    import rerun as rr
    import rerun.chunk as rrc

    from singingbot.viz.rerun_log import RerunRecorder

    monkeypatch.delattr(rr, "AssetAudio")
    rec = RerunRecorder(tmp_path / "t.rrd")
    rec.log_motors("command", jaw_track(0.2))
    rec.log_audio(song, FPS)
    rec.close()
    err = capsys.readouterr().err.splitlines()
    assert err == [
        f"rerun: rerun-sdk {rr.__version__} has no audio asset (rr.AssetAudio); "
        f"{tmp_path / 't.rrd'} has the song's envelope but not its audio"
    ]
    summary = str(rrc.RrdReader(tmp_path / "t.rrd").store().summary())
    assert "/audio/envelope" in summary and "/motors/command/jaw_open" in summary
    assert "/audio/song" not in summary


def test_singingbot_cli_has_play():
    from singingbot.cli import build_parser

    args = build_parser().parse_args(["play", "song.wav", "--motors", "m.csv", "-o", "r.mp4"])
    assert args.func.__module__ == "singingbot.sim.cli" and args.size == 256 and args.fps == 30.0


def test_play_video_source_closes_the_loop(tmp_path, song):
    """A robot video played back as the --video source: the second robot opens its jaw when the first did."""
    pytest.importorskip("mediapipe")
    motors = jaw_track(1.5)
    write_motor_csv(motors, tmp_path / "m.csv")
    first = tmp_path / "first.mp4"
    assert main(["play", str(song), "--motors", str(tmp_path / "m.csv"), "-o", str(first), "--quiet"]) == 0
    argv = ["play", str(song), "--video", str(first), "-o", str(tmp_path / "second.mp4"), "--size", "64",
            "--motors-out", str(tmp_path / "cmd2.csv"), "--quiet"]  # fmt: skip
    assert main(argv) == 0
    cmd2 = read_motor_csv(tmp_path / "cmd2.csv").values[:, default_layout().motor_index["jaw_open"]]
    j = motors.values[: len(cmd2), default_layout().motor_index["jaw_open"]]
    assert np.corrcoef(cmd2, j)[0, 1] > 0.6


def test_song_only_uses_the_audio_driver(tmp_path):
    """No --video/--track/--motors: the audio-only driver sings; the jaw opens on the voiced bursts."""
    pytest.importorskip("singingbot.sources.audio_driver")
    sr = 16000
    t = np.arange(2 * sr) / sr
    voiced = np.sin(2 * np.pi * 2 * t) > 0  # 2 Hz bursts of a 220 Hz tone
    write_wav(tmp_path / "s.wav", (0.3 * np.sin(2 * np.pi * 220 * t) * voiced).astype(np.float32), sr)
    argv = ["play", str(tmp_path / "s.wav"), "-o", str(tmp_path / "r.mp4"), "--size", "64",
            "--motors-out", str(tmp_path / "m.csv"), "--quiet"]  # fmt: skip
    assert main(argv) == 0
    jaw = read_motor_csv(tmp_path / "m.csv").values[:, default_layout().motor_index["jaw_open"]]
    assert len(jaw) == 60 and jaw.max() - jaw.min() > 0.1
    assert video_info(tmp_path / "r.mp4").has_audio


def test_bundled_demo_track_matches_its_script():
    import importlib.util

    from singingbot.paths import assets_dir, project_root
    from singingbot.tracks import read_blendshape_csv

    spec = importlib.util.spec_from_file_location("make_demo_track", project_root() / "scripts" / "make_demo_track.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    fresh = mod.demo_track()
    bundled = read_blendshape_csv(assets_dir() / "demo_track.csv")
    assert bundled.fps == fresh.fps and bundled.n_frames == fresh.n_frames == 270
    assert np.allclose(bundled.weights, fresh.weights, atol=1e-5)
    assert np.allclose(bundled.head_pose, fresh.head_pose, atol=1e-5)
    assert fresh.weights[:, ARKIT_INDEX["jawOpen"]].max() > 0.6 and fresh.head_pose[:, 1].max() > 0.3
