"""Closed loop: render the simulated Hobbs face with its jaw cycling, extract it, recover the cycle.

Needs ``singingbot.sim.SimHobbs`` (contract in docs/CONTRACTS.md); skips until it exists.
"""

import os

import numpy as np
import pytest

from singingbot.io.video import Mp4Writer
from singingbot.motor_layout import default_layout, load_motor_layout
from singingbot.sources import extract_video

FPS = 30.0
PERIOD_S = 1.5
SECONDS = 4.5


@pytest.mark.slow
def test_extractor_recovers_simulated_jaw_cycle(tmp_path):
    os.environ.setdefault("MUJOCO_GL", "egl")
    sim_mod = pytest.importorskip("singingbot.sim")
    SimHobbs = getattr(sim_mod, "SimHobbs", None)
    if SimHobbs is None:  # not exported yet: the module that defines it, if present
        SimHobbs = getattr(pytest.importorskip("singingbot.sim.hobbs"), "SimHobbs", None)
    if SimHobbs is None:
        pytest.skip("singingbot.sim.SimHobbs does not exist")
    rest = load_motor_layout().rest.copy()
    jaw = default_layout().motor_index["jaw_open"]
    n = int(SECONDS * FPS)
    commanded = 0.45 - 0.45 * np.cos(2 * np.pi * np.arange(n) / (PERIOD_S * FPS))  # 0 .. 0.9
    sim = SimHobbs(size=256, fps=FPS, seed=0)
    sim.connect()
    path = tmp_path / "jaw.mp4"
    try:
        sim.settle(rest, seconds=0.5)
        with Mp4Writer(path, FPS, 256, 256) as writer:
            for value in commanded:
                cmd = rest.copy()
                cmd[jaw] = value
                sim.send_action(np.clip(cmd, 0.0, 1.0))
                writer.write(sim.get_observation()["image"])
    finally:
        sim.disconnect()
    track = extract_video(path, fps=FPS, quiet=True)
    assert track.metadata["frames_detected"] >= 0.9 * n
    seen = track.channel("jawOpen")[:n]
    best = max(np.corrcoef(commanded[: n - lag], seen[lag:])[0, 1] for lag in range(0, 7))
    print(f"jaw cycle: correlation {best:.3f}, jawOpen range {seen.min():.2f}-{seen.max():.2f}")
    assert best > 0.8
