"""Argument handling of benchmarks/table1.py (no sim run)."""

import importlib.util
import sys
from pathlib import Path

import pytest

from singingbot.errors import ConfigError
from singingbot.paths import configs_dir, project_root

SCRIPT = project_root() / "benchmarks" / "table1.py"


@pytest.fixture(scope="module")
def table1():
    spec = importlib.util.spec_from_file_location("table1_script", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses resolve annotations through sys.modules
    try:
        spec.loader.exec_module(module)
        yield module
    finally:
        sys.modules.pop(spec.name, None)


def test_quick_defaults(table1):
    a = table1.parse_args(["--quick"])
    assert (a.n_clips, a.n_pairs, a.zhu_epochs) == (4, 500, 60)
    assert a.styles == ("neutral", "happy", "sad", "tender", "powerful")
    full = table1.parse_args(["--styles", "sad"])
    assert (full.n_clips, full.n_pairs, full.zhu_epochs) == (40, 10000, 300)
    assert full.styles == ("neutral", "sad")  # neutral is the Ours row, always present


def test_mapping_option(table1):
    path = configs_dir() / "bs2action.yaml"
    a = table1.parse_args(["--mapping", f"copy={path}", "--mapping", f"other = {path}"])
    assert a.mappings == [("copy", Path(path)), ("other", Path(path))]
    with pytest.raises(ConfigError, match=r"--mapping 'calibrated': expected NAME=PATH"):
        table1.parse_args(["--mapping", "calibrated"])
    with pytest.raises(ConfigError, match=r"--mapping cal: mapping config nowhere.yaml not found"):
        table1.parse_args(["--mapping", "cal=nowhere.yaml"])


class _Result:
    def __init__(self, d):
        self.d = d

    def to_dict(self):
        return dict(self.d)


def test_run_one_caches_and_rerenders_on_sim_change(table1, tmp_path, monkeypatch):
    import numpy as np

    import singingbot.metrics
    import singingbot.sim
    from singingbot.tracks import BlendshapeTrack, MotorTrack, write_blendshape_csv

    sim_file = tmp_path / "hobbs.xml"
    sim_file.write_text("v1")
    monkeypatch.setattr(table1, "SIM_MODEL", sim_file)
    plays = []

    def fake_play(song, motors, out_mp4, **kw):
        plays.append(out_mp4)
        Path(out_mp4).write_bytes(b"mp4")
        if len(plays) == 2:  # someone rewrites the sim model during the second render
            sim_file.write_text("v2")

    monkeypatch.setattr(singingbot.sim, "play_song", fake_play)
    monkeypatch.setattr(singingbot.metrics, "evaluate", lambda *a, **k: _Result({"edr": 0.25}))
    args = table1.parse_args(["--out", str(tmp_path / "out")])
    track_csv = tmp_path / "track.csv"
    write_blendshape_csv(BlendshapeTrack(np.zeros((5, 52)), np.zeros((5, 3)), 30.0), track_csv)
    method = table1.Method("m", "M", lambda t: MotorTrack(np.full((t.n_frames, 32), 0.5), t.fps), {"kind": "m"})
    wav = tmp_path / "clip.wav"
    common = {"wav": "abc"}

    first, computed = table1.run_one(args, method, wav, track_csv, common)
    assert computed and first["edr"] == 0.25 and len(plays) == 1
    again, computed = table1.run_one(args, method, wav, track_csv, common)
    assert not computed and again == first and len(plays) == 1  # reused from the cache
    _, computed = table1.run_one(args, method, wav, track_csv, {"wav": "abd"})  # another song hash
    assert computed and len(plays) == 3  # rendered twice: the sim changed during the first try
    stored = table1.load_cached(tmp_path / "out" / "runs" / "m" / "clip.json", _key(table1, method, track_csv, "abd"))
    assert stored is not None and stored["bench"]["sim_model"] == table1.file_sha256(sim_file)


def _key(table1, method, track_csv, wav_hash):
    parts = {"method": method.spec, "emotion": method.style, "track": table1.file_sha256(track_csv), "wav": wav_hash}
    return table1.run_key({**parts, "sim_model": table1.file_sha256(table1.SIM_MODEL)})
