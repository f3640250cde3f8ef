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
