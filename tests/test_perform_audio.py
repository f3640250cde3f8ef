"""The PortAudio clock for real: a PulseAudio null sink started here, sounddevice playing through it.

PortAudio reaches PulseAudio through ALSA's pulse plugin (Debian libasound2-plugins); the daemon runs
in a temporary runtime folder with only a null sink and a unix socket, and is killed afterwards.
The PortAudio part runs in a child process (``sys.executable``) so PortAudio initialises with this
server in its environment.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from singingbot.io.audio import write_wav
from singingbot.motor_layout import default_layout
from singingbot.paths import project_root
from singingbot.tracks import MotorTrack, write_motor_csv

pytestmark = pytest.mark.skipif(
    shutil.which("pulseaudio") is None, reason="pulseaudio not installed (scripts/setup.sh)"
)


@pytest.fixture
def null_sink(tmp_path):
    """Start a private PulseAudio daemon with one null sink; yields the environment that reaches it."""
    run = tmp_path / "pulse"
    run.mkdir()
    sock = run / "native"
    env = dict(os.environ, HOME=str(run), XDG_RUNTIME_DIR=str(run), PULSE_RUNTIME_PATH=str(run))
    env.pop("PULSE_SERVER", None)
    daemon = subprocess.Popen(
        [
            "pulseaudio", "--daemonize=no", "--exit-idle-time=-1", "--system=false", "-n", "--use-pid-file=no",
            "--disallow-exit", "--log-target=stderr", "--load=module-null-sink sink_name=singingbot_null",
            f"--load=module-native-protocol-unix socket={sock} auth-anonymous=1",
        ],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
    )  # fmt: skip
    env["PULSE_SERVER"] = f"unix:{sock}"
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline:
        ok = (
            subprocess.run(["pactl", "info"], env=env, capture_output=True).returncode == 0
            if shutil.which("pactl")
            else sock.exists()
        )
        if ok:
            break
        if daemon.poll() is not None:
            pytest.fail(f"pulseaudio exited: {daemon.stderr.read().decode()[-500:]}")
        time.sleep(0.1)
    else:
        daemon.send_signal(signal.SIGTERM)
        pytest.fail("pulseaudio did not come up in 20 s")
    try:
        yield env
    finally:
        daemon.send_signal(signal.SIGTERM)
        try:
            daemon.wait(timeout=10)
        except subprocess.TimeoutExpired:
            daemon.kill()
            daemon.wait()


PROBE = """
import json, sys, time
import numpy as np
from singingbot.perform.clocks import PortAudioClock
sr = 44100
song = (0.1 * np.sin(2 * np.pi * 440 * np.arange(int(2.0 * sr)) / sr)).astype(np.float32)
clock = PortAudioClock(song, sr, device="pulse")
rows = []
t0 = time.monotonic()
clock.start()
while time.monotonic() - t0 < 20 and clock.frames_consumed < 2.2 * sr:
    rows.append((time.monotonic() - t0, clock.position_s(), clock.frames_consumed / sr))
    time.sleep(0.05)
clock.stop()
print(json.dumps({"device": clock.device_name, "rows": rows}))
"""


def test_clock_advances_with_the_samples_the_sink_consumes(null_sink):
    env = dict(null_sink, PYTHONPATH=str(project_root()))
    proc = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    assert result["device"] == "pulse"
    wall, pos, consumed = np.array(result["rows"]).T
    playing = (pos > 0.1) & (pos < 1.9)
    assert playing.sum() > 10
    assert np.all(np.diff(pos[pos > 0]) >= -1e-6)  # never goes back
    # it is the sample at the DAC: behind what PortAudio took, by at most its buffering, never ahead
    lag = consumed[playing] - pos[playing]
    assert np.all(lag >= -1e-6) and np.all(lag < 0.25)
    assert consumed[-1] >= 2.0  # the whole song went to the sink
    # the sink plays in real time (its own timer), never faster: 1.8 s of song took at least 1.8 s;
    # it may take longer when this machine starves the daemon (seen: a 1.8 s stall at the start)
    t_start, t_end = wall[np.argmax(pos > 0.1)], wall[np.argmax(pos >= 1.9)]
    assert t_end - t_start >= 1.8 - 0.06


def test_perform_plays_through_the_sink(null_sink, tmp_path):
    sr = 22050
    write_wav(tmp_path / "song.wav", 0.2 * np.sin(2 * np.pi * 330 * np.arange(sr) / sr), sr)
    write_motor_csv(MotorTrack(np.tile(default_layout().rest, (30, 1)), 30.0), tmp_path / "m.csv")
    env = dict(null_sink, PYTHONPATH=str(project_root()))
    cmd = [
        sys.executable,
        "-m",
        "singingbot.cli",
        "perform",
        str(tmp_path / "song.wav"),
        "--motors",
        str(tmp_path / "m.csv"),
    ]
    proc = subprocess.run(
        [*cmd, "--dry-run", "--audio-device", "pulse"], env=env, capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, proc.stderr
    err = proc.stderr.strip().splitlines()[-1]
    assert "sent 30/30 frames" in err or "dropped" in err
    wall = float(err.split("wall ")[1].split()[0])
    assert wall >= 1.0  # the schedule waited for the sink to play the 1 s song
