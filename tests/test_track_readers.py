"""Track readers are plug-ins: one file each in singingbot/tracks/readers/ (or an entry point), found by header."""

import numpy as np
import pytest
from plugin_support import plugin_distribution, plugin_file
from test_sources_livelink import livelink_csv

from singingbot.errors import TrackFormatError
from singingbot.tracks import read_blendshape_csv
from singingbot.tracks.csv_io import BLENDSHAPE_READERS, blendshape_reader_for
from singingbot.vocabulary import ARKIT_NAMES

TOY_READER = '''"""Toy format: frame number, then the 52 ARKit weights, at 10 fps."""

import numpy as np

from singingbot.tracks.csv_cells import to_float
from singingbot.tracks.track_reader import BlendshapeReader, make_blendshape_track


def matches(header):
    return header[:1] == ["toy_frame"]


def read(table, options):
    data = to_float(table.path, table.header, table.rows, first_col=1)
    meta = {"source": str(table.path), "layout": "toy"}
    pose = np.zeros((len(data), 3))
    return make_blendshape_track(table.path, data, pose, fps=options.fps or 10.0, confidence=None, meta=meta)


PLUGIN = BlendshapeReader(matches=matches, read=read)
'''


def _toy_csv(path, n=5):
    weights = np.linspace(0, 1, n * 52).reshape(n, 52)
    lines = [",".join(("toy_frame",) + ARKIT_NAMES)]
    lines += [",".join([str(i), *(f"{w:.6f}" for w in row)]) for i, row in enumerate(weights)]
    path.write_text("\n".join(lines) + "\n")
    return path, weights


def test_builtin_readers_are_listed_with_their_help():
    assert BLENDSHAPE_READERS.names()[:1] == ("blendshape_csv",)
    assert "livelink" in BLENDSHAPE_READERS.names()
    assert BLENDSHAPE_READERS.entry("livelink").summary.startswith("Live Link Face:")


def test_each_header_goes_to_its_reader(tmp_path):
    header = read_blendshape_csv(livelink_csv(tmp_path / "l.csv", n=4), quiet=True).metadata["layout"]
    assert header == "livelink"
    assert blendshape_reader_for(["Timecode", "BlendshapeCount"]) is BLENDSHAPE_READERS.load("livelink")
    # a header nobody recognises is our layout's, and its message says what is missing
    assert blendshape_reader_for(["when", "what"]) is BLENDSHAPE_READERS.load("blendshape_csv")


def test_a_new_reader_file_in_the_plugin_folder_is_picked_up(tmp_path):
    path, weights = _toy_csv(tmp_path / "t.csv")
    with pytest.raises(TrackFormatError, match="missing column"):
        read_blendshape_csv(path)
    with plugin_file(BLENDSHAPE_READERS, "toy", TOY_READER, tmp_path / "more_readers"):
        assert "toy" in BLENDSHAPE_READERS.names()
        assert BLENDSHAPE_READERS.entry("toy").summary == (
            "Toy format: frame number, then the 52 ARKit weights, at 10 fps."
        )
        track = read_blendshape_csv(path)
    assert track.metadata["layout"] == "toy" and track.fps == 10.0
    np.testing.assert_allclose(track.weights, weights, atol=1e-6)


def test_an_entry_point_reader_is_picked_up(tmp_path):
    path, weights = _toy_csv(tmp_path / "t.csv", n=3)
    with plugin_distribution(
        BLENDSHAPE_READERS, "toy", TOY_READER, tmp_path, module="toy_reader", distribution="toy-reader"
    ):
        assert BLENDSHAPE_READERS.entry("toy").origin == "toy-reader"
        track = read_blendshape_csv(path, fps=20.0)
    assert track.metadata["layout"] == "toy" and track.fps == 20.0 and track.n_frames == 3
    np.testing.assert_allclose(track.weights, weights, atol=1e-6)
