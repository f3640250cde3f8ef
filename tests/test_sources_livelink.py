"""ARKit CSV import: a Live Link Face recording (written here by hand) is read by name, with head pose."""

import numpy as np
import pytest

from singingbot.errors import TrackFormatError
from singingbot.tracks import BlendshapeTrack, read_blendshape_csv, write_blendshape_csv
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


# --- timecode rate: a 30-fps take must not be read as 60 fps ----------------------------------------------


def llf_take(path, weights, pose, timecode_fps, capture_fps, start_frame=17):
    """Live Link Face CSV of ``weights`` (T, 52) and ``pose`` (T, 3) captured at ``capture_fps`` with
    ``HH:MM:SS:FF.fff`` timecodes counting frames at ``timecode_fps`` (``.fff`` = fraction of a frame)."""
    names = [n_[0].upper() + n_[1:] for n_ in ARKIT_NAMES]
    header = ["Timecode", "BlendShapeCount"] + names + ["HeadYaw", "HeadPitch", "HeadRoll"] + list(EYES)
    lines = [",".join(header)]
    for i in range(len(weights)):
        frames = start_frame + i * timecode_fps / capture_fps  # in timecode frames since 09:59:58:00
        sec, ff = divmod(frames, timecode_fps)
        tc = f"09:59:{58 + int(sec):02d}:{int(ff):02d}.{round((ff % 1) * 1000):03d}"
        cells = [f"{v:.6f}" for v in weights[i]] + [f"{pose[i, 1]:.6f}", f"{pose[i, 0]:.6f}", f"{pose[i, 2]:.6f}"]
        lines.append(",".join([tc, "61"] + cells + ["0.1"] * 6))
    path.write_text("\n".join(lines) + "\n")
    return path


def sung_weights(n, fps):
    """A jaw opening and closing at 1.3 Hz, a smile drifting; head yaw swaying; values exact to 6 decimals."""
    t = np.arange(n) / fps
    w = np.zeros((n, 52))
    w[:, ARKIT_INDEX["jawOpen"]] = np.round(0.5 + 0.45 * np.sin(2 * np.pi * 1.3 * t), 6)
    w[:, ARKIT_INDEX["mouthSmileLeft"]] = np.round(np.linspace(0.1, 0.6, n), 6)
    pose = np.zeros((n, 3))
    pose[:, 1] = np.round(0.1 * np.sin(2 * np.pi * 0.4 * t), 6)
    return w, pose


@pytest.mark.parametrize(
    ("timecode_fps", "capture_fps"),
    [(30, 30), (60, 60), (30, 60), (25, 25), (24, 24)],
)
def test_livelink_rate_is_inferred_and_said(tmp_path, capsys, timecode_fps, capture_fps):
    n = 3 * capture_fps  # 3 s: the take crosses second boundaries
    w, pose = sung_weights(n, capture_fps)
    take = llf_take(tmp_path / "take.csv", w, pose, timecode_fps, capture_fps)
    ours = tmp_path / "ours.csv"
    write_blendshape_csv(BlendshapeTrack(w, pose, float(capture_fps)), ours)

    llf = read_blendshape_csv(take)
    err = capsys.readouterr().err
    assert err == (
        f"{take}: Live Link Face timecode at {timecode_fps} fps (inferred: frame numbers run to "
        f"{timecode_fps - 1} within a second); {n} rows, 3.00 s at {capture_fps} fps\n"
    )
    ref = read_blendshape_csv(ours)
    assert llf.fps == pytest.approx(capture_fps) and llf.n_frames == ref.n_frames == n
    assert llf.metadata["timecode_fps"] == timecode_fps and llf.metadata["timecode_fps_from"] == "inferred"
    np.testing.assert_allclose(llf.weights, ref.weights, atol=1e-6)
    np.testing.assert_allclose(llf.head_pose, ref.head_pose, atol=1e-6)
    jaw = ARKIT_INDEX["jawOpen"]
    assert np.corrcoef(llf.weights[:, jaw], ref.weights[:, jaw])[0, 1] > 0.9999


def test_livelink_30fps_take_maps_like_the_same_data_in_our_layout(tmp_path, capsys):
    """Through ``singingbot map``: the motors of the LLF take equal the motors of our CSV (a reader taking
    the timecode as 60 fps would play the take twice as fast: jaw r 0.165)."""
    from singingbot.cli import main
    from singingbot.tracks import read_motor_csv

    w, pose = sung_weights(120, 30)
    take = llf_take(tmp_path / "take.csv", w, pose, 30, 30)
    write_blendshape_csv(BlendshapeTrack(w, pose, 30.0), tmp_path / "ours.csv")
    assert main(["map", str(take), "-o", str(tmp_path / "m_llf.csv"), "--quiet"]) == 0
    assert main(["map", str(tmp_path / "ours.csv"), "-o", str(tmp_path / "m_ours.csv"), "--quiet"]) == 0
    assert capsys.readouterr().err == ""
    a, b = read_motor_csv(tmp_path / "m_llf.csv"), read_motor_csv(tmp_path / "m_ours.csv")
    assert a.fps == b.fps == 30.0 and a.n_frames == b.n_frames == 120
    np.testing.assert_allclose(a.values, b.values, atol=2e-6)
    jaw_a, jaw_b = a.motor("jaw_open"), b.motor("jaw_open")
    assert jaw_a.std() > 0.05 and np.corrcoef(jaw_a, jaw_b)[0, 1] > 0.9999


def test_livelink_rate_given_on_the_command_line(tmp_path, capsys):
    from singingbot.cli import main

    w, pose = sung_weights(20, 30)  # 0.67 s inside one second: the rate cannot be inferred
    take = llf_take(tmp_path / "take.csv", w, pose, 30, 30, start_frame=2)
    assert main(["map", str(take), "-o", str(tmp_path / "m.csv")]) == 0
    err = capsys.readouterr().err.splitlines()
    assert err[0] == (
        f"{take}: Live Link Face timecode at 60 fps (assumed: the take does not cross a second boundary, "
        "pass --timecode-fps to set it); 20 rows, 0.33 s at 60 fps"
    )
    assert main(["map", str(take), "-o", str(tmp_path / "m.csv"), "--timecode-fps", "30"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert err[0] == f"{take}: Live Link Face timecode at 30 fps (given); 20 rows, 0.67 s at 30 fps"
    assert main(["map", str(take), "-o", str(tmp_path / "m.csv"), "--timecode-fps", "20"]) == 2
    assert capsys.readouterr().err == (
        f"singingbot map: error: {take}: column 'Timecode': frame number 21 does not exist at the given "
        "timecode rate 20 fps (frames run 0-19)\n"
    )
