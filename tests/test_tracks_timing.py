"""Track CSV readers keep the song's timing and explain what they cannot read.

A row at time t is song time t: a track starting at 2.0 s keeps its offset (the frames before it hold
its first row) through ``map`` and ``play``; clear one-line messages for duplicated columns, a
semicolon-separated file and an epoch-like time column.
"""

import argparse

import numpy as np
import pytest

from singingbot.cli import main
from singingbot.errors import TrackFormatError
from singingbot.motor_layout import default_layout, load_motor_layout
from singingbot.tracks import read_blendshape_csv, read_motor_csv, write_blendshape_csv
from singingbot.tracks.csv_io import BLENDSHAPE_COLUMNS, motor_columns
from singingbot.vocabulary import ARKIT_INDEX

FPS = 30.0
JAW = ARKIT_INDEX["jawOpen"] + 1  # column of jawOpen in our layout


def offset_track(path, start=2.0, n=60, jaw_at=3.0):
    """Our layout, times start + i / 30; jawOpen 0.1 until song time ``jaw_at``, then 0.9."""
    rows = []
    for i in range(n):
        t = start + i / FPS
        row = [0.0] * len(BLENDSHAPE_COLUMNS)
        row[0] = t
        row[JAW] = 0.9 if t >= jaw_at - 1e-9 else 0.1
        rows.append(row)
    np.savetxt(path, np.array(rows), delimiter=",", header=",".join(BLENDSHAPE_COLUMNS), comments="", fmt="%.6f")
    return path


def test_a_track_starting_at_2s_keeps_its_song_time(tmp_path, capsys):
    path = offset_track(tmp_path / "late.csv")
    track = read_blendshape_csv(path)
    assert capsys.readouterr().err == (
        f"{path}: time starts at 2.000 s; kept as song time (frames 0-59 hold the first row)\n"
    )
    jaw = track.channel("jawOpen")
    assert track.fps == FPS and track.n_frames == 120 and track.metadata["lead_frames"] == 60
    np.testing.assert_allclose(jaw[:90], 0.1)  # 0-2 s: the first row held; 2-3 s: the rows
    np.testing.assert_allclose(jaw[90:], 0.9)  # the step at song time 3.0 s is at frame 90
    # written back, the time column starts at 0 and the step stays at 3.0 s
    write_blendshape_csv(track, tmp_path / "back.csv")
    data = np.loadtxt(tmp_path / "back.csv", delimiter=",", skiprows=1)
    assert data[0, 0] == 0.0 and data[np.argmax(data[:, JAW] > 0.5), 0] == pytest.approx(3.0)
    again = read_blendshape_csv(tmp_path / "back.csv", quiet=True)
    np.testing.assert_allclose(again.weights, track.weights, atol=1e-6)


def test_offset_survives_map(tmp_path, capsys):
    """``map`` of the late track: the jaw motor starts moving at song time 3.0 s (frame 90), not 1.0 s."""
    path = offset_track(tmp_path / "late.csv")
    out = tmp_path / "m.csv"
    assert main(["map", str(path), "-o", str(out), "--no-smooth", "--no-latency-compensation", "--quiet"]) == 0
    jaw = read_motor_csv(out).motor("jaw_open")
    assert len(jaw) == 120
    moving = np.flatnonzero(np.abs(np.diff(jaw)) > 1e-4) + 1
    assert moving[moving > 20][0] == 90  # after the ramp from rest to the first row, the step at 3.0 s
    assert jaw[100] > jaw[80] + 0.1


def test_offset_motor_track_reaches_play_at_its_song_time(tmp_path):
    """``play --motors`` with a motor CSV whose time starts at 1.0 s: frame 30 is its first row."""
    from singingbot.sim.cli import source_tracks

    rest = load_motor_layout().rest
    values = np.repeat(rest[None], 15, axis=0)
    values[5:, default_layout().motor_index["jaw_open"]] = 0.5
    times = 1.0 + np.arange(15) / FPS
    np.savetxt(
        tmp_path / "m.csv", np.column_stack([times, values]), delimiter=",",
        header=",".join(motor_columns()), comments="", fmt="%.6f",
    )  # fmt: skip
    args = argparse.Namespace(motors=tmp_path / "m.csv", quiet=True)
    motors, _ = source_tracks(args)
    jaw = motors.motor("jaw_open")
    assert motors.n_frames == 45 and motors.metadata["lead_frames"] == 30
    np.testing.assert_allclose(jaw[:35], rest[default_layout().motor_index["jaw_open"]])
    np.testing.assert_allclose(jaw[35:], 0.5)


def test_rows_before_time_0_are_dropped_and_said(tmp_path, capsys):
    path = offset_track(tmp_path / "early.csv", start=-0.5, n=45, jaw_at=0.5)
    track = read_blendshape_csv(path)
    assert capsys.readouterr().err == f"{path}: time starts at -0.500 s; 15 row(s) before song time 0 dropped\n"
    jaw = track.channel("jawOpen")
    assert track.n_frames == 30 and np.argmax(jaw > 0.5) == 15  # the step at 0.5 s


def test_off_grid_offset_is_resampled_onto_song_frames(tmp_path, capsys):
    start = 0.5 + 0.5 / FPS  # half a frame off the grid
    path = offset_track(tmp_path / "odd.csv", start=start, n=30, jaw_at=start + 10 / FPS)
    track = read_blendshape_csv(path, quiet=True)
    assert capsys.readouterr().err == ""
    assert track.metadata["resampled_from_nonuniform"] and track.metadata["lead_frames"] == 16
    # rows at 0.5167 .. 1.4833 s -> song frames 0 .. 44; the step between rows 9 and 10 lands halfway
    jaw = track.channel("jawOpen")
    assert track.n_frames == 45
    np.testing.assert_allclose(jaw[:25], 0.1)
    assert jaw[25] == pytest.approx(0.5, abs=1e-4)
    np.testing.assert_allclose(jaw[26:], 0.9)


def test_epoch_like_time_is_refused(tmp_path):
    path = offset_track(tmp_path / "epoch.csv", start=1.7e9, n=3)
    with pytest.raises(TrackFormatError) as err:
        read_blendshape_csv(path)
    assert str(err.value) == (
        f"{path}: row 2, column 'time': the track starts at 1.7e+09 s, more than 3600 s into the song; "
        "the time column is song time in seconds (shift it to start near 0)"
    )


# --- messages -------------------------------------------------------------------------------------------------------


def test_duplicated_column_is_named(tmp_path, capsys):
    cols = list(BLENDSHAPE_COLUMNS) + ["jawOpen"]
    (tmp_path / "d.csv").write_text(",".join(cols) + "\n" + ",".join(["0"] * len(cols)) + "\n")
    assert main(["map", str(tmp_path / "d.csv"), "-o", str(tmp_path / "m.csv")]) == 2
    assert capsys.readouterr().err == (
        f"singingbot map: error: {tmp_path / 'd.csv'}: duplicated column 'jawOpen' (columns 19 and 57); "
        "each column may appear once\n"
    )


def test_semicolon_csv_gets_a_short_delimiter_hint(tmp_path, capsys):
    cols = list(BLENDSHAPE_COLUMNS)
    (tmp_path / "s.csv").write_text(";".join(cols) + "\n" + ";".join(["0"] * len(cols)) + "\n")
    assert main(["map", str(tmp_path / "s.csv"), "-o", str(tmp_path / "m.csv")]) == 2
    err = capsys.readouterr().err
    assert err == (
        f"singingbot map: error: {tmp_path / 's.csv'}: the header is one column of semicolon-separated names; "
        "this reader needs comma-separated values (save the file with ',' as the delimiter)\n"
    )
    assert len(err) < 250


def test_long_unexpected_names_are_shortened(tmp_path):
    cols = list(BLENDSHAPE_COLUMNS) + ["x" * 500]
    (tmp_path / "l.csv").write_text(",".join(cols) + "\n" + ",".join(["0"] * len(cols)) + "\n")
    with pytest.raises(TrackFormatError) as err:
        read_blendshape_csv(tmp_path / "l.csv")
    assert f"unexpected column(s) {'x' * 37}...;" in str(err.value) and len(str(err.value)) < 200 + len(str(tmp_path))
