"""Every command that reads media x every case of the damaged-media corpus (:mod:`media_corpus`).

Each case expects, per stream, ``ok`` (read as is, nothing said), ``note`` (read around the damage, one warning
line naming the file) or ``2`` (exit 2, one line naming the file). A command's outcome is its worst stream's
(``eval`` and ``study make`` read both; ``drive``, ``play``, ``perform``, ``avatar`` the audio; ``extract``,
``mirror --audio-out none`` the video). The table in docs/bad-input.md is this table (``python tests/test_damaged_media.py`` prints it).
"""

from __future__ import annotations

from pathlib import Path

import pytest
from media_corpus import make_corpus

from singingbot.cli import main

# case: (audio, video)
EXPECTED: dict[str, tuple[str, str]] = {
    "clean": ("ok", "ok"),
    "audio_packet_first": ("note", "ok"),
    "audio_packet_mid": ("note", "ok"),
    "audio_packet_last": ("note", "ok"),
    "video_packet_first": ("ok", "note"),
    "video_packet_mid": ("ok", "note"),
    "video_packet_last": ("ok", "note"),
    "truncated_mid_packet": ("2", "2"),
    "truncated_mkv": ("note", "note"),
    "duration_header_lies": ("note", "note"),
    "timestamps_jump": ("ok", "ok"),
    "timestamps_backwards": ("ok", "note"),
    "vfr": ("ok", "ok"),
    "rotation_90": ("ok", "ok"),
    "odd_size_321x241": ("ok", "ok"),
    "no_audio_track": ("2", "ok"),
    "no_video_track": ("ok", "2"),
    "mpeg4_ac3_avi": ("ok", "ok"),
    "avi_audio_packet_mid": ("note", "ok"),
    "zero_bytes": ("2", "2"),
    "text_with_media_suffix": ("2", "2"),
    "wav_8bit": ("ok", "2"),
    "wav_24bit": ("ok", "2"),
    "wav_32float": ("ok", "2"),
    "wav_8khz": ("ok", "2"),
    "wav_96khz": ("ok", "2"),
    "wav_stereo": ("ok", "2"),
    "wav_5.1": ("ok", "2"),
    "flac": ("ok", "2"),
    "ogg": ("ok", "2"),
    "mp3": ("ok", "2"),
    "stereo_cancelling": ("note", "2"),
    "wav_size_small": ("note", "2"),
    "wav_size_zero": ("note", "2"),
}
VIDEO_CASES = [c for c, (_, v) in EXPECTED.items() if v != "2" or c in ("zero_bytes", "text_with_media_suffix")]
RANK = {"ok": 0, "note": 1, "2": 2}

# command: (streams it needs, argv builder(path, out folder))
COMMANDS = {
    "drive": (("audio",), lambda p, o: ["drive", str(p), "-o", str(o / "t.csv")]),
    "extract": (("video",), lambda p, o: ["extract", str(p), "-o", str(o / "t.csv")]),
    "eval": (("audio", "video"), lambda p, o: ["eval", str(p), "--audio", str(p), "--json", str(o / "e.json")]),
    "play": (("audio",), lambda p, o: ["play", str(p), "-o", str(o / "v.mp4"), "--size", "64"]),
    "mirror": (
        ("video",),
        lambda p, o: ["mirror", "--stream", str(p), "--robot", "sim", "--lockstep", "--audio-out", "none"],
    ),
    "perform": (("audio",), lambda p, o: ["perform", str(p), "--dry-run", "--audio-out", "none"]),
    # the song -> audio-only driver -> ICT face, muxed with the song: small and short so each case takes ~1 s
    "avatar": (
        ("audio",),
        lambda p, o: (
            ["avatar", str(p), "--renderer", "ict", "-o", str(o / "a.mp4")]
            + ["--size", "32", "--fps", "10", "--msaa", "0"]
        ),
    ),
    # p is the case copied in as runs/a/song.mp4 beside a clean runs/b/song.mp4 (:func:`_study_runs`); one 2 s
    # clip per method: the whole of each video (the clean one's length), so every damage is inside the clip
    "study make": (
        ("audio", "video"),
        lambda p, o: (
            ["study", "make", str(p.parent.parent), "-o", str(o / "study")]
            + ["--methods", "a,b", "--questions", "2", "--clip-s", "2"]
        ),
    ),
}
FAST = ("drive", "extract", "avatar", "study make")  # every case (about a second each)


def expected(command: str, case: str) -> str:
    streams = COMMANDS[command][0]
    audio, video = EXPECTED[case]
    return max((audio if s == "audio" else video for s in streams), key=RANK.__getitem__)


@pytest.fixture(scope="module")
def corpus(tmp_path_factory):
    return make_corpus(tmp_path_factory.mktemp("corpus"))


@pytest.fixture(autouse=True)
def fresh_notes(monkeypatch):
    """Each run says its notes (the readers say each once per process)."""
    from singingbot.io import audio, damage

    for said in (damage._SAID, audio._SAID_SIZE, audio._SAID_CANCEL, audio._TRUNCATION_SAID):
        said.clear()
    monkeypatch.setenv("SINGINGBOT_QUIET", "1")


def _cases(command: str) -> list:
    every = command == "study make" or "video" not in COMMANDS[command][0]  # study: audio files refused at once
    cases = list(EXPECTED) if every else VIDEO_CASES
    if command in FAST:
        return cases
    # the slow commands: every outcome kind, on a few cases each
    keep = ["clean", "audio_packet_mid", "video_packet_mid", "zero_bytes", "wav_size_zero", "stereo_cancelling"]
    keep.append("timestamps_backwards")
    return [pytest.param(c, marks=pytest.mark.slow) for c in cases if c in keep]


def _study_runs(case_path: Path, clean: Path, folder: Path) -> Path:
    """A runs folder for ``study make``: the case as ``a/song.mp4``, the clean clip as ``b/song.mp4``; returns the first."""
    named = folder / "runs" / "a" / "song.mp4"
    for path, to in ((case_path, named), (clean, folder / "runs" / "b" / "song.mp4")):
        to.parent.mkdir(parents=True)
        to.write_bytes(path.read_bytes())
    return named


def _run(command: str, case: str, corpus: dict, tmp_path: Path, capsys) -> None:
    path = _study_runs(corpus[case], corpus["clean"], tmp_path) if command == "study make" else corpus[case]
    out = tmp_path / "out"
    out.mkdir()
    before = {p.name: p.read_bytes() for p in path.parent.iterdir()} if case == "clean" else None
    rc = main([*COMMANDS[command][1](path, out), "-q"])
    err = capsys.readouterr().err
    lines = [line for line in err.replace("\r", "\n").splitlines() if line.strip()]
    want = expected(command, case)
    if want == "2":
        assert rc == 2 and len(lines) == 1, err
        prog = command.split()[0]  # "study make" reports as "singingbot study"
        assert lines[0].startswith(f"singingbot {prog}: error: ") and str(path) in lines[0], err
        assert not list(out.iterdir())
        return
    assert rc == 0, err
    notes = [line for line in lines if line.startswith(f"{path}: warning: ")]
    if want == "note":
        assert notes, err
        assert all(len(n) < 250 for n in notes)
    else:
        assert not notes, err
    assert "Traceback" not in err and "avcodec" not in err and "returned" not in err
    if before is not None:
        assert {p.name: p.read_bytes() for p in path.parent.iterdir()} == before  # inputs untouched


@pytest.mark.parametrize("case", _cases("drive"))
def test_drive(case, corpus, tmp_path, capsys):
    _run("drive", case, corpus, tmp_path, capsys)


@pytest.mark.parametrize("case", _cases("extract"))
def test_extract(case, corpus, tmp_path, capsys):
    _run("extract", case, corpus, tmp_path, capsys)


@pytest.mark.slow
@pytest.mark.parametrize("case", VIDEO_CASES)
def test_eval(case, corpus, tmp_path, capsys):
    _run("eval", case, corpus, tmp_path, capsys)


@pytest.mark.parametrize("case", _cases("play"))
def test_play(case, corpus, tmp_path, capsys):
    _run("play", case, corpus, tmp_path, capsys)


@pytest.mark.parametrize("case", _cases("mirror"))
def test_mirror_stream(case, corpus, tmp_path, capsys):
    _run("mirror", case, corpus, tmp_path, capsys)


@pytest.mark.parametrize("case", _cases("perform"))
def test_perform(case, corpus, tmp_path, capsys):
    _run("perform", case, corpus, tmp_path, capsys)


@pytest.fixture(scope="module")
def face_model():
    """The ICT face model's path (``$SINGINGBOT_FACE_MODEL`` or the default place); skipped, saying where to get it."""
    from singingbot.avatar3d.face_model import locate_face_model
    from singingbot.errors import MissingResourceError

    try:
        return locate_face_model()
    except MissingResourceError as exc:
        pytest.skip(f"avatar --renderer ict needs the ICT face model: {exc}")


@pytest.mark.parametrize("case", _cases("avatar"))
def test_avatar_ict(case, corpus, tmp_path, capsys, face_model):
    _run("avatar", case, corpus, tmp_path, capsys)


@pytest.mark.parametrize("case", _cases("study make"))
def test_study_make(case, corpus, tmp_path, capsys):
    _run("study make", case, corpus, tmp_path, capsys)


def markdown_table() -> str:
    """The table of docs/bad-input.md."""
    names = list(COMMANDS)
    head = "| case | " + " | ".join(names) + " |\n|---|" + "---|" * len(names) + "\n"
    word = {"ok": "works", "note": "works + note", "2": "exit 2"}
    return head + "".join(
        f"| {case} | " + " | ".join(word[expected(c, case)] for c in names) + " |\n" for case in EXPECTED
    )


if __name__ == "__main__":
    print(markdown_table(), end="")


def test_audio_gap_is_silence_at_the_lost_packets_time(corpus, capsys):
    """No drift: the audio after the skipped packet is the clean file's, sample for sample."""
    import numpy as np

    from singingbot.io.audio import load_audio

    clean, bad = (
        load_audio(corpus["clean"], sample_rate=16000),
        load_audio(corpus["audio_packet_mid"], sample_rate=16000),
    )
    line = capsys.readouterr().err.strip()
    assert line.startswith(f"{corpus['audio_packet_mid']}: warning: audio: 1 damaged packet skipped, 64 ms at ")
    at = float(line.split(" at ")[1].split(" s")[0])
    assert len(bad) == len(clean)
    gap = slice(int((at + 0.005) * 16000), int((at + 0.060) * 16000))
    assert np.abs(bad[gap]).max() < 0.02 < np.abs(clean[gap]).max()  # silence where the tone was
    after = slice(int((at + 0.25) * 16000), None)  # past the decoder's overlap with the lost frame
    np.testing.assert_allclose(bad[after], clean[after], atol=1e-4)
    before = slice(0, int((at - 0.07) * 16000))
    np.testing.assert_allclose(bad[before], clean[before], atol=1e-4)


def test_lost_video_frames_hold_the_frame_before_at_their_own_times(corpus, capsys):
    import numpy as np

    from singingbot.io.video import iter_frames

    clean = list(iter_frames(corpus["clean"]))
    bad = list(iter_frames(corpus["video_packet_mid"]))
    assert "video: 2 frames lost to damage, 80 ms first at 1.00 s" in capsys.readouterr().err
    assert [t for t, _ in bad] == [t for t, _ in clean]  # every frame at its own time, none added or missing
    first = int(round(1.00 * 25))  # "first at 1.00 s", 25 fps: frame 25 is the damaged one
    assert np.abs(bad[first - 1][1].astype(int) - clean[first - 1][1].astype(int)).mean() < 3
    np.testing.assert_array_equal(bad[first][1], bad[first - 1][1])  # the last good frame, held in its place
    assert not np.array_equal(clean[first][1], clean[first - 1][1])
    assert np.abs(bad[-1][1].astype(int) - clean[-1][1].astype(int)).mean() < 3  # later frames are the clean ones


def test_a_read_stopped_early_says_what_it_lost(corpus, capsys):
    """``iter_frames(until_s=)`` (a study clip's window) reports the damage it read through, and only that."""
    from singingbot.io.video import iter_frames

    frames = list(iter_frames(corpus["video_packet_mid"], until_s=0.5))
    # 0.00 .. 0.52 s: up to the first frame at or past 0.5 s
    assert [round(t, 2) for t, _ in frames] == [round(k / 25, 2) for k in range(14)]
    assert capsys.readouterr().err == ""  # the damage at 1.00 s was not reached
    frames = list(iter_frames(corpus["video_packet_mid"], until_s=1.2))
    assert len(frames) == 31
    err = capsys.readouterr().err
    assert "video: 2 frames lost to damage, 80 ms first at 1.00 s" in err and "header says" not in err


def test_study_clip_shorter_than_the_video_says_the_damage_inside_it(corpus, tmp_path, capsys):
    """A 1.2 s clip (start 0 .. 0.8 s) always holds the frames lost at 1.00 s: its one line says so."""
    named = _study_runs(corpus["video_packet_mid"], corpus["clean"], tmp_path)
    out = tmp_path / "study"
    argv = ["study", "make", str(named.parent.parent), "-o", str(out), "--methods", "a,b", "--questions", "2"]
    assert main([*argv, "--clip-s", "1.2", "-q"]) == 0
    lines = capsys.readouterr().err.splitlines()
    assert lines == [
        f"{named}: warning: video: 2 frames lost to damage, 80 ms first at 1.00 s, each replaced by the nearest good frame"
    ]
