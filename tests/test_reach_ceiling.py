"""benchmarks/bench_reach_ceiling.py (MediaPipe's reading of the ICT human face) and held_out_holds.py's capped score.

The render test needs the ICT face model (``SINGINGBOT_FACE_MODEL`` or ``../shared/data/ict-facekit/``) and is
skipped with the reason without it.
"""

import importlib.util
import json
import os
import sys

import numpy as np
import pytest

from singingbot.errors import MissingResourceError
from singingbot.paths import project_root
from singingbot.vocabulary import ARKIT_INDEX

os.environ.setdefault("MUJOCO_GL", "egl")


def _script(name: str):
    spec = importlib.util.spec_from_file_location(f"{name}_script", project_root() / "benchmarks" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    try:
        spec.loader.exec_module(module)
    finally:
        sys.modules.pop(spec.name, None)
    return module


@pytest.fixture(scope="module")
def holds():
    return _script("held_out_holds")


@pytest.fixture(scope="module")
def ceiling_script():
    pytest.importorskip("mujoco")
    return _script("bench_reach_ceiling")


def test_hold_error_without_ceiling_is_the_absolute_error(holds):
    assert holds.hold_error("eyeBlink@1", 0.68) == pytest.approx(0.32)
    assert holds.hold_error("jawOpen@0.5", 0.56) == pytest.approx(0.06)
    assert holds.hold_error("jawOpen@0.5", None) == pytest.approx(0.5)  # no face reads as 0


def test_hold_error_with_ceiling_accepts_readings_between_the_ceiling_and_the_intensity(holds):
    ceiling = {"eyeBlink": 0.71, "jawOpen": 0.73}
    assert holds.hold_error("eyeBlink@1", 0.68, ceiling) == pytest.approx(0.03)  # short of the human face
    assert holds.hold_error("eyeBlink@1", 0.90, ceiling) == 0.0  # above the human face, not above 1
    assert holds.hold_error("jawOpen@1", 0.86, ceiling) == 0.0
    assert holds.hold_error("jawOpen@0.5", 0.45, ceiling) == pytest.approx(0.05)  # below the cap: |r - b|
    assert holds.hold_error("jawOpen@0.5", 0.56, ceiling) == pytest.approx(0.06)  # above b
    mae, worst, where = holds.summary({"eyeBlink@1": 0.68, "jawOpen@1": 0.86}, ceiling)
    assert (mae, worst, where) == (pytest.approx(0.015), pytest.approx(0.03), "eyeBlink@1")


def test_human_ceiling_is_the_mean_over_identities_at_1(holds, tmp_path):
    path = tmp_path / "c.json"
    path.write_text(json.dumps({"0": {"eyeBlink@0.5": 0.3, "eyeBlink@1": 0.7}, "41": {"eyeBlink@1": 0.8}}))
    assert holds.human_ceiling(path) == {"eyeBlink": pytest.approx(0.75)}


def test_group_weights_sets_only_the_groups_channels(ceiling_script):
    w = ceiling_script.group_weights(("eyeBlinkLeft", "eyeBlinkRight"), 0.75)
    assert w.shape == (52,)
    assert w[ARKIT_INDEX["eyeBlinkLeft"]] == w[ARKIT_INDEX["eyeBlinkRight"]] == 0.75
    assert np.count_nonzero(w) == 2


def test_a_shut_human_eye_reads_about_0_7_and_a_full_smile_about_0_9(ceiling_script):
    from singingbot.avatar3d.face_model import load_face_model

    try:
        face = load_face_model()
    except MissingResourceError as exc:
        pytest.skip(str(exc))
    table = ceiling_script.read_ceiling(face, [0], [0.0, 1.0])[0]
    assert set(table) == {f"{g}@{b}" for g in ceiling_script.CHANNEL_GROUPS for b in ("0", "1")}
    # measured 0.69 (ICT's generic face): MediaPipe's own ceiling for a closed eye, far from 1
    assert 0.6 < table["eyeBlink@1"] < 0.8
    assert table["eyeBlink@0"] < 0.2
    assert table["mouthSmile@1"] > 0.8
    assert table["browDown@1"] < 0.6  # measured 0.34
