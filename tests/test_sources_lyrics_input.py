"""``drive --lyrics`` / ``--lyrics-file``: a missing file is a one-line error naming it, never sung as words."""

import numpy as np
import pytest

from singingbot.cli import main
from singingbot.errors import ConfigError
from singingbot.io.audio import write_wav
from singingbot.sources.lyrics_alignment import looks_like_path, read_lyrics


@pytest.fixture()
def song(tmp_path):
    sr = 16000
    t = np.arange(sr) / sr
    path = tmp_path / "song.wav"
    write_wav(path, (0.3 * np.sin(2 * np.pi * 220 * t)).astype(np.float32), sr)
    return path


@pytest.mark.parametrize(
    ("value", "is_path"),
    [
        ("lyrics/song1.txt", True),
        ("song1.txt", True),
        ("take.LAB", True),
        ("my songs/verse one.lrc", True),
        ("C:\\lyrics\\song", True),
        ("./words", True),
        ("twinkle twinkle little star", False),
        ("love and/or hate", False),  # a slash among words is text
        ("la la la\nsee notes.txt", False),  # more than one line is text
        ("hello", False),
    ],
)
def test_what_looks_like_a_path(value, is_path):
    assert looks_like_path(value) is is_path


def test_read_lyrics(tmp_path):
    (tmp_path / "words.txt").write_text("twinkle twinkle\n")
    assert read_lyrics(str(tmp_path / "words.txt")) == "twinkle twinkle\n"
    assert read_lyrics("twinkle twinkle") == "twinkle twinkle"
    missing = str(tmp_path / "nope.txt")
    with pytest.raises(ConfigError) as err:
        read_lyrics(missing)
    assert str(err.value) == (
        f"{missing}: lyrics file not found (--lyrics takes the words themselves or an existing file; "
        "--lyrics-file takes only a file)"
    )


def test_drive_with_a_missing_lyrics_path_fails_in_one_line_before_any_work(tmp_path, song, capsys):
    missing = tmp_path / "lyrics" / "song1.txt"
    out = tmp_path / "t.csv"
    assert main(["drive", str(song), "-o", str(out), "--lyrics", str(missing)]) == 2
    assert capsys.readouterr().err == (
        f"singingbot drive: error: {missing}: lyrics file not found (--lyrics takes the words themselves or an "
        "existing file; --lyrics-file takes only a file)\n"
    )
    assert not out.exists()


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda p: None, "lyrics file not found"),
        (lambda p: p.mkdir(), "lyrics file is a folder, expected a text file"),
        (lambda p: p.write_text(" \n"), "lyrics file is empty"),
    ],
)
def test_lyrics_file_errors(tmp_path, song, capsys, make, message):
    words = tmp_path / "words"
    make(words)
    assert main(["drive", str(song), "-o", str(tmp_path / "t.csv"), "--lyrics-file", str(words)]) == 2
    assert capsys.readouterr().err == f"singingbot drive: error: {words}: {message}\n"


def test_lyrics_and_lyrics_file_are_exclusive(tmp_path, song):
    with pytest.raises(SystemExit) as exc:
        main(["drive", str(song), "-o", "t.csv", "--lyrics", "la", "--lyrics-file", "w.txt"])
    assert exc.value.code == 2


def test_lyrics_file_is_read_and_aligned(tmp_path, song):
    pytest.importorskip("pocketsphinx", reason="pip install pocketsphinx==5.1.1 for --lyrics")
    from singingbot.tracks import read_blendshape_csv

    words = tmp_path / "words"  # no suffix: --lyrics-file takes any name
    words.write_text("ah\n")
    assert main(["drive", str(song), "-o", str(tmp_path / "t.csv"), "--lyrics-file", str(words), "--quiet"]) == 0
    assert read_blendshape_csv(tmp_path / "t.csv", quiet=True).n_frames == 30
    from singingbot.sources import drive_audio

    track = drive_audio(song, lyrics=str(words), quiet=True)
    assert track.metadata["lyrics_unknown_words"] == []  # the file's "ah", not the words of its path
