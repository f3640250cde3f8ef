"""Corpus generator: plan coverage, determinism, manifest completeness, CLI."""

import csv
import json
import shutil

import numpy as np
import pytest
import soundfile as sf

from singingbot.cli import main
from singingbot.songs.corpus import DURATION_RANGE, build_corpus, corpus_specs
from singingbot.songs.melody import Melody

needs_engines = pytest.mark.skipif(
    shutil.which("text2wave") is None or shutil.which("espeak-ng") is None, reason="Festival or espeak-ng missing"
)


def test_forty_clip_plan_covers_languages_and_styles():
    specs = corpus_specs(40, seed=0)
    assert len({s.language for s in specs}) >= 4
    assert len({s.style for s in specs}) >= 4
    # every (language, style) pair appears twice
    pairs = [(s.language, s.style) for s in specs]
    assert all(pairs.count(p) == 2 for p in set(pairs))
    for s in specs:
        mel = Melody.parse(s.melody, bpm=s.bpm)
        from singingbot.songs.styles import get_singing_style
        from singingbot.songs.synth import TAIL_SECONDS, apply_style

        played = apply_style(mel, get_singing_style(s.style))
        assert DURATION_RANGE[0] <= played.duration + TAIL_SECONDS <= DURATION_RANGE[1]
        assert mel.n_sung == len([x for w in s.lyrics.split() for x in w.split("-")])


def test_plan_is_deterministic_by_seed():
    assert corpus_specs(12, seed=5) == corpus_specs(12, seed=5)
    a, b = corpus_specs(12, seed=5), corpus_specs(12, seed=6)
    assert [s.melody for s in a] != [s.melody for s in b]
    # clip i does not depend on how many clips are built
    assert corpus_specs(3, seed=5) == corpus_specs(12, seed=5)[:3]


def test_bad_counts():
    from singingbot.errors import SongInputError

    with pytest.raises(SongInputError, match="--n 0: expected at least 1 clip"):
        corpus_specs(0)


@needs_engines
def test_build_manifest_complete_and_reproducible(tmp_path):
    rows = build_corpus(4, tmp_path / "a", seed=1, languages=("en", "de"), styles=("sad", "powerful"), quiet=True)
    assert [(r["language"], r["style"]) for r in rows] == [
        ("en", "sad"),
        ("de", "sad"),
        ("en", "powerful"),
        ("de", "powerful"),
    ]
    man = json.loads((tmp_path / "a" / "manifest.json").read_text())["clips"]
    assert man == rows
    with open(tmp_path / "a" / "manifest.csv", newline="") as f:
        table = list(csv.DictReader(f))
    assert [t["file"] for t in table] == [r["file"] for r in rows]
    for r, t in zip(rows, table, strict=True):
        assert set(t) == {"file", "language", "style", "lyrics", "notes", "duration"}
        assert all(t[k] for k in t)
        info = sf.info(str(tmp_path / "a" / r["file"]))
        assert info.duration == pytest.approx(r["duration"], abs=1e-3)
        assert DURATION_RANGE[0] - 1e-3 <= r["duration"] <= DURATION_RANGE[1] + 1e-3
        sung = [n for n in r["notes"] if n[0] is not None]
        assert len(sung) == len([x for w in r["lyrics"].split() for x in w.split("-")])
        assert r["engine"] == ("festival" if r["language"] == "en" else "espeak")
    again = build_corpus(1, tmp_path / "b", seed=1, languages=("en", "de"), styles=("sad", "powerful"), quiet=True)
    x1, _ = sf.read(str(tmp_path / "a" / rows[0]["file"]), dtype="int16")
    x2, _ = sf.read(str(tmp_path / "b" / again[0]["file"]), dtype="int16")
    assert np.array_equal(x1, x2)


@needs_engines
def test_cli_writes_clips(tmp_path, capsys):
    assert main(["songs", "--n", "2", "-o", str(tmp_path), "--languages", "es,fr", "--styles", "joyful"]) == 0
    assert sorted(p.name for p in tmp_path.glob("*.wav")) == ["clip_000_es_joyful.wav", "clip_001_fr_joyful.wav"]
    assert "wrote 2 clips" in capsys.readouterr().err


def test_cli_bad_language_is_one_line(tmp_path, capsys):
    assert main(["songs", "--n", "1", "-o", str(tmp_path), "--languages", "xx"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "singingbot songs: error: corpus language 'xx': expected one of en, es, fr, de, it"
