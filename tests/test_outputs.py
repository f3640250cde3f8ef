"""singingbot.io.outputs: checks before the work, temporary name + rename, cleanup on any exception."""

import os

import numpy as np
import pytest

from singingbot.io.outputs import (
    TEMP_MARK,
    AtomicFile,
    OutputPathError,
    atomic_output,
    check_output,
    check_outputs,
    temp_path,
    write_text,
)
from singingbot.io.video import Mp4Writer, video_info


def _names(folder):
    return sorted(p.name for p in folder.iterdir())


def test_commit_replaces_and_leaves_no_temporary(tmp_path):
    out = tmp_path / "a.json"
    out.write_text("old")
    with atomic_output(out) as tmp:
        assert tmp.parent == tmp_path and tmp.suffix == ".json" and TEMP_MARK in tmp.name
        assert tmp.name.startswith(".a.tmp-")
        tmp.write_text("new")
        assert out.read_text() == "old"  # not visible before the body completes
    assert out.read_text() == "new" and _names(tmp_path) == ["a.json"]


@pytest.mark.parametrize("exc", [RuntimeError("boom"), KeyboardInterrupt()])
def test_exception_keeps_old_file_and_removes_temporary(tmp_path, exc):
    out = tmp_path / "a.csv"
    out.write_text("old")
    with pytest.raises(type(exc)), atomic_output(out) as tmp:
        tmp.write_text("half")
        raise exc
    assert out.read_text() == "old" and _names(tmp_path) == ["a.csv"]


def test_oserror_while_writing_is_one_line_naming_the_path(tmp_path):
    out = tmp_path / "a.csv"
    with pytest.raises(OutputPathError, match=r"a\.csv: cannot write \(disk full\)"), atomic_output(out):
        raise OSError(28, "disk full")
    assert _names(tmp_path) == []


def test_atomic_file_creates_missing_folders_and_write_text(tmp_path):
    out = tmp_path / "x" / "y" / "r.txt"
    assert write_text(out, "hi\n") == out and out.read_text() == "hi\n"
    f = AtomicFile(tmp_path / "z.bin")
    f.tmp.write_bytes(b"1")
    f.discard()
    assert not (tmp_path / "z.bin").exists() and not f.tmp.exists()


def test_temp_names_are_fresh_and_keep_the_suffix(tmp_path):
    names = {temp_path(tmp_path / "v.mp4").name for _ in range(50)}
    assert len(names) == 50 and all(n.endswith(".mp4") and n.startswith(".v.tmp-") for n in names)


def test_same_file_as_an_input_is_refused(tmp_path):
    src = tmp_path / "t.csv"
    src.write_text("x")
    os.link(src, tmp_path / "hard.csv")
    (tmp_path / "sym.csv").symlink_to(src)
    (tmp_path / "sub").mkdir()
    for alias in (src, tmp_path / "hard.csv", tmp_path / "sym.csv", tmp_path / "sub" / ".." / "t.csv"):
        with pytest.raises(OutputPathError, match=r"-o/--output is also the input TRACK; refusing to write over it"):
            check_output(alias, inputs={"TRACK": src})
    check_output(tmp_path / "other.csv", inputs={"TRACK": src, "--config": None})


def test_two_outputs_naming_one_file(tmp_path):
    with pytest.raises(OutputPathError, match=r"x\.csv: --b is also given as --a; name two different files"):
        check_outputs({"--a": tmp_path / "x.csv", "--skip": None, "--b": tmp_path / "x.csv"})


def test_folders_that_cannot_hold_the_output(tmp_path):
    (tmp_path / "f").write_text("file")
    (tmp_path / "d").mkdir()
    with pytest.raises(OutputPathError, match=rf"f/a/o\.csv: -o: {tmp_path / 'f'} is not a folder$"):
        check_output(tmp_path / "f" / "a" / "o.csv", option="-o")
    with pytest.raises(OutputPathError, match=r"d: -o is a folder; expected a file name"):
        check_output(tmp_path / "d", option="-o")
    with pytest.raises(OutputPathError, match=r"f: --out: expected a folder, found a file"):
        check_output(tmp_path / "f", option="--out", folder=True)
    with pytest.raises(OutputPathError, match=r"cannot write in parent folder /proc \(files cannot be created there\)"):
        check_output("/proc/no-such/o.csv", option="-o")
    check_output(tmp_path / "d", folder=True)
    check_output(tmp_path / "new" / "deeper" / "o.csv")
    assert _names(tmp_path) == ["d", "f"]  # checking creates nothing (the probe file is removed)


def test_mp4_writer_interrupted_keeps_the_old_video(tmp_path):
    out = tmp_path / "v.mp4"
    with Mp4Writer(out, 10, 32, 32) as w:
        for _ in range(4):
            w.write(np.zeros((32, 32, 3), np.uint8))
    old = out.read_bytes()
    with pytest.raises(KeyboardInterrupt), Mp4Writer(out, 10, 32, 32) as w:
        for _ in range(20):
            w.write(np.full((32, 32, 3), 200, np.uint8))
        raise KeyboardInterrupt
    assert out.read_bytes() == old and _names(tmp_path) == ["v.mp4"]
    assert video_info(out).n_frames == 4


def test_suffix_checks_come_first_with_one_message_per_kind(tmp_path):
    src = tmp_path / "song.wav"
    src.write_bytes(b"x")
    with pytest.raises(OutputPathError) as exc:
        check_output(tmp_path / "r.avi", option="-o/--output", suffix=".mp4")
    assert str(exc.value) == f"{tmp_path / 'r.avi'}: -o/--output: expected a .mp4 file name"
    with pytest.raises(OutputPathError) as exc:
        check_output(tmp_path / "p.jpg", option="--plot", suffix=(".png", ".pdf", ".svg"))
    assert str(exc.value) == f"{tmp_path / 'p.jpg'}: --plot: expected a .png/.pdf/.svg file name"
    assert check_output(tmp_path / "R.MP4", suffix=".mp4") == tmp_path / "R.MP4"  # case-insensitive
    # every suffix is checked before any other rule: the wrong --rrd name wins over -o being the input
    with pytest.raises(OutputPathError) as exc:
        check_outputs(
            {"-o/--output": src, "--rrd": tmp_path / "t.txt"},
            inputs={"SONG": src},
            suffixes={"-o/--output": ".wav", "--rrd": ".rrd"},
        )
    assert str(exc.value) == f"{tmp_path / 't.txt'}: --rrd: expected a .rrd file name"
    with pytest.raises(OutputPathError) as exc:
        check_outputs({"-o/--output": src}, inputs={"SONG": src}, suffixes={"-o/--output": ".wav"})
    assert str(exc.value) == f"{src}: -o/--output is also the input SONG; refusing to write over it"
    check_outputs({"--rrd": None}, suffixes={"--rrd": ".rrd"})  # an option not given is skipped
