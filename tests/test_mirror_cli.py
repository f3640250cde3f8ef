"""``singingbot mirror`` end to end: a rendered face video drives the simulated head; bad input stops at rest."""

import re
import sys

import numpy as np
import pytest
import soundfile as sf
from media_corpus import faceless_clip

from singingbot.cli import main
from singingbot.io.video import Mp4Writer, iter_frames, video_info
from singingbot.motor_layout import default_layout, load_motor_layout
from singingbot.sources import extract_video
from singingbot.tracks import MotorTrack

pytestmark = pytest.mark.slow
FPS = 30.0
REST = load_motor_layout().rest

PROBE = '''
import numpy as np
SENT = []
class Probe:
    """A plug-in robot that keeps every command it receives."""
    def connect(self):
        SENT.clear()
    def send_action(self, command):
        SENT.append(np.array(command, dtype=float))
        return command
    def get_observation(self):
        return {}
    def disconnect(self):
        pass
'''


@pytest.fixture(scope="module")
def jaw_video(tmp_path_factory):
    """4 s of the sim head opening and closing its jaw (0.8 Hz, varying depth), with a tone as audio."""
    from singingbot.sim.song_video import play_song

    folder = tmp_path_factory.mktemp("mirror")
    n = int(4 * FPS)
    t = np.arange(n) / FPS
    values = np.tile(REST, (n, 1))
    jaw = default_layout().motor_index["jaw_open"]
    values[:, jaw] = REST[jaw] + 0.7 * (0.5 - 0.5 * np.cos(2 * np.pi * 0.8 * t)) * (
        0.6 + 0.4 * np.sin(2 * np.pi * 0.3 * t)
    )
    song = folder / "tone.wav"
    sr = 16000
    sf.write(song, (0.2 * np.sin(2 * np.pi * 220 * np.arange(4 * sr) / sr)).astype(np.float32), sr)
    video = folder / "jaw.mp4"
    play_song(song, MotorTrack(values, FPS), video, quiet=True)
    return video


@pytest.fixture()
def probe(tmp_path, monkeypatch):
    (tmp_path / "mirror_probe.py").write_text(PROBE)
    monkeypatch.syspath_prepend(str(tmp_path))
    sys.modules.pop("mirror_probe", None)
    import mirror_probe

    return mirror_probe


def _jaw_correlation(a_path, b_path):
    a = extract_video(a_path, quiet=True).channel("jawOpen")
    b = extract_video(b_path, quiet=True).channel("jawOpen")
    n = min(len(a), len(b))
    return {lag: float(np.corrcoef(a[: n - lag], b[lag:n])[0, 1]) for lag in range(0, 13, 3)}


def test_lockstep_mirror_follows_the_input_jaw(jaw_video, tmp_path, capsys):
    out, rrd = tmp_path / "mirror.mp4", tmp_path / "trace.rrd"
    rc = main(["mirror", "--stream", str(jaw_video), "--record", str(out), "--rrd", str(rrd), "--lockstep",
               "--audio-out", "none"])  # fmt: skip
    err = capsys.readouterr().err
    assert rc == 0, err
    m = re.search(r"(\d+) frames processed of (\d+) arrived, (\d+) dropped", err)
    assert m and m.groups() == ("120", "120", "0"), err
    assert re.search(r"latency frame arrival -> command sent: p50 [\d.]+ ms, p99 [\d.]+ ms, max [\d.]+ ms", err)
    info = video_info(out)
    assert info.has_audio and info.fps == pytest.approx(FPS)
    assert 120 <= info.n_frames <= 120 + 30  # one frame per command: the source, then the ramp to rest
    data = rrd.read_bytes()
    assert data[:4] == b"RRF2"
    for entity in (b"source/frame", b"latency/ms", b"blendshapes/jawOpen", b"head_pose/", b"motors/command/jaw_open"):
        assert entity in data, entity
    corr = _jaw_correlation(jaw_video, out)
    print(f"jaw correlation input vs mirrored robot (lockstep), by lag in frames: {corr}")
    assert corr[0] > 0.9


def test_realtime_mirror_runs_and_reports(jaw_video, tmp_path, capsys):
    out = tmp_path / "live.mp4"
    rc = main(["mirror", "--stream", str(jaw_video), "--record", str(out), "--audio-out", str(tmp_path / "a.wav"),
               "--realtime-priority"])  # fmt: skip
    err = capsys.readouterr().err
    assert rc == 0, err
    assert re.search(r"scheduling (SCHED_FIFO|normal)\n", err)  # FIFO where permitted
    m = re.search(r"(\d+) frames processed of (\d+) arrived, (\d+) dropped", err)
    processed, arrived, dropped = map(int, m.groups())
    assert arrived == 120 and processed + dropped == arrived and processed >= 1
    assert video_info(out).has_audio
    assert sf.info(tmp_path / "a.wav").duration == pytest.approx(4.0, abs=0.05)
    corr = _jaw_correlation(jaw_video, out)
    # How well it follows in real time depends on the machine's load (frames dropped): reported, not asserted
    # here (the lockstep test asserts it; benchmarks/bench_mirror.py measures it).
    print(f"jaw correlation (real time, {processed}/{arrived} frames processed), by lag in frames: {corr}")
    assert all(np.isfinite(v) for v in corr.values())


def _one_error_line(err):
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


def _at_rest(probe):
    sent = np.array(probe.SENT) if probe.SENT else np.zeros((0, len(REST)))
    assert sent.size == 0 or (sent.min() >= 0 and sent.max() <= 1)
    if len(sent):
        np.testing.assert_allclose(sent[-1], REST, atol=1e-9)
    return len(sent)


def test_no_camera(probe, capfd):
    rc = main(["mirror", "--camera", "97", "--robot", "mirror_probe:Probe", "-q"])
    line = _one_error_line(capfd.readouterr().err)
    assert rc == 2
    assert line == "singingbot mirror: error: camera 97: cannot open it (no such device, or it is busy)"
    assert _at_rest(probe) == 0  # nothing was ever sent


def test_unreadable_stream(probe, tmp_path, capfd):
    junk = tmp_path / "junk.mp4"
    junk.write_bytes(b"\x00not a video" * 100)
    rc = main(["mirror", "--stream", str(junk), "--robot", "mirror_probe:Probe", "-q"])
    line = _one_error_line(capfd.readouterr().err)
    assert rc == 2
    assert line.startswith(f"singingbot mirror: error: {junk}: cannot open as video")
    assert _at_rest(probe) == 0


def test_stream_without_a_face(probe, tmp_path, capfd):
    blank = faceless_clip(tmp_path / "blank.mp4", fps=FPS)
    out = tmp_path / "never.mp4"
    rc = main(["mirror", "--stream", str(blank), "--robot", "mirror_probe:Probe", "-q"])
    line = _one_error_line(capfd.readouterr().err)
    assert rc == 2
    assert line == "singingbot mirror: error: stream blank.mp4: no face in the first 3 s of frames"
    assert _at_rest(probe) >= 1  # the head was commanded, and left at rest
    for extra in (["--lockstep"], ["--audio-out", "none"]):  # the stepped and the real-time sim
        rc = main(["mirror", "--stream", str(blank), "--record", str(out), *extra, "-q"])
        assert rc == 2 and not out.exists() and not list(tmp_path.glob(".never*"))  # a failed run leaves no file
    capfd.readouterr()


def test_camera_that_disappears_returns_the_head_to_rest(probe, jaw_video, capfd):
    # OpenCV reads the file as a device; at its end the "camera" stops delivering frames.
    rc = main(["mirror", "--camera", str(jaw_video), "--robot", "mirror_probe:Probe", "-q"])
    line = _one_error_line(capfd.readouterr().err)
    assert rc == 2
    assert re.fullmatch(
        rf"singingbot mirror: error: camera {re.escape(str(jaw_video))}: stopped delivering frames after \d+ "
        r"frame\(s\) \(disconnected\?\)",
        line,
    )
    assert _at_rest(probe) >= 1


def test_lost_face_eases_the_commands_to_rest(probe, jaw_video, tmp_path, capsys):
    # 2 s of face, then 1.5 s of an empty grey picture: held 0.25 s, eased over 0.5 s, then rest.
    clip = tmp_path / "lost.mp4"
    with Mp4Writer(clip, FPS, 256, 256) as w:
        for i, (_, rgb) in enumerate(iter_frames(jaw_video)):
            if i < 60:
                w.write(rgb)
        for _ in range(45):
            w.write(np.full((256, 256, 3), 120, np.uint8))
    rc = main(["mirror", "--stream", str(clip), "--robot", "mirror_probe:Probe", "--lockstep", "-q"])
    assert rc == 0, capsys.readouterr().err
    sent = np.array(probe.SENT)
    jaw = default_layout().motor_index["jaw_open"]
    held = sent[60:66, jaw]  # within HOLD_S of the loss the (smoothed) last pose holds
    np.testing.assert_allclose(held, held[-1], atol=0.02)
    assert abs(held[-1] - REST[jaw]) > 0.02  # and it was not the rest pose
    np.testing.assert_allclose(sent[60 + 24 : 105], np.tile(REST, (21, 1)), atol=0.01)  # after 0.8 s: rest


def test_lockstep_is_deterministic(probe, jaw_video, tmp_path, capsys):
    clip = tmp_path / "one_second.mp4"
    with Mp4Writer(clip, FPS, 256, 256) as w:
        for i, (_, rgb) in enumerate(iter_frames(jaw_video)):
            if 15 <= i < 45:
                w.write(rgb)
    runs = []
    for _ in range(2):
        assert main(["mirror", "--stream", str(clip), "--robot", "mirror_probe:Probe", "--lockstep", "-q"]) == 0
        runs.append(np.array(probe.SENT))
    capsys.readouterr()
    assert runs[0].shape[0] >= 30
    np.testing.assert_array_equal(runs[0], runs[1])
