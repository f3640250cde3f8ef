"""Calibration and latency on the real testbench: MuJoCo head rendered off-screen, read by MediaPipe."""

import os

import numpy as np
import pytest

pytestmark = pytest.mark.skipif(not os.environ.get("MUJOCO_GL"), reason="needs an off-screen GL (MUJOCO_GL)")


@pytest.fixture(scope="module")
def sim():
    from singingbot.sim import SimHobbs

    with SimHobbs(size=256) as sim:
        yield sim


@pytest.fixture()
def sim_and_extractor(sim):
    from singingbot.sources.face_extractor import FaceExtractor

    with FaceExtractor() as extractor:  # a fresh tracker (and timestamp clock) per test
        yield sim, extractor


def _pose(**motors: float) -> np.ndarray:
    from singingbot.mapping import load_mapping_config
    from singingbot.motor_layout import default_layout

    command = load_mapping_config().rest.copy()
    for name, value in motors.items():
        command[default_layout().motor_index[name]] = value
    return command


def test_primed_readings_do_not_depend_on_the_previous_pose(sim_and_extractor):
    from singingbot.calibration import SimPerception
    from singingbot.vocabulary import ARKIT_INDEX

    sim, extractor = sim_and_extractor
    perception = SimPerception(sim, extractor, rest_command=_pose())
    frown = _pose(brow_down_l=1.0, brow_down_r=1.0)
    perception.observe(_pose(mouth_stretch_l=1.0, mouth_stretch_r=1.0))
    after_stretch = perception.observe(frown).weights
    perception.observe(_pose(jaw_open=1.0))
    after_jaw = perception.observe(frown).weights
    cols = [ARKIT_INDEX["browDownLeft"], ARKIT_INDEX["browDownRight"]]
    np.testing.assert_allclose(after_stretch[cols], after_jaw[cols], atol=0.02)
    assert after_stretch[cols].mean() > 0.4


def test_calibrating_the_jaw_on_the_sim_lowers_its_error(sim_and_extractor, tmp_path):
    from singingbot.calibration import SimPerception, calibrate
    from singingbot.mapping import load_mapping_config

    sim, extractor = sim_and_extractor
    config = load_mapping_config()
    perception = SimPerception(sim, extractor, rest_command=config.rest)
    _, results = calibrate(config, perception, tmp_path, budget=20, functions=["jawOpen"], quiet=True)
    mid = {r.key: r for r in results}["jawOpen@0.5"]
    assert mid.error_after < mid.error_before and mid.error_after < 0.06


def test_jaw_step_lag_is_under_two_frames(sim_and_extractor):
    from singingbot.calibration.latency import step_response
    from singingbot.calibration.perception import ExtractorClock
    from singingbot.mapping import load_mapping_config

    sim, extractor = sim_and_extractor
    response = step_response(sim, ExtractorClock(extractor, step_ms=33), load_mapping_config(), "jaw", cycles=2)
    assert 0.0 <= response.lag_frames < 2.0
    high = response.perceived[response.commanded > 0][-5:].mean()
    low = response.perceived[response.commanded == 0][-5:].mean()
    assert high - low > 0.2
