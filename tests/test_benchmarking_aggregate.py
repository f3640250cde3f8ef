"""Aggregation of constructed eval dicts into mean ± std rows (exact numbers)."""

import math

import pytest

from singingbot.benchmarking import extract, summarize_row, va_centroid
from singingbot.benchmarking.aggregate import stat


def result(r0=None, best=None, offset=None, edr=None, fid=None, lse_d=None, va=None, **extra):
    """A minimal EvalResult.to_dict() look-alike."""
    d = {
        "lse_d": lse_d,
        "lse_c": None,
        "lse_reason": None if lse_d is not None else "no SyncNet weights given: LSE-D/LSE-C need syncnet_v2.model",
        "envelope_sync": None
        if r0 is None and best is None
        else {"correlation": best, "offset_frames": offset, "correlation_at_zero": r0, "reason": None},
        "envelope_sync_reason": None,
        "edr": edr,
        "edr_reason": None if edr is not None else "no face found in the video",
        "edr_va_points": va,
        "fidelity": None if fid is None else {"mean_r": fid},
        "fidelity_reason": None if fid is not None else "no driving track given (--track)",
    }
    d.update(extra)
    return d


def test_extract_reads_every_metric():
    d = result(r0=0.5, best=0.7, offset=-2, edr=0.04, fid=0.8, lse_d=11.0)
    assert extract(d) == {
        "lse_d": 11.0,
        "lse_c": None,
        "envelope_sync_r0": 0.5,
        "envelope_sync_best": 0.7,
        "envelope_sync_offset": -2.0,
        "edr": 0.04,
        "fidelity": 0.8,
    }


def test_extract_maps_nan_to_none():
    assert extract(result(r0=float("nan"), best=0.1))["envelope_sync_r0"] is None


def test_stat_sample_std():
    s = stat([1.0, 2.0, 3.0, None])
    assert s["n"] == 3
    assert s["mean"] == pytest.approx(2.0)
    assert s["std"] == pytest.approx(1.0)  # sample std (ddof=1) of 1, 2, 3
    assert stat([4.0]) == {"mean": 4.0, "std": None, "n": 1}
    assert stat([None]) == {"mean": None, "std": None, "n": 0}


def test_summarize_row_values_and_reasons():
    rows = [result(r0=0.2, best=0.4, offset=0, edr=0.01, fid=0.5), result(r0=0.6, best=0.8, offset=2, edr=None)]
    s = summarize_row("RT", rows, paper={"edr": 0.0044})
    assert s["label"] == "RT" and s["n_clips"] == 2 and s["status"] == "" and s["paper"] == {"edr": 0.0044}
    m = s["metrics"]
    assert m["envelope_sync_r0"]["mean"] == pytest.approx(0.4)
    assert m["envelope_sync_r0"]["std"] == pytest.approx(math.sqrt(0.08))
    assert m["envelope_sync_offset"]["mean"] == pytest.approx(1.0)
    assert m["edr"] == {"mean": 0.01, "std": None, "n": 1, "reason": "no face found in the video"}
    assert m["lse_d"]["n"] == 0
    assert m["lse_d"]["reason"].startswith("no SyncNet weights given")
    assert m["fidelity"]["reason"] == "no driving track given (--track)"


def test_summarize_row_empty_with_status():
    s = summarize_row("Ours (avatar-driven)", [], status="needs avatar videos")
    assert s["status"] == "needs avatar videos" and s["n_clips"] == 0
    assert all(c["n"] == 0 and c["mean"] is None for c in s["metrics"].values())


def test_va_centroid_is_mean_of_clip_centroids():
    a = result(va=[[0.0, 0.0], [1.0, 1.0]])  # centroid (0.5, 0.5)
    b = result(va=[[-0.5, 0.1], [-0.5, 0.3], [-0.5, 0.2]])  # centroid (-0.5, 0.2)
    c = result(va=None)  # no face: ignored
    cen = va_centroid([a, b, c])
    assert cen["n"] == 2
    assert cen["valence"] == pytest.approx(0.0)
    assert cen["arousal"] == pytest.approx(0.35)
    assert cen["valence_std"] == pytest.approx(math.sqrt(0.5))
    assert cen["arousal_std"] == pytest.approx(math.sqrt(0.045))
