"""``singingbot perform``: the schedule, the WAV clock, the safe ways out (end, SIGINT, SIGTERM) and bad input."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import soundfile as sf
from signal_support import default_sigint

from singingbot.cli import main
from singingbot.io.audio import write_wav
from singingbot.motor_layout import default_layout
from singingbot.paths import project_root
from singingbot.tracks import MotorTrack, read_motor_csv, write_motor_csv

FPS = 30.0
REST = default_layout().rest
STEP = default_layout().max_slew_per_s / FPS


def _song(path: Path, seconds: float, sr: int = 16000) -> Path:
    t = np.arange(int(seconds * sr)) / sr
    write_wav(path, 0.2 * np.sin(2 * np.pi * 220 * t), sr)
    return path


def _smooth_motors(path: Path, seconds: float) -> np.ndarray:
    n = int(round(seconds * FPS))
    t = np.arange(n)[:, None] / FPS
    values = np.clip(REST + 0.05 + 0.05 * np.sin(2 * np.pi * t + np.arange(32) / 4), 0, 1)
    write_motor_csv(MotorTrack(values, FPS), path)
    return read_motor_csv(path).values


def _dry_rows(text: str) -> np.ndarray:
    return np.array([[float(v) for v in line.split()[1:]] for line in text.splitlines() if line.strip()])


def _stat(err: str, label: str) -> int:
    return int(err.split(label)[0].split()[-1]) if label in err else -1


def test_dry_run_prints_ramp_song_and_return_to_rest(tmp_path, capsys):
    song = _song(tmp_path / "song.wav", 1.0)
    track = _smooth_motors(tmp_path / "m.csv", 1.0)
    assert main(["perform", str(song), "--motors", str(tmp_path / "m.csv"), "--dry-run", "--audio-out", "none"]) == 0
    out, err = capsys.readouterr()
    rows = _dry_rows(out)
    assert "dropped 0 late" in err, err
    # the neck starts 0.1 from rest and may move 0.06 per frame: two ramp-in frames, ending on frame 0 ...
    assert "ramp-in 2 frames" in err
    assert np.allclose(rows[:2], [np.clip(track[0], REST - STEP, REST + STEP), track[0]], atol=5e-5)
    assert np.allclose(rows[2 : 2 + len(track)], track, atol=5e-5)  # ... then the song as is ...
    assert np.allclose(rows[-1], REST, atol=5e-5)  # ... then back to rest
    full = np.vstack([REST, rows])
    assert np.all(np.abs(np.diff(full, axis=0)) <= STEP + 1e-4)
    assert "0 frames slew-limited" in err


def test_a_step_over_the_slew_limit_is_limited_and_counted(tmp_path, capsys):
    song = _song(tmp_path / "song.wav", 1.0)
    values = np.tile(REST, (30, 1))
    values[10:, default_layout().motor_index["jaw_open"]] = 1.0  # one jump of 1.0; the jaw may move 4/30 per frame
    write_motor_csv(MotorTrack(values, FPS), tmp_path / "step.csv")
    assert main(["perform", str(song), "--motors", str(tmp_path / "step.csv"), "--dry-run", "--audio-out", "none"]) == 0
    out, err = capsys.readouterr()
    jaw = _dry_rows(out)[:, default_layout().motor_index["jaw_open"]]
    assert np.all(np.abs(np.diff(jaw)) <= STEP[default_layout().motor_index["jaw_open"]] + 1e-4)
    if _stat(err, "late;") == 0:
        # 1 / (4/30) = 7.5: seven frames are limited, the eighth reaches 1.0
        assert _stat(err, "frames slew-limited") == 7, err
    else:
        assert _stat(err, "frames slew-limited") >= 7, err


def test_wav_out_holds_exactly_the_samples_that_were_played(tmp_path, capsys):
    song = _song(tmp_path / "song.wav", 1.0, sr=22050)
    _smooth_motors(tmp_path / "m.csv", 1.0)
    played = tmp_path / "new" / "played.wav"  # a folder that does not exist yet is made, as for every output
    args = ["perform", str(song), "--motors", str(tmp_path / "m.csv"), "--dry-run", "--audio-out", str(played)]
    assert main(args) == 0
    got, sr = sf.read(played, dtype="float32")
    want, _ = sf.read(song, dtype="float32")
    assert sr == 22050 and np.array_equal(got, want)
    assert [p.name for p in played.parent.iterdir()] == ["played.wav"]  # no temp file left


def _start(tmp_path: Path, *extra: str) -> subprocess.Popen:
    song = _song(tmp_path / "song.wav", 6.0)
    _smooth_motors(tmp_path / "m.csv", 6.0)
    env = dict(os.environ, PYTHONPATH=str(project_root()), PYTHONUNBUFFERED="1")
    cmd = [sys.executable, "-m", "singingbot.cli", "perform", str(song), "--motors", str(tmp_path / "m.csv")]
    return subprocess.Popen(
        [*cmd, "--audio-out", "none", *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        preexec_fn=default_sigint,
    )


@pytest.mark.parametrize(
    "sig, code, line",
    [
        (signal.SIGINT, 130, "singingbot perform: interrupted; no partial output was left"),
        (signal.SIGTERM, 143, "singingbot perform: terminated (SIGTERM); no partial output was left"),
    ],
)
def test_interrupt_ramps_to_rest_and_exits_130_without_traceback(tmp_path, sig, code, line):
    proc = _start(tmp_path, "--dry-run")
    lines = []
    deadline = time.monotonic() + 60
    while len(lines) < 20 and time.monotonic() < deadline:  # well into the song
        lines.append(proc.stdout.readline())
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    assert "Traceback" not in err
    assert err.strip().splitlines()[-1] == line
    rows = _dry_rows("".join(lines) + out)
    assert len(rows) < 6 * FPS  # it stopped early ...
    assert np.allclose(rows[-1], REST, atol=5e-5)  # ... at rest ...
    assert np.all(np.abs(np.diff(rows, axis=0)) <= STEP + 1e-4)  # ... within the slew limit


def test_sim_interrupt_leaves_the_simulated_head_at_rest_and_the_old_outputs_untouched(tmp_path):
    pytest.importorskip("mujoco")
    achieved = tmp_path / "achieved.csv"
    achieved.write_text("an older achieved track\n")
    proc = _start(tmp_path, "--robot", "sim", "--achieved-out", str(achieved))
    started = proc.stderr.readline()
    assert " started on sim " in started, started
    time.sleep(1.5)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130 and "Traceback" not in err, err
    assert err.strip().splitlines()[-1] == "singingbot perform: interrupted; no partial output was left"
    assert achieved.read_text() == "an older achieved track\n"  # the interrupted run wrote nothing over it
    assert not [p for p in tmp_path.iterdir() if ".tmp-" in p.name]


def test_sim_interrupted_in_process_ramps_the_head_to_rest(tmp_path):
    """The same Ctrl-C, in this process: the physics log shows the servos back near rest, and no file written."""
    pytest.importorskip("mujoco")
    import threading

    from singingbot.perform.run import perform
    from singingbot.robots import SimHeadConfig, make_robot

    song = _song(tmp_path / "song.wav", 6.0)
    values = _smooth_motors(tmp_path / "m.csv", 6.0)
    achieved = tmp_path / "achieved.csv"
    robot = make_robot("sim", SimHeadConfig(fps=30.0, realtime=True, achieved_out=achieved))
    timer = threading.Timer(1.5, signal.raise_signal, (signal.SIGINT,))
    with pytest.raises(KeyboardInterrupt):
        perform(song, MotorTrack(values, 30.0), robot, audio_out="none", on_start=timer.start)
    timer.cancel()
    assert len(robot.achieved) > 10
    assert np.abs(robot.achieved[-1] - REST).max() < 0.05  # the servos are back near their rest positions
    assert not achieved.exists() and not [p for p in tmp_path.iterdir() if ".tmp-" in p.name]


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--robot", "nosuch"], "--robot 'nosuch': unknown robot; expected sim, maestro or MODULE:CLASS"),
        (
            ["--robot", "json:JSONDecoder"],
            "--robot json:JSONDecoder: class JSONDecoder has no connect(), send_action(), get_observation(), "
            "disconnect(); a robot needs connect, send_action, get_observation, disconnect",
        ),
        (
            ["--audio-out", "device", "--audio-device", "no-such-card"],
            "--audio-device 'no-such-card': no usable output device (No output device matching 'no-such-card'); "
            "list devices with python -m sounddevice, or use --audio-out none",
        ),
        (["--audio-out", "song.mp3"], "--audio-out 'song.mp3': expected device, none or a .wav file name"),
        (["--robot", "maestro"], "--robot maestro: needs --port (the Maestro's command port, e.g. /dev/ttyACM0)"),
        (["--audio-out", "{song}"], "{song}: --audio-out is also the input SONG; refusing to write over it"),
    ],
)
def test_bad_input_is_one_line_exit_2(tmp_path, capsys, extra, message):
    if "--audio-device" in extra:
        pytest.importorskip("sounddevice")  # needs libportaudio2 (scripts/setup.sh)
    song = _song(tmp_path / "song.wav", 0.5)
    _smooth_motors(tmp_path / "m.csv", 0.5)
    extra = [e.format(song=song) for e in extra]
    assert main(["perform", str(song), "--motors", str(tmp_path / "m.csv"), *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"singingbot perform: error: {message.format(song=song)}"]


def test_sim_performance_records_what_the_audience_saw(tmp_path):
    pytest.importorskip("mujoco")
    from singingbot.io.video import video_info
    from singingbot.perform import perform
    from singingbot.robots import SimHeadConfig, make_robot

    song = _song(tmp_path / "song.wav", 2.0)
    track = _smooth_motors(tmp_path / "m.csv", 2.0)
    rec, ach = tmp_path / "live.mp4", tmp_path / "achieved.csv"
    options = SimHeadConfig(size=128, record=rec, record_audio=song, achieved_out=ach)
    robot = make_robot("sim", options)
    result = perform(song, MotorTrack(track, FPS), robot, audio_out="none")
    assert result.schedule.sent + result.schedule.dropped == 60
    achieved = read_motor_csv(ach).values
    # one row per 1/30 s of wall clock: the song's 60 frames, the return to rest and 0.3 s (9 frames) at rest
    assert 60 + 9 <= len(achieved) <= 60 + 9 + 8
    info = video_info(rec)
    assert info.n_frames == len(achieved) == robot.recorded and info.width == 128 and info.has_audio
    assert np.allclose(achieved, robot.achieved, atol=1e-6)
    # every command the physics ran with was a command the sender sent (song rows, then the way to rest)
    song_rows = robot.commands[: len(track)]
    assert all(
        np.any(np.all(np.abs(track - row) < 1e-9, axis=1)) or np.allclose(row, track[0]) for row in song_rows[2:40]
    )
    # and the simulated jaw follows the commands it ran with (servo lag: compare one frame later)
    jaw = default_layout().motor_index["jaw_open"]
    assert np.corrcoef(robot.achieved[6:, jaw], robot.commands[5:-1, jaw])[0, 1] > 0.9
    assert np.abs(robot.achieved[-1] - REST).max() < 0.05  # back at rest at the end


@pytest.mark.parametrize("command", ["perform", "mirror"])
def test_size_uses_the_shared_render_size_type(command, capsys):
    # perform's --size once imported a helper that had moved: an ImportError traceback for any --size
    from singingbot.cli import build_parser

    head = ["perform", "song.wav"] if command == "perform" else ["mirror", "--stream", "v.mp4"]
    assert build_parser().parse_args([*head, "--size", "64"]).size == 64
    with pytest.raises(SystemExit) as exit_info:
        build_parser().parse_args([*head, "--size", "7"])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        f"singingbot {command}: error: argument --size: expected an even number of pixels in [16, 1024], got 7 (see --help)"
    ]
