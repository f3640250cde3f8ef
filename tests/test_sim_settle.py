"""SimHobbs.reset (bit-identical to reconnecting) and settle_until_still (holds until the face is still)."""

import numpy as np
import pytest

pytest.importorskip("mujoco")

from singingbot.motor_layout import load_motor_layout  # noqa: E402
from singingbot.sim.hobbs import SimHobbs  # noqa: E402


def _commands(seed: int, n: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.clip(load_motor_layout().rest + rng.normal(0, 0.25, (n, 32)), 0, 1)


def test_reset_is_bit_identical_to_reconnecting():
    cmds = _commands(1, 12)
    with SimHobbs(render=False, sensor_noise=0.01) as fresh:
        for cmd in cmds:
            fresh.send_action(cmd)
        want = fresh.data.qpos.copy(), fresh.motor_positions()
    with SimHobbs(render=False, sensor_noise=0.01) as sim:
        for cmd in _commands(2, 9):  # somewhere else entirely first
            sim.send_action(cmd)
        sim.reset()
        assert sim.frame == 0
        for cmd in cmds:
            sim.send_action(cmd)
        got = sim.data.qpos.copy(), sim.motor_positions()
    assert np.array_equal(want[0], got[0]) and np.array_equal(want[1], got[1])


def test_reset_needs_a_connected_sim():
    with pytest.raises(RuntimeError, match="SimHobbs is not connected; call connect\\(\\) first"):
        SimHobbs(render=False).reset()


def test_settle_until_still_stops_when_the_face_is_still():
    robot = load_motor_layout()
    cmd = robot.rest.copy()
    cmd[robot.motor_index["jaw_open"]] = 0.9
    with SimHobbs(render=False) as sim:
        held = sim.settle_until_still(cmd, vertex_speed=1e-3, horn_speed=0.01, max_seconds=2.0)
        assert 0.1 < held < 2.0  # the jaw travels, then the skin comes to rest before the cap
        x = sim.data.flexvert_xpos.copy()
        sim.send_action(cmd)
        moved = np.max(np.abs(sim.data.flexvert_xpos - x)) * sim.fps
        assert moved < 1e-3  # still means still: one more frame moves no vertex faster than the tolerance
        assert np.abs(sim.motor_positions()[robot.motor_index["jaw_open"]] - 0.9) < 0.02
        # already still: one frame is enough
        assert sim.settle_until_still(cmd, vertex_speed=1e-3, horn_speed=0.01) == pytest.approx(1 / sim.fps)


def test_settle_until_still_respects_its_bounds():
    robot = load_motor_layout()
    cmd = robot.rest.copy()
    cmd[robot.motor_index["jaw_open"]] = 1.0
    with SimHobbs(render=False) as sim:
        # an impossible tolerance runs to the cap; a minimum hold is honoured even when the face is still
        assert sim.settle_until_still(cmd, vertex_speed=0.0, max_seconds=0.3) == pytest.approx(0.3)
        assert sim.settle_until_still(cmd, min_seconds=0.2, vertex_speed=1.0, horn_speed=10.0) == pytest.approx(0.2)
