"""The choice of a face source: one file per kind in sources/kinds, one exclusive option each, the driver by default."""

import argparse

import numpy as np
import pytest

from singingbot.motor_layout import default_layout
from singingbot.sources.selection import SOURCES, add_source_arguments, chosen_source, read_source, source_tracks
from singingbot.tracks import BlendshapeTrack, MotorTrack, write_blendshape_csv, write_motor_csv
from singingbot.vocabulary import ARKIT_NAMES


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="x")
    p.add_argument("song")
    add_source_arguments(p, helps={"motors": "motors played here"})
    return p


def test_every_kind_is_a_file_and_lists_its_help_without_import():
    assert SOURCES.names() == ("video", "track", "motors", "audio")
    assert [e.module for e in SOURCES.entries()] == [f"singingbot.sources.kinds.{n}" for n in SOURCES.names()]
    assert SOURCES.help_text() == (
        "video: a face video (avatar) to extract blendshapes from; track: a BlendshapeTrack CSV (ours or Live Link "
        "Face); motors: a MotorTrack CSV, played as is; audio: the song alone: the audio-only driver (when no other "
        "source is given)"
    )


def test_each_flag_picks_its_kind_and_none_picks_the_driver():
    p = _parser()
    assert chosen_source(p.parse_args(["s.wav"])) == "audio"
    assert chosen_source(p.parse_args(["s.wav", "--video", "v.mp4"])) == "video"
    assert chosen_source(p.parse_args(["s.wav", "--track", "t.csv", "--timecode-fps", "60"])) == "track"
    assert chosen_source(p.parse_args(["s.wav", "--motors", "m.csv"])) == "motors"
    assert "motors played here" in p.format_help()


def test_the_flags_exclude_one_another(capsys):
    with pytest.raises(SystemExit) as exc:
        _parser().parse_args(["s.wav", "--video", "v.mp4", "--motors", "m.csv"])
    assert exc.value.code == 2
    assert "argument --motors: not allowed with argument --video" in capsys.readouterr().err


def test_a_motor_csv_is_returned_as_is(tmp_path):
    rest = default_layout().rest
    values = np.repeat(rest[None], 6, axis=0)
    values[3:, default_layout().motor_index["jaw_open"]] = 0.9
    write_motor_csv(MotorTrack(values, 30.0), tmp_path / "m.csv")
    args = _parser().parse_args([str(tmp_path / "s.wav"), "--motors", str(tmp_path / "m.csv")])
    args.quiet = True
    motors, track = source_tracks(args)
    assert track is None
    np.testing.assert_allclose(motors.values, values, atol=1e-6)


def test_a_blendshape_csv_is_resampled_and_retargeted(tmp_path):
    from singingbot.mapping import retarget

    weights = np.zeros((10, 52))
    weights[5:, ARKIT_NAMES.index("jawOpen")] = 0.8  # from frame 5
    write_blendshape_csv(BlendshapeTrack(weights, np.zeros((10, 3)), 10.0), tmp_path / "t.csv")
    args = _parser().parse_args([str(tmp_path / "s.wav"), "--track", str(tmp_path / "t.csv")])
    args.fps, args.quiet, args.mapping, args.no_latency_compensation = 20.0, True, None, True
    source = read_source(args, fps=args.fps)
    assert isinstance(source, BlendshapeTrack) and source.fps == 10.0
    motors, track = source_tracks(args)
    assert track.fps == 20.0 and track.n_frames == 20
    np.testing.assert_array_equal(motors.values, retarget(track, compensate_latency=False).values)
