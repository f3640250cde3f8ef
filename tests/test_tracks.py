import numpy as np
import pytest

from singingbot.errors import InvalidTrackError, TrackFormatError
from singingbot.motor_layout import default_layout
from singingbot.tracks import (
    BlendshapeTrack,
    MotorTrack,
    read_blendshape_csv,
    read_motor_csv,
    write_blendshape_csv,
    write_motor_csv,
)
from singingbot.tracks.csv_io import BLENDSHAPE_COLUMNS
from singingbot.vocabulary import ARKIT_INDEX, ARKIT_NAMES


def _track(n=40, fps=30.0, seed=0, confidence=False):
    rng = np.random.default_rng(seed)
    conf = rng.random(n) if confidence else None
    return BlendshapeTrack(rng.random((n, 52)), rng.normal(0, 0.1, (n, 3)), fps, conf)


def test_blendshape_csv_round_trip(tmp_path):
    track = _track(confidence=True)
    write_blendshape_csv(track, tmp_path / "t.csv")
    back = read_blendshape_csv(tmp_path / "t.csv")
    assert back.fps == 30.0 and back.n_frames == 40
    np.testing.assert_allclose(back.weights, track.weights, atol=1e-6)
    np.testing.assert_allclose(back.head_pose, track.head_pose, atol=1e-6)
    np.testing.assert_allclose(back.confidence, track.confidence, atol=1e-6)
    header = (tmp_path / "t.csv").read_text().splitlines()[0].split(",")
    assert header[:2] == ["time", "eyeBlinkLeft"] and header[-4:] == [
        "head_pitch",
        "head_yaw",
        "head_roll",
        "confidence",
    ]


def test_motor_csv_round_trip_at_25_fps(tmp_path):
    values = np.random.default_rng(1).random((25, 32))
    write_motor_csv(MotorTrack(values, 25.0), tmp_path / "m.csv")
    back = read_motor_csv(tmp_path / "m.csv")
    assert back.fps == 25.0
    np.testing.assert_allclose(back.values, values, atol=1e-6)
    assert (tmp_path / "m.csv").read_text().splitlines()[0] == "time," + ",".join(default_layout().motor_names)


def test_validation_messages():
    with pytest.raises(InvalidTrackError, match=r"expected shape \(T, 52\), got \(4, 51\)"):
        BlendshapeTrack(np.zeros((4, 51)), np.zeros((4, 3)), 30)
    w = np.zeros((4, 52))
    w[2, ARKIT_INDEX["jawOpen"]] = np.nan
    with pytest.raises(InvalidTrackError, match="non-finite value nan at frame 2, column 'jawOpen'"):
        BlendshapeTrack(w, np.zeros((4, 3)), 30)
    with pytest.raises(InvalidTrackError, match=r"value 1.5 at frame 0, column 'neck_roll' is outside \[0, 1\]"):
        MotorTrack(np.pad(np.full((1, 1), 1.5), ((0, 0), (31, 0))), 30)
    with pytest.raises(InvalidTrackError, match="fps must be a positive number, got 0.0"):
        MotorTrack(np.zeros((2, 32)), 0)
    with pytest.raises(InvalidTrackError, match="head_pose has 3 frames but weights have 4"):
        BlendshapeTrack(np.zeros((4, 52)), np.zeros((3, 3)), 30)


def test_resampling_keeps_duration_and_is_linear():
    t = np.arange(30) / 30.0
    w = np.zeros((30, 52))
    w[:, 0] = t / t[-1]
    track = BlendshapeTrack(w, np.zeros((30, 3)), 30.0)
    r = track.resampled(25.0)
    assert r.n_frames == 25 and r.duration == pytest.approx(track.duration)
    expected = np.clip(r.times / t[-1], 0, 1)
    np.testing.assert_allclose(r.weights[:, 0], expected, atol=1e-12)


def _write_rows(path, header, rows):
    path.write_text("\n".join([",".join(header)] + [",".join(str(c) for c in r) for r in rows]) + "\n")


def test_csv_column_errors(tmp_path):
    cols = list(BLENDSHAPE_COLUMNS)
    row = [0.0] * len(cols)
    bad = cols.copy()
    bad[18] = "jawOpne"
    _write_rows(tmp_path / "a.csv", bad, [row])
    with pytest.raises(TrackFormatError) as err:
        read_blendshape_csv(tmp_path / "a.csv")
    assert str(err.value) == (
        f"{tmp_path / 'a.csv'}: missing column(s) jawOpen; unexpected column(s) jawOpne; "
        "expected header 'time,eyeBlinkLeft,...,head_roll'"
    )
    _write_rows(tmp_path / "b.csv", cols[:-1], [row[:-1]])
    with pytest.raises(TrackFormatError, match="missing column\\(s\\) head_roll"):
        read_blendshape_csv(tmp_path / "b.csv")
    _write_rows(tmp_path / "c.csv", cols + ["extra"], [row + [0]])
    with pytest.raises(TrackFormatError, match="unexpected column\\(s\\) extra"):
        read_blendshape_csv(tmp_path / "c.csv")


def test_csv_cell_errors_name_row_and_column(tmp_path):
    cols = list(BLENDSHAPE_COLUMNS)
    rows = [[i / 30] + [0.0] * 55 for i in range(3)]
    rows[1][18] = "nan"
    _write_rows(tmp_path / "n.csv", cols, rows)
    with pytest.raises(TrackFormatError) as err:
        read_blendshape_csv(tmp_path / "n.csv")
    assert str(err.value) == f"{tmp_path / 'n.csv'}: row 3, column 'jawOpen': value is nan, expected a finite number"
    rows[1][18] = "abc"
    _write_rows(tmp_path / "s.csv", cols, rows)
    with pytest.raises(TrackFormatError, match="row 3, column 'jawOpen': expected a number, got 'abc'"):
        read_blendshape_csv(tmp_path / "s.csv")
    rows[1][18] = 0.0
    rows[2][0] = 0.0
    _write_rows(tmp_path / "t.csv", cols, rows)
    with pytest.raises(TrackFormatError, match="row 4, column 'time': time 0.0 does not increase after 0.0333"):
        read_blendshape_csv(tmp_path / "t.csv")
    (tmp_path / "e.csv").write_text("")
    with pytest.raises(TrackFormatError, match="empty file"):
        read_blendshape_csv(tmp_path / "e.csv")


def test_out_of_range_weight_in_csv_is_named(tmp_path):
    cols = list(BLENDSHAPE_COLUMNS)
    rows = [[0.0] + [0.0] * 55]
    rows[0][18] = 1.7
    _write_rows(tmp_path / "r.csv", cols, rows)
    with pytest.raises(InvalidTrackError, match=r"r.csv: row 2, column 'jawOpen': value 1.7 is outside \[0, 1\]$"):
        read_blendshape_csv(tmp_path / "r.csv")


def test_nonuniform_time_is_resampled(tmp_path):
    times = np.array([0.0, 0.1, 0.2, 0.35, 0.4])
    cols = list(BLENDSHAPE_COLUMNS)
    rows = [[t] + [t] * 52 + [0, 0, 0] for t in times]
    _write_rows(tmp_path / "u.csv", cols, rows)
    track = read_blendshape_csv(tmp_path / "u.csv")
    assert track.fps == pytest.approx(10.0) and track.metadata["resampled_from_nonuniform"]
    np.testing.assert_allclose(track.channel("jawOpen"), [0.0, 0.1, 0.2, 0.3, 0.4], atol=1e-9)


def test_live_link_face_layout(tmp_path):
    names = [n[0].upper() + n[1:] for n in ARKIT_NAMES]
    header = ["Timecode", "BlendShapeCount"] + names + ["HeadYaw", "HeadPitch", "HeadRoll", "LeftEyeYaw"]
    rows = []
    for f in range(6):
        vals = [0.0] * 52
        vals[ARKIT_INDEX["jawOpen"]] = f / 10
        rows.append([f"10:20:30:{f:02d}.000", 61] + vals + [0.1, 0.2, 0.3, 0.0])
    _write_rows(tmp_path / "llf.csv", header, rows)
    track = read_blendshape_csv(tmp_path / "llf.csv")
    assert track.fps == pytest.approx(60.0) and track.metadata["layout"] == "livelink"
    np.testing.assert_allclose(track.channel("jawOpen"), np.arange(6) / 10)
    np.testing.assert_allclose(track.head_pose[0], [0.2, 0.1, 0.3])  # pitch, yaw, roll
    _write_rows(tmp_path / "bad.csv", header[:5], [r[:5] for r in rows])
    with pytest.raises(
        TrackFormatError, match="Live Link Face CSV is missing column\\(s\\) EyeLookOutLeft, EyeLookUpLeft"
    ):
        read_blendshape_csv(tmp_path / "bad.csv")


def test_the_other_track_layout_is_named(tmp_path):
    write_blendshape_csv(BlendshapeTrack(np.zeros((2, 52)), np.zeros((2, 3)), 30.0), tmp_path / "b.csv")
    with pytest.raises(TrackFormatError) as err:
        read_motor_csv(tmp_path / "b.csv")
    assert (
        str(err.value)
        == f"{tmp_path / 'b.csv'}: this is a BlendshapeTrack CSV; expected a MotorTrack CSV ('time,brow_inner_up_l,...')"
    )
    write_motor_csv(MotorTrack(np.zeros((2, 32)), 30.0), tmp_path / "m.csv")
    with pytest.raises(TrackFormatError, match="this is a MotorTrack CSV; expected a BlendshapeTrack CSV"):
        read_blendshape_csv(tmp_path / "m.csv")
