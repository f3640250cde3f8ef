"""Live frame sources and the live face rules of ``singingbot mirror`` (no MediaPipe, no sim)."""

import threading
import time

import numpy as np
import pytest

from singingbot.errors import NoFaceError, VideoInputError
from singingbot.io.video import Mp4Writer
from singingbot.mirror.clock import VirtualClock
from singingbot.mirror.latency import summarize
from singingbot.sources.face_extractor import FaceObservation
from singingbot.sources.live.camera import CameraSource
from singingbot.sources.live.face import EASE_S, HOLD_S, LiveFaceReader, ease_out
from singingbot.sources.live.frames import LatestFrameSlot, LiveFrame
from singingbot.sources.live.stream import StreamSource

FPS = 30.0


def _frame(i, t=None):
    return LiveFrame(i, i / FPS if t is None else t, np.zeros((2, 2, 3), np.uint8), time.perf_counter())


@pytest.fixture(scope="module")
def small_video(tmp_path_factory):
    """1 s of 32x32 frames whose mean brightness is 4 * frame index (to identify frames)."""
    path = tmp_path_factory.mktemp("live") / "ramp.mp4"
    with Mp4Writer(path, FPS, 32, 32) as w:
        for i in range(30):
            w.write(np.full((32, 32, 3), 4 * i, np.uint8))
    return path


def test_slot_newest_wins_and_counts_the_dropped():
    slot = LatestFrameSlot()
    for i in range(3):
        slot.put(_frame(i))
    assert slot.take(timeout=0).index == 2
    assert (slot.delivered, slot.dropped) == (3, 2)
    assert slot.take(timeout=0.01) is None  # nothing new
    slot.put(_frame(3))
    slot.close(VideoInputError("camera 0: gone"))
    assert slot.take().index == 3  # the last frame first, then the error
    with pytest.raises(VideoInputError, match="^camera 0: gone$"):
        slot.take()


def test_blocking_put_waits_for_the_consumer():
    slot = LatestFrameSlot()
    slot.put(_frame(0))
    done = threading.Event()

    def producer():
        slot.put(_frame(1), block=True)
        done.set()

    threading.Thread(target=producer, daemon=True).start()
    assert not done.wait(0.1)  # still waiting: frame 0 was not taken
    assert slot.take().index == 0
    assert done.wait(2.0)
    assert slot.take().index == 1 and slot.dropped == 0


def test_stream_releases_no_frame_before_its_time(small_video):
    with StreamSource(small_video) as src:
        assert src.fps == pytest.approx(FPS) and src.preview().shape == (32, 32, 3)
        t0 = time.perf_counter()
        src.start()
        frames = []
        while (f := src.take(timeout=2.0)) is not None:
            frames.append(f)
    indices = [f.index for f in frames]
    assert indices == sorted(indices) and indices[-1] == 29
    assert len(frames) + src.dropped == 30 == src.delivered
    for f in frames:  # causality of the real-time feed (a lower bound, not a speed target)
        assert f.arrival - t0 >= f.t - 1e-3
        assert f.t == pytest.approx(f.index / FPS, abs=1e-3)
        assert f.rgb.mean() == pytest.approx(4 * f.index, abs=3)


def test_lockstep_stream_delivers_every_frame_on_a_virtual_clock(small_video):
    clock = VirtualClock()
    with StreamSource(small_video, lockstep=True) as src:
        src.start(clock.position_s)
        seen = []
        while (f := src.take(timeout=2.0)) is not None:
            clock.advance_to(f.t)
            time.sleep(0.002)  # a slow consumer loses nothing
            seen.append(f.index)
    assert seen == list(range(30)) and src.dropped == 0
    assert clock.position_s() == pytest.approx(29 / FPS, abs=1e-3)


def test_unreadable_streams_fail_before_anything_moves(tmp_path):
    with pytest.raises(VideoInputError, match=r"missing\.mp4: video file not found$"):
        StreamSource(tmp_path / "missing.mp4").open()
    junk = tmp_path / "junk.mp4"
    junk.write_bytes(b"this is not a video" * 50)
    with pytest.raises(VideoInputError, match=r"junk\.mp4: cannot open as video"):
        StreamSource(junk).open()


def test_camera_that_does_not_exist():
    with pytest.raises(VideoInputError, match=r"^camera 97: cannot open it \(no such device, or it is busy\)$"):
        CameraSource(97).open()


def test_camera_that_stops_delivering(small_video):
    # OpenCV opens a file like a device; at its end read() fails the way an unplugged camera does.
    with CameraSource(str(small_video)) as cam:
        cam.start()
        got = 0
        with pytest.raises(VideoInputError, match=r"stopped delivering frames after 30 frame\(s\) \(disconnected\?\)$"):
            while cam.take(timeout=2.0) is not None:
                got += 1
    assert 1 <= got <= 30


class _NoExtractor:
    def detect(self, rgb, ms):  # pragma: no cover - update() is called directly
        raise AssertionError


def _obs(jaw, pose=(0.0, 0.0, 0.0)):
    w = np.zeros(52)
    w[24] = jaw
    return FaceObservation(w, np.array(pose, float), 0.9, np.zeros((478, 3)))


def test_lost_face_is_held_then_eased_to_rest():
    reader = LiveFaceReader(_NoExtractor(), name="stream x")
    last = reader.update(1.0, _obs(0.8, (0.1, 0.2, 0.0)))
    assert last.state == "face"
    np.testing.assert_allclose(last.head_pose, 0.0)  # the first pose is the reference
    held = reader.update(1.0 + HOLD_S, None)
    assert held.state == "held" and held.weights[24] == 0.8
    mid = reader.update(1.0 + HOLD_S + EASE_S / 2, None)
    assert mid.state == "easing" and mid.weights[24] == pytest.approx(0.4)  # smoothstep at 1/2
    rest = reader.update(1.0 + HOLD_S + EASE_S + 1e-6, None)
    assert rest.state == "rest" and not rest.weights.any() and not rest.head_pose.any()
    back = reader.update(3.0, _obs(0.3, (0.2, 0.2, 0.0)))
    assert back.state == "face" and back.head_pose == pytest.approx([0.05, 0.0, 0.0])  # median of 2 poses
    assert ease_out(0.0) == 1.0 and ease_out(1.0) == 0.0 and ease_out(0.25) == pytest.approx(1 - 0.15625)


def test_no_face_at_all_is_an_error():
    reader = LiveFaceReader(_NoExtractor(), name="stream empty.mp4")
    assert reader.update(2.9, None).state == "rest"
    with pytest.raises(NoFaceError, match=r"^stream empty\.mp4: no face in the first 3 s of frames$"):
        reader.update(3.0, None)
    short = LiveFaceReader(_NoExtractor(), name="stream short.mp4")
    short.update(0.0, None)
    with pytest.raises(NoFaceError, match=r"^stream short\.mp4: no face in any of the 1 frames read$"):
        short.finish()


def test_latency_summary():
    s = summarize(np.array([0.010, 0.020, 0.030, 0.040, 1.0]))
    assert (s.n, s.p50_ms, s.max_ms) == (5, pytest.approx(30.0), pytest.approx(1000.0))
    assert s.p99_ms == pytest.approx(40 + 0.96 * 960)
    assert "p50 30.0 ms" in s.format()
    assert np.isnan(summarize(np.zeros(0)).p50_ms)


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--camera", "0", "--lockstep"], "--lockstep: only with --stream (a camera cannot wait)"),
        (["--stream", "{video}", "--record", "{tmp}/x.mp4", "--robot", "pkg:Cls"],
         "--record: needs --robot sim (only the simulated head renders)"),
        (["--stream", "{video}", "--record", "{video}/x.mp4"], "{video}/x.mp4: --record: {video} is not a folder"),
        (["--stream", "{video}", "--record", "{video}"],
         "{video}: --record is also the input --stream; refusing to write over it"),
        (["--stream", "{video}", "--record", "{tmp}/x.mp4", "--rrd", "{tmp}/x.mp4"], "{tmp}/x.mp4: --rrd: expected a .rrd file name"),
        (["--stream", "{video}", "--audio-out", "{tmp}/a.mp3"], "{tmp}/a.mp3: --audio-out: expected a .wav file name"),
        (["--stream", "{video}", "--rrd", "{tmp}/t.txt"], "{tmp}/t.txt: --rrd: expected a .rrd file name"),
        (["--stream", "{video}", "--audio-out", "{tmp}/a.wav"], "--audio-out {tmp}/a.wav: the source has no audio track to play"),
    ],
)  # fmt: skip
def test_mirror_option_errors_are_one_line(small_video, tmp_path, capfd, extra, message):
    from singingbot.cli import main

    args = [a.format(video=small_video, tmp=tmp_path) for a in extra]
    assert main(["mirror", *args, "-q"]) == 2
    err = capfd.readouterr().err
    assert err == f"singingbot mirror: error: {message.format(video=small_video, tmp=tmp_path)}\n"
