"""Paired-data builder with the injected fake sim/extractor: seeds, parallel merge, no-face records, resume."""

import functools
import os

import numpy as np
import pytest

from singingbot.cli import main
from singingbot.dataset import build_dataset, load_pairs, save_pairs
from singingbot.dataset.collect import chunk_commands
from singingbot.dataset.fake import FakeRig, mixing_matrix
from singingbot.dataset.pairs import PairedData
from singingbot.dataset.runner import chunk_dir_for, chunk_path
from singingbot.errors import ConfigError, TrackFormatError
from singingbot.motor_layout import default_layout

FAKE = functools.partial(FakeRig)


def test_chunk_commands_seeded_uniform():
    a = chunk_commands(0, 3, 500)
    assert a.shape == (500, 32) and a.min() >= 0 and a.max() <= 1
    np.testing.assert_array_equal(a, chunk_commands(0, 3, 500))
    assert not np.array_equal(a, chunk_commands(0, 4, 500))
    assert not np.array_equal(a, chunk_commands(1, 3, 500))
    # every motor (neck included) spans its range: mean ~0.5, std ~ 1/sqrt(12)
    assert np.allclose(a.mean(axis=0), 0.5, atol=0.06) and np.allclose(a.std(axis=0), 0.2887, atol=0.03)


def test_serial_build_pairs_and_no_face_records(tmp_path):
    data = build_dataset(45, tmp_path / "p.npz", FAKE, workers=1, seed=3, chunk_size=10, quiet=True)
    assert len(data) == 45
    expect_cmd = np.vstack([chunk_commands(3, i, min(10, 45 - 10 * i)) for i in range(5)])
    np.testing.assert_array_equal(data.motors, expect_cmd)
    np.testing.assert_array_equal(data.command_index, np.arange(45))  # held as drawn (the default order)
    quant = np.round(expect_cmd * 255) / 255
    no_face = quant[:, 0] > 0.9
    assert no_face.any() and (~no_face).any()
    np.testing.assert_array_equal(data.detected, ~no_face)
    np.testing.assert_allclose(
        data.weights[~no_face], np.clip(quant[~no_face] @ mixing_matrix(default_layout().n_motors), 0, 1)
    )
    assert np.all(data.weights[no_face] == 0) and np.all(data.confidence[no_face] == 0)
    np.testing.assert_array_equal(data.achieved, expect_cmd)
    saved = load_pairs(tmp_path / "p.npz")
    np.testing.assert_array_equal(saved.weights, data.weights)
    assert saved.meta["plan"]["n"] == 45 and saved.meta["chunks_computed"] == 5


def test_two_workers_give_the_same_pairs(tmp_path):
    one = build_dataset(60, tmp_path / "a.npz", FAKE, workers=1, seed=5, chunk_size=7, quiet=True)
    two = build_dataset(60, tmp_path / "b.npz", FAKE, workers=2, seed=5, chunk_size=7, quiet=True)
    for k in ("motors", "weights", "head_pose", "detected", "confidence"):
        np.testing.assert_array_equal(getattr(one, k), getattr(two, k))
    other = build_dataset(60, tmp_path / "c.npz", FAKE, workers=1, seed=6, chunk_size=7, quiet=True)
    assert not np.array_equal(one.motors, other.motors)


def test_resume_after_crash_keeps_finished_chunks(tmp_path, monkeypatch):
    out = tmp_path / "p.npz"
    monkeypatch.setenv("SINGINGBOT_FAKE_FAIL_AFTER", "25")
    with pytest.raises(RuntimeError, match="simulated crash after 25 samples"):
        build_dataset(50, out, FAKE, workers=1, seed=1, chunk_size=10, quiet=True)
    folder = chunk_dir_for(out)
    assert [chunk_path(folder, i).is_file() for i in range(5)] == [True, True, False, False, False]
    assert not any(p.name.endswith(".tmp.npz") for p in folder.iterdir())  # no half-written chunk left
    assert not out.exists()
    before = {i: os.stat(chunk_path(folder, i)).st_mtime_ns for i in (0, 1)}
    monkeypatch.delenv("SINGINGBOT_FAKE_FAIL_AFTER")
    with pytest.raises(ConfigError, match=r"2 finished chunk\(s\) from an earlier run; pass --resume"):
        build_dataset(50, out, FAKE, workers=1, seed=1, chunk_size=10, quiet=True)
    data = build_dataset(50, out, FAKE, workers=1, seed=1, chunk_size=10, resume=True, quiet=True)
    assert data.meta["chunks_computed"] == 3 and data.meta["chunks_resumed"] == 2
    assert {i: os.stat(chunk_path(folder, i)).st_mtime_ns for i in (0, 1)} == before
    clean = build_dataset(50, tmp_path / "clean.npz", FAKE, workers=1, seed=1, chunk_size=10, quiet=True)
    np.testing.assert_array_equal(data.motors, clean.motors)
    np.testing.assert_array_equal(data.weights, clean.weights)


def test_resume_with_other_plan_is_refused(tmp_path):
    build_dataset(20, tmp_path / "p.npz", FAKE, workers=1, seed=1, chunk_size=10, quiet=True)
    with pytest.raises(ConfigError, match=r"different plan \(seed 1 -> 2\)"):
        build_dataset(20, tmp_path / "p.npz", FAKE, workers=1, seed=2, chunk_size=10, resume=True, quiet=True)


def test_pairs_file_errors(tmp_path):
    with pytest.raises(TrackFormatError, match="paired-data file not found"):
        load_pairs(tmp_path / "none.npz")
    np.savez(tmp_path / "bad.npz", motors=np.zeros((2, 32)))
    with pytest.raises(TrackFormatError, match="missing array\\(s\\) weights, head_pose, detected, confidence"):
        load_pairs(tmp_path / "bad.npz")
    d = PairedData(np.zeros((2, 32)), np.zeros((2, 52)), np.zeros((2, 3)), [True, False], [1.0, 0.0])
    save_pairs(d, tmp_path / "ok.npz")
    assert load_pairs(tmp_path / "ok.npz").n_detected == 1


def test_cli_fake_run_and_baseline_training(tmp_path, capsys):
    out = tmp_path / "pairs.npz"
    assert main(["dataset", "--n", "120", "-o", str(out), "--fake", "--workers", "1", "--chunk-size", "40"]) == 0
    assert "120 pairs" in capsys.readouterr().err
    assert main(["baselines", "train", "--pairs", str(out), "-o", str(tmp_path / "models"), "--methods", "nnr,rt"]) == 0
    from singingbot.baselines import load_baseline

    nnr = load_baseline(tmp_path / "models" / "nnr.npz")
    data = load_pairs(out).only_detected()
    np.testing.assert_array_equal(nnr.predict_values(data.features()[:5], 30.0), data.motors[:5])


def test_ray_executor_matches_process(tmp_path):
    pytest.importorskip("ray", reason="ray not installed (optional extra 'ray')")
    a = build_dataset(30, tmp_path / "a.npz", FAKE, workers=2, seed=2, chunk_size=10, executor="ray", quiet=True)
    b = build_dataset(30, tmp_path / "b.npz", FAKE, workers=1, seed=2, chunk_size=10, quiet=True)
    np.testing.assert_array_equal(a.weights, b.weights)
