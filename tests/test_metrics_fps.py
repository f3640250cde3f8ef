"""25 fps conversion: which source frame fills each output slot (ffmpeg -r 25 semantics)."""

from singingbot.metrics.fps_resample import FrameRateConverter


def _convert(fps_in, n):
    conv = FrameRateConverter(25.0)
    out = []
    for i in range(n):
        out += list(conv.push(i / fps_in, i))
    return out + list(conv.flush())


def test_30_to_25_drops_one_frame_in_six():
    out = _convert(30, 31)
    assert out[:12] == [0, 1, 2, 4, 5, 6, 7, 8, 10, 11, 12, 13]
    assert len(out) == 26  # 31 frames of 1/30 s: slots 0..25


def test_25_is_identity_and_10_duplicates():
    assert _convert(25, 12) == list(range(12))
    assert _convert(10, 5) == [0, 0, 0, 1, 1, 2, 2, 2, 3, 3, 4]


def test_count_tracks_emitted_frames():
    conv = FrameRateConverter(25.0)
    for i in range(60):
        list(conv.push(i / 50, i))
    list(conv.flush())
    # slots round(i / 2) with ties up (ffmpeg's 'near'): frame 59 at 1.18 s lands in slot 30 -> 31 frames
    assert conv.n_out == 31
