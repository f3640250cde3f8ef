"""Face Cap text exports (``info`` / ``bs`` / ``k`` lines), written here in that layout: read by name, times in
ms, head rotation in degrees; every malformed file refused with one line naming the row."""

import numpy as np
import pytest

from singingbot.errors import InvalidTrackError, TrackFormatError
from singingbot.tracks import read_blendshape_csv
from singingbot.tracks.csv_io import BLENDSHAPE_READERS, blendshape_reader_for
from singingbot.tracks.readers.facecap import facecap_name
from singingbot.vocabulary import ARKIT_NAMES


def _short(name: str) -> str:
    return name.replace("Left", "_L").replace("Right", "_R")


def facecap_txt(path, *, n=30, fps=30.0, order=None, start_ms=0.0):
    """A Face Cap export of ``n`` frames: weight of name j at frame i = (i + j) % 10 / 10; head rotation
    (10, -20, 5) degrees + i; returns the path."""
    order = list(range(52)) if order is None else order
    names = [_short(ARKIT_NAMES[j]) for j in order]
    lines = ["info,version,1.4,fps,30", "bs," + ",".join(names)]
    for i in range(n):
        t = start_ms + 1000.0 * i / fps
        head = [0.1, 0.2, 0.3, 10 + i, -20 + i, 5 + i, 1.5, -2.0, 1.5, -2.0]
        weights = [(i + j) % 10 / 10 for j in order]
        lines.append("k," + ",".join(f"{v:g}" for v in [round(t), *head, *weights]))
    path.write_text("\n".join(lines) + "\n")
    return path


def test_names_map_to_arkit():
    assert facecap_name("eyeBlink_L") == "eyeBlinkLeft"
    assert facecap_name("mouthSmile_R") == "mouthSmileRight"
    assert facecap_name("jawOpen") == "jawOpen"
    assert {facecap_name(_short(n)) for n in ARKIT_NAMES} == set(ARKIT_NAMES)


def test_reader_is_picked_by_the_first_line():
    assert "facecap" in BLENDSHAPE_READERS.names()
    assert blendshape_reader_for(["info", "version"]) is BLENDSHAPE_READERS.load("facecap")
    assert blendshape_reader_for(["bs", "eyeBlink_L"]) is BLENDSHAPE_READERS.load("facecap")
    assert BLENDSHAPE_READERS.entry("facecap").summary.startswith("Face Cap (Bannaflak)")


def test_weights_by_name_time_in_ms_head_in_degrees(tmp_path, capsys):
    rng = np.random.default_rng(0)
    order = list(rng.permutation(52))  # the file's order is its own: read by name
    track = read_blendshape_csv(facecap_txt(tmp_path / "take.txt", n=30, fps=25.0, order=order))
    assert track.fps == pytest.approx(25.0) and track.n_frames == 30
    i = np.arange(30)[:, None]
    want = (i + np.arange(52)[None, :]) % 10 / 10
    np.testing.assert_allclose(track.weights, want, atol=1e-9)
    np.testing.assert_allclose(np.degrees(track.head_pose[:, 0]), 10 + np.arange(30), atol=1e-9)  # pitch = x
    np.testing.assert_allclose(np.degrees(track.head_pose[:, 1]), -20 + np.arange(30), atol=1e-9)  # yaw = y
    np.testing.assert_allclose(np.degrees(track.head_pose[:, 2]), 5 + np.arange(30), atol=1e-9)  # roll = z
    assert track.metadata["layout"] == "facecap"
    assert capsys.readouterr().err.strip() == f"{tmp_path / 'take.txt'}: Face Cap export; 30 frames, 1.20 s at 25 fps"


@pytest.mark.parametrize("fps", [30.0, 60.0])
def test_without_info_line_whole_ms_at_30_and_60_fps(tmp_path, fps):
    """Whole-ms times (30 fps: 0, 33, 67, ...) are that rate's frames, not a 29.99 fps track."""
    path = facecap_txt(tmp_path / "t.txt", n=int(2 * fps), fps=fps)
    path.write_text("\n".join(path.read_text().splitlines()[1:]) + "\n")
    track = read_blendshape_csv(path, quiet=True)
    assert track.fps == fps and track.n_frames == int(2 * fps)
    assert track.duration == pytest.approx(2.0)
    i = np.arange(track.n_frames)[:, None]
    np.testing.assert_allclose(track.weights, (i + np.arange(52)[None, :]) % 10 / 10, atol=0.03)  # 0.5 ms rounding


def _edit(path, row, new):
    lines = path.read_text().splitlines()
    lines[row - 1] = new(lines[row - 1])
    path.write_text("\n".join(lines) + "\n")
    return path


def _cell(line, j, value):
    cells = line.split(",")
    cells[j] = value
    return ",".join(cells)


@pytest.mark.parametrize(
    ("damage", "error", "message"),
    [
        (
            lambda p: _edit(p, 2, lambda s: "info,again"),
            TrackFormatError,
            "Face Cap file has no 'bs' line; expected one naming its blendshapes",
        ),
        (
            lambda p: _edit(p, 2, lambda s: s.replace(",jawOpen", ",jaw")),
            TrackFormatError,
            "row 2: Face Cap 'bs' line is missing blendshape(s) jawOpen",
        ),
        (
            lambda p: _edit(p, 5, lambda s: s + ",0.5"),
            TrackFormatError,
            "row 5 has 65 cells, expected 64 (k, time, head position and rotation, eye angles and the 52 weights the 'bs' line names)",
        ),
        (
            lambda p: _edit(p, 6, lambda s: _cell(s, 1, "x")),
            TrackFormatError,
            "row 6, column 'time_ms': expected a number, got 'x'",
        ),
        (
            lambda p: _edit(p, 7, lambda s: _cell(s, 12, "nan")),
            TrackFormatError,
            "row 7, column 'eyeBlink_L': value is nan, expected a finite number",
        ),
        (
            lambda p: _edit(p, 8, lambda s: _cell(s, 13, "1.5")),
            InvalidTrackError,
            "row 8, column 'eyeLookDown_L': value 1.5 is outside [0, 1]",
        ),
        (
            lambda p: _edit(p, 9, lambda s: "frame," + s[2:]),
            TrackFormatError,
            "row 9: expected a line starting info, bs or k, got 'frame'",
        ),
    ],
)
def test_malformed_files_one_line(tmp_path, damage, error, message):
    path = damage(facecap_txt(tmp_path / "bad.txt", n=12))
    with pytest.raises(error) as info:
        read_blendshape_csv(path, quiet=True)
    assert str(info.value) == f"{path}: {message}"


def test_no_frames_and_times_that_go_back(tmp_path):
    path = facecap_txt(tmp_path / "empty.txt", n=1)
    path.write_text("\n".join(path.read_text().splitlines()[:2]) + "\n")
    with pytest.raises(TrackFormatError) as info:
        read_blendshape_csv(path, quiet=True)
    assert str(info.value) == f"{path}: Face Cap file has no 'k' (frame) line"
    path = _edit(facecap_txt(tmp_path / "back.txt", n=12), 6, lambda s: _cell(s, 1, "0"))
    with pytest.raises(TrackFormatError, match=r"back.txt: .*does not increase"):
        read_blendshape_csv(path, quiet=True)
