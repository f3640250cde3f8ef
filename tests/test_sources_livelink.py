"""ARKit CSV import: a Live Link Face recording (written here by hand) is read by name, with head pose."""

import numpy as np
import pytest

from singingbot.errors import TrackFormatError
from singingbot.tracks import read_blendshape_csv, write_blendshape_csv
from singingbot.vocabulary import ARKIT_INDEX, ARKIT_NAMES

EYES = ("LeftEyeYaw", "LeftEyePitch", "LeftEyeRoll", "RightEyeYaw", "RightEyePitch", "RightEyeRoll")


def livelink_csv(path, n=12, fps=60, shuffle=False):
    """A Live Link Face CSV: Timecode (HH:MM:SS:FF.fff at 60 fps), BlendShapeCount, 52 shapes, head, eyes."""
    names = [n_[0].upper() + n_[1:] for n_ in ARKIT_NAMES]
    cols = names + ["HeadYaw", "HeadPitch", "HeadRoll"] + list(EYES)
    order = list(range(len(cols)))
    if shuffle:
        order = list(np.random.default_rng(0).permutation(len(cols)))
    rows = []
    for i in range(n):
        frame = 30 + i  # start mid-second, like a real take
        tc = f"14:02:{11 + frame // fps:02d}:{frame % fps:02d}.500"
        values = [((k + 1) * 0.01 + i * 0.001) % 1.0 for k in range(52)] + [0.1 + 0.01 * i, -0.05, 0.02] + [0.3] * 6
        rows.append([tc, "61"] + [f"{values[j]:.6f}" for j in order])
    header = ["Timecode", "BlendShapeCount"] + [cols[j] for j in order]
    path.write_text("\n".join(",".join(r) for r in [header] + rows) + "\n")
    return path


def test_livelink_is_read_by_name(tmp_path):
    track = read_blendshape_csv(livelink_csv(tmp_path / "take.csv"))
    assert track.n_frames == 12 and track.fps == pytest.approx(60.0)
    assert track.metadata["layout"] == "livelink"
    for name in ("eyeBlinkLeft", "jawOpen", "mouthSmileRight", "tongueOut"):
        k = ARKIT_INDEX[name]
        np.testing.assert_allclose(track.weights[:, k], ((k + 1) * 0.01 + np.arange(12) * 0.001) % 1.0, atol=1e-6)
    # head: (pitch, yaw, roll) from HeadPitch, HeadYaw, HeadRoll
    np.testing.assert_allclose(track.head_pose[:, 0], -0.05)
    np.testing.assert_allclose(track.head_pose[:, 1], 0.1 + 0.01 * np.arange(12), atol=1e-9)
    np.testing.assert_allclose(track.head_pose[:, 2], 0.02)


def test_livelink_column_order_does_not_matter(tmp_path):
    a = read_blendshape_csv(livelink_csv(tmp_path / "a.csv"))
    b = read_blendshape_csv(livelink_csv(tmp_path / "b.csv", shuffle=True))
    np.testing.assert_allclose(a.weights, b.weights)
    np.testing.assert_allclose(a.head_pose, b.head_pose)


def test_livelink_round_trip_to_our_layout_at_30fps(tmp_path):
    track = read_blendshape_csv(livelink_csv(tmp_path / "take.csv", n=60)).resampled(30.0)
    out = tmp_path / "ours.csv"
    write_blendshape_csv(track, out)
    back = read_blendshape_csv(out)
    assert back.fps == pytest.approx(30.0) and back.n_frames == 30
    np.testing.assert_allclose(back.weights, track.weights, atol=1e-6)


def test_livelink_missing_column_is_named(tmp_path, capsys):
    path = livelink_csv(tmp_path / "take.csv")
    text = path.read_text().replace("JawOpen", "JawOpn")
    path.write_text(text)
    with pytest.raises(TrackFormatError, match="Live Link Face CSV is missing column\\(s\\) JawOpen"):
        read_blendshape_csv(path)
