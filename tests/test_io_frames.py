"""One frame reader for ``extract`` and ``eval``: both see the same upright frames at the same times."""

import av
import numpy as np
import pytest
from skimage import data

from singingbot.io.frames import read_frames

pytestmark = pytest.mark.slow


def portrait_video(path, n=5, rotation=90):
    """The astronaut as a portrait phone would store it: frames sideways + a display matrix to undo that."""
    img = data.astronaut()[::2, ::2]  # 256 x 256
    upright = np.ascontiguousarray(img[:, 32:224])  # 256 high x 192 wide
    stored = np.ascontiguousarray(np.rot90(upright, k=-rotation // 90))  # 192 x 256, face on its side
    container = av.open(str(path), mode="w")
    stream = container.add_stream("libx264", rate=30)
    stream.width, stream.height, stream.pix_fmt = stored.shape[1], stored.shape[0], "yuv420p"
    stream.options = {"crf": "10"}
    stream.set_display_rotation(rotation)  # a player rotates it counter-clockwise to show it upright
    for _ in range(n):
        for packet in stream.encode(av.VideoFrame.from_ndarray(stored, format="rgb24")):
            container.mux(packet)
    for packet in stream.encode(None):
        container.mux(packet)
    container.close()
    return path, upright


def test_reader_undoes_the_display_rotation(tmp_path):
    path, upright = portrait_video(tmp_path / "portrait.mp4")
    frames = list(read_frames(path))
    assert [f.timestamp_ms for f in frames] == [0, 33, 67, 100, 133]
    assert [f.t for f in frames] == pytest.approx([0, 1 / 30, 2 / 30, 3 / 30, 4 / 30])
    assert frames[0].rgb.shape == upright.shape
    assert np.abs(frames[0].rgb.astype(float) - upright).mean() < 4.0  # codec loss only, not a rotated image
    sideways = list(read_frames(path, rotation_deg=0))
    assert sideways[0].rgb.shape == (192, 256, 3)


def test_eval_and_extract_see_the_same_upright_frames(tmp_path, monkeypatch):
    pytest.importorskip("mediapipe")
    from singingbot.io.audio import write_wav
    from singingbot.metrics import evaluate
    from singingbot.sources.face_extractor import FaceExtractor
    from singingbot.sources.video_source import extract_video

    path, upright = portrait_video(tmp_path / "portrait.mp4")
    write_wav(tmp_path / "song.wav", np.zeros(16000, np.float32), 16000)
    seen: list[tuple[int, bytes]] = []
    detect = FaceExtractor.detect

    def recording_detect(self, rgb, timestamp_ms):
        seen.append((timestamp_ms, rgb.tobytes()))
        return detect(self, rgb, timestamp_ms)

    monkeypatch.setattr(FaceExtractor, "detect", recording_detect)
    track = extract_video(path, fps=30, quiet=True)
    by_extract, seen[:] = list(seen), []
    res = evaluate(path, tmp_path / "song.wav", metrics=("sync",))
    assert seen == by_extract and len(seen) == 5
    assert track.metadata["frames_detected"] == 5 and res.n_frames_with_face == 5
    assert abs(track.metadata["head_pose_reference"][2]) < 0.3  # upright: not rolled by 90 degrees
    first = np.frombuffer(seen[0][1], np.uint8).reshape(upright.shape)
    assert np.abs(first.astype(float) - upright).mean() < 4.0
