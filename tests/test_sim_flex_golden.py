"""The skin's flex vertex positions on a fixed command sequence equal those MuJoCo 4.0.0 computed.

``tests/golden/sim/flex_vertices.npz`` holds a seeded 120-frame command sequence (new random pose every
20 frames, noise on every motor every frame) and ``flexvert_xpos`` (m) after every 20th frame, computed
under MuJoCo 4.0.0 from this project's model. The test replays the stored commands on the installed
MuJoCo, so an engine upgrade that changes what the face does fails here.

Regenerate only after an intended model change (say so in the commit), under MuJoCo 4.0.0 or the version
named in the commit: ``SINGINGBOT_UPDATE_GOLDEN=1 MUJOCO_GL=egl pytest tests/test_sim_flex_golden.py``.
"""

import os

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from singingbot.motor_layout import default_layout  # noqa: E402
from singingbot.paths import project_root  # noqa: E402
from singingbot.sim import reference_runs  # noqa: E402
from singingbot.sim.reference_runs import seeded_commands  # noqa: E402

GOLDEN = project_root() / "tests" / "golden" / "sim" / "flex_vertices.npz"
UPDATE = os.environ.get("SINGINGBOT_UPDATE_GOLDEN") == "1"
N_FRAMES, EVERY, SEED = 120, 20, 22
# 4.0.0 vs 4.2.0 differ by at most 1.1e-9 m (SIMD reorders floating-point sums). 1 um is 1000x that, 500x
# below the timestep's own error (0.5 mm RMS at dt 1/120 vs 1/500 s, docs/performance.md) and 1/800 of a
# pixel at 256 px (~0.8 mm a pixel on the face); the sequence moves vertices 17-40 mm between checkpoints.
TOL_M = 1e-6


def golden_commands() -> np.ndarray:
    """(N_FRAMES, 32) normalized commands: a random pose every EVERY frames plus per-frame noise, seeded."""
    return seeded_commands(N_FRAMES, every=EVERY, seed=SEED)


def flex_trajectory(commands: np.ndarray) -> tuple[np.ndarray, dict[str, int]]:
    """``flexvert_xpos`` (m) after every EVERY-th frame, shape (len(commands) // EVERY, nflexvert, 3), and warnings."""
    return reference_runs.flex_trajectory(commands, every=EVERY, fps=30.0)


@pytest.fixture(scope="module")
def golden():
    if UPDATE:
        commands = golden_commands()
        xpos, _ = flex_trajectory(commands)
        np.savez_compressed(GOLDEN, commands=commands, flexvert_xpos=xpos, mujoco_version=mujoco.__version__)
    with np.load(GOLDEN) as z:
        return {k: z[k] for k in z.files}


def test_golden_was_made_by_mujoco_4_0_from_the_seeded_commands(golden):
    assert str(golden["mujoco_version"]) == "4.0.0" or UPDATE
    np.testing.assert_array_equal(golden["commands"], golden_commands())


def test_flex_vertices_match_mujoco_4_0(golden):
    xpos, warnings = flex_trajectory(golden["commands"])
    assert warnings == {}
    assert xpos.shape == golden["flexvert_xpos"].shape
    err = np.abs(xpos - golden["flexvert_xpos"]).max(axis=(1, 2))
    assert err.max() < TOL_M, f"max vertex difference per checkpoint (m): {err}"


def test_tolerance_catches_a_one_frame_change(golden):
    """The jaw commanded 0.02 off for one frame (the servo's slew limit absorbs most of it) still moves the skin
    25 um at the next checkpoint, 25x the tolerance."""
    commands = golden["commands"][:EVERY].copy()
    jaw, k = default_layout().motor_index["jaw_open"], EVERY - 5
    commands[k, jaw] += 0.02 if commands[k, jaw] < 0.5 else -0.02
    xpos, _ = flex_trajectory(commands)
    assert np.abs(xpos[0] - golden["flexvert_xpos"][0]).max() > 10 * TOL_M


def test_tolerance_catches_one_frame_of_latency(golden):
    """The same commands one frame late put the skin millimetres away."""
    commands = np.vstack([golden["commands"][:1], golden["commands"][: EVERY - 1]])
    xpos, _ = flex_trajectory(commands)
    assert np.abs(xpos[0] - golden["flexvert_xpos"][0]).max() > 1000 * TOL_M
