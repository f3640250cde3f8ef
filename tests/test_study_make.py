"""``study make``: balanced anonymous clips with the right excerpt of picture and sound; bad runs folders."""

import json
import re

import numpy as np
import pytest
from study_support import make_runs, shared_study

from singingbot.cli import main
from singingbot.io.audio import load_audio
from singingbot.io.video import iter_frames, video_info
from singingbot.study.design import plan_questions
from singingbot.study.manifest import read_manifest

SONG_HZ = {"clip_a": 220.0, "clip_b": 330.0, "clip_c": 440.0, "clip_d": 550.0}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    return shared_study(tmp_path_factory)


@pytest.fixture(scope="module")
def small_runs(tmp_path_factory):
    """3 methods x 1 song of 1.6 s."""
    return make_runs(tmp_path_factory.mktemp("small") / "runs", ("rt", "nnr", "ours"), ("clip_a",), seconds=1.6)


def test_clips_are_balanced_anonymous_and_cut_from_the_planned_window(study):
    manifest = read_manifest(study)
    assert not (manifest.media / "manifest.json").exists() and (study / "manifest.json").is_file()
    assert sorted(p.name for p in manifest.media.iterdir()) == sorted(q.clip for q in manifest.questions)
    assert all(re.fullmatch(r"[0-9a-f]{32}\.mp4", q.clip) for q in manifest.questions)
    counts = {m: sum(q.method == m for q in manifest.questions) for m in manifest.methods}
    assert counts == {"rt": 4, "nnr": 4, "zhu": 4, "ours": 4}
    for song in {q.song for q in manifest.questions}:
        shown = [q for q in manifest.questions if q.song == song]
        assert sorted(q.method for q in shown) == sorted(manifest.methods)  # each excerpt once per method
        assert len({q.start_s for q in shown}) == 1  # the same excerpt for every method of one song
    for q in manifest.questions:
        clip = manifest.media / q.clip
        info = video_info(clip)
        assert info.has_audio and info.n_frames == 25 and (info.width, info.height) == (64, 48)
        # picture: the bar's width encodes the source frame index; the colour encodes the method
        first = next(iter_frames(clip))[1]
        bar = int((first[24, :, :].min(axis=1) > 200).sum())
        assert abs(bar - (1 + int(63 * round(q.start_s * 25) / 75))) <= 2, (q, bar)
        channel = ("rt", "nnr", "zhu", "ours").index(q.method) % 3
        assert first[24, -1, channel] > 40
        # sound: the song's own tone
        audio = load_audio(clip, sample_rate=16000)
        spectrum = np.abs(np.fft.rfft(audio[2000:14000]))
        peak = np.fft.rfftfreq(12000, 1 / 16000)[spectrum.argmax()]
        assert abs(peak - SONG_HZ[q.song]) < 3, (q, peak)


def test_plan_is_seeded(study):
    durations = {"a": 10.0, "b": 12.0, "c": 9.0, "d": 30.0, "e": 8.0}
    one = plan_questions(("rt", "nnr", "zhu", "ours"), durations, questions=16, clip_s=7.0, seed=5)
    two = plan_questions(("rt", "nnr", "zhu", "ours"), durations, questions=16, clip_s=7.0, seed=5)
    other = plan_questions(("rt", "nnr", "zhu", "ours"), durations, questions=16, clip_s=7.0, seed=6)
    assert one == two and one != other
    assert all(0 <= p.start_s <= durations[p.song] - 7.0 for p in one)
    assert len({p.song for p in one}) == 4


def test_reference_shown_left_of_each_clip(small_runs, tmp_path):
    out = tmp_path / "study"
    assert (
        main(
            [
                "study",
                "make",
                str(small_runs),
                "-o",
                str(out),
                "--questions",
                "3",
                "--clip-s",
                "1",
                "--methods",
                "rt,nnr,ours",
                "--reference",
                str(small_runs / "ours"),
                "-q",
            ]
        )
        == 0
    )
    manifest = read_manifest(out)
    assert manifest.reference
    for q in manifest.questions:
        info = video_info(manifest.media / q.clip)
        assert (info.width, info.height) == (128, 48)
        frame = next(iter_frames(manifest.media / q.clip))[1]
        assert frame[24, 63, 2] > 100 and frame[24, 63, 0] < 40  # left: the reference ("ours" runs, blue)
        channel = ("rt", "nnr", "ours").index(q.method)
        assert frame[24, 127, channel] > 40 and frame[24, 127, (channel + 1) % 3] < 30  # right: the method's clip
    assert json.loads((out / "manifest.json").read_text())["reference"] is True


def _fails(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err == f"singingbot study: error: {message}\n"


def test_bad_runs_folders(small_runs, tmp_path, capsys):
    out = str(tmp_path / "study")
    _fails(
        capsys,
        ["study", "make", str(small_runs), "-o", out, "--clip-s", "1"],
        f"{small_runs}: has 3 of the 4 methods asked; no <method>/<song>.mp4 videos for zhu "
        "(method folders found: nnr, ours, rt)",
    )
    _fails(
        capsys,
        ["study", "make", str(small_runs), "-o", out, "--methods", "rt,nnr,ours"],
        f"{small_runs / 'rt' / 'clip_a.mp4'}: is 1.60 s long, shorter than the 7 s clips asked (--clip-s)",
    )
    _fails(
        capsys,
        ["study", "make", str(small_runs), "-o", out, "--methods", "rt,nnr,ours", "--clip-s", "1"],
        "--questions 16: must be a positive multiple of the 3 methods (rt, nnr, ours) so every method is rated "
        "equally often",
    )
    _fails(capsys, ["study", "make", str(tmp_path / "nope"), "-o", out], f"{tmp_path / 'nope'}: runs folder not found")
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x.txt").write_text("x")
    _fails(
        capsys,
        ["study", "make", str(small_runs), "-o", str(tmp_path / "full"), "--methods", "rt,nnr,ours"],
        f"{tmp_path / 'full'}: already exists and is not an empty folder; choose a new study folder",
    )
    assert not (tmp_path / "study").exists() and not list(tmp_path.glob(".study.partial-*"))


def test_run_video_without_audio(tmp_path, capsys):
    from singingbot.io.video import Mp4Writer

    for m in ("a", "b"):
        with Mp4Writer(tmp_path / "runs" / m / "s.mp4", 25, 16, 16) as w:
            for _ in range(30):
                w.write(np.zeros((16, 16, 3), np.uint8))
    _fails(
        capsys,
        ["study", "make", str(tmp_path / "runs"), "-o", str(tmp_path / "st"), "--clip-s", "1", "--questions", "2"],
        f"{tmp_path / 'runs' / 'a' / 's.mp4'}: has no audio track; study clips need the song with the face",
    )
