"""Markdown/JSON writers and the run cache on constructed results."""

import json

import numpy as np
import pytest
from test_benchmarking_aggregate import result

from singingbot.benchmarking import (
    file_sha256,
    load_cached,
    markdown_table,
    run_key,
    save_result,
    summarize_row,
    write_json,
)
from singingbot.benchmarking.plots import plot_motor_traces
from singingbot.benchmarking.tables import fmt_cell, fmt_mean_std, markdown_grid, short_reason
from singingbot.errors import ConfigError
from singingbot.tracks import MotorTrack


def test_formatting():
    assert fmt_mean_std(0.12345, 0.01, 3) == "0.123 ± 0.010"
    assert fmt_mean_std(0.5, None, 2) == "0.50"
    assert fmt_mean_std(None, None, 2) == "-"
    assert short_reason("no SyncNet weights given: LSE-D/LSE-C need x") == "no SyncNet weights given"
    assert fmt_cell({"mean": None, "std": None, "n": 0, "reason": "no face: x"}, 3, 4) == "unavailable: no face"
    assert fmt_cell({"mean": 1.0, "std": 0.5, "n": 3, "reason": ""}, 1, 4) == "1.0 ± 0.5 (n=3)"
    assert markdown_grid(["a", "b"], [["1", "x|y"]]) == "| a | b |\n|---|---|\n| 1 | x\\|y |"


def test_markdown_table_exact():
    rt = summarize_row("RT", [result(r0=0.1, edr=0.01), result(r0=0.3, edr=0.03)], paper={"edr": 0.0044})
    av = summarize_row("Ours (avatar-driven)", [], status="needs avatar videos", paper={"lse_d": 11.095, "edr": 0.0389})
    text = markdown_table([rt, av], columns=["lse_d", "sync_r0", "edr"])
    assert text.splitlines() == [
        "| Method | LSE-D (sim) | LSE-D (paper) | env-sync r@0 | EDR (sim) | EDR (paper) | clips |",
        "|---|---|---|---|---|---|---|",
        "| RT | unavailable: no SyncNet weights given | - | 0.200 ± 0.141 | 0.0200 ± 0.0141 | 0.0044 | 2 |",
        "| Ours (avatar-driven) | needs avatar videos | 11.095 | - | - | 0.0389 | 0 |",
    ]


def test_write_json_atomic_and_nan(tmp_path):
    p = write_json(
        {"x": float("nan"), "y": [1.5, float("inf")], "z": (1, 2)}, tmp_path / "a" / "t.json", make_parents=True
    )
    assert json.loads(p.read_text()) == {"x": None, "y": [1.5, None], "z": [1, 2]}
    assert not list((tmp_path / "a").glob("*.tmp"))


def test_cache_round_trip_and_key_mismatch(tmp_path):
    k1 = run_key({"method": {"kind": "rt"}, "wav": "abc", "size": 256})
    assert k1 == run_key({"size": 256, "wav": "abc", "method": {"kind": "rt"}})  # order-free
    assert k1 != run_key({"method": {"kind": "rt"}, "wav": "abd", "size": 256})
    path = tmp_path / "rt" / "clip.json"
    assert load_cached(path, k1) is None
    stored = save_result(path, {"edr": 0.1}, k1, method="rt", clip="clip")
    assert stored["bench"] == {"key": k1, "method": "rt", "clip": "clip"}
    assert load_cached(path, k1) == stored
    assert load_cached(path, "other") is None
    path.write_text("{broken")
    assert load_cached(path, k1) is None


def test_file_sha256(tmp_path):
    f = tmp_path / "f.bin"
    f.write_bytes(b"abc")
    assert file_sha256(f) == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    assert file_sha256(tmp_path / "missing") is None
    assert file_sha256(None) is None


def test_motor_trace_plot(tmp_path):
    t = np.linspace(0, 1, 30)
    values = np.full((30, 32), 0.5)
    values[:, 26] = t  # jaw_open ramps
    out = plot_motor_traces({"A": MotorTrack(values, 30.0), "B": MotorTrack(values * 0.5, 30.0)}, tmp_path / "m.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(
        ConfigError, match=r"unknown motor\(s\) jaw; expected motor names of singingbot/data/configs/hobbs.yaml"
    ):
        plot_motor_traces({"A": MotorTrack(values, 30.0)}, tmp_path / "n.png", motors=("jaw",))
    with pytest.raises(ConfigError, match="no motor tracks given"):
        plot_motor_traces({}, tmp_path / "n.png")
