"""The reference runs of the simulated head: what the goldens (``tests/test_sim_flex_golden.py``,
``tests/test_sim_render.py``) and the engine comparison (``benchmarks/engine_equivalence.py``) replay.

- :func:`seeded_commands` + :func:`flex_trajectory`: the skin's flex vertex positions along a seeded random
  command sequence (new pose every ``every`` frames, noise on every motor every frame);
- :func:`pose_frames`: the reference poses (:mod:`singingbot.sim.poses`), each held after a rest, rendered.
"""

import numpy as np

FLEX_FRAMES, FLEX_EVERY, FLEX_SEED = 120, 20, 22
"""The flex golden's sequence: 120 frames at 30 fps, a new random pose (and a checkpoint) every 20, seed 22."""
REST_S, HOLD_S = 0.5, 0.8
"""Seconds of rest before each reference pose, and seconds the pose is held before the frame is rendered."""


def seeded_commands(n_frames: int = FLEX_FRAMES, *, every: int = FLEX_EVERY, seed: int = FLEX_SEED) -> np.ndarray:
    """(n_frames, 32) normalized commands in [0, 1]: a random pose every ``every`` frames plus per-frame noise
    (standard deviation 0.05), from ``numpy.random.default_rng(seed)``."""
    rng = np.random.default_rng(seed)
    targets = np.repeat(rng.random((n_frames // every, 32)), every, axis=0)
    return np.clip(targets + rng.normal(0.0, 0.05, targets.shape), 0.0, 1.0)


def flex_trajectory(
    commands: np.ndarray, *, every: int = FLEX_EVERY, fps: float = 30.0
) -> tuple[np.ndarray, dict[str, int]]:
    """Play ``commands`` (one per frame) on a physics-only sim; return ``flexvert_xpos`` (m) after every
    ``every``-th frame, shape (len(commands) // every, nflexvert, 3), and the sim's MuJoCo warnings."""
    from singingbot.sim.hobbs import SimHobbs

    out = []
    with SimHobbs(render=False, fps=fps) as sim:
        for i, cmd in enumerate(commands):
            sim.send_action(cmd)
            if (i + 1) % every == 0:
                out.append(sim.data.flexvert_xpos.copy())
        return np.array(out), sim.warnings()


def pose_frames(size: int, *, fps: float = 30.0) -> tuple[dict[str, np.ndarray], dict[str, int]]:
    """Each reference pose held :data:`HOLD_S` s after :data:`REST_S` s of rest, rendered at ``size`` px:
    ({pose: (size, size, 3) uint8}, the sim's MuJoCo warnings at the end)."""
    from singingbot.sim.hobbs import SimHobbs
    from singingbot.sim.poses import POSES, pose_command

    frames = {}
    with SimHobbs(size=size, fps=fps) as sim:
        rest = pose_command("rest", robot=sim.robot)
        for name in POSES:
            sim.settle(rest, seconds=REST_S)
            sim.settle(pose_command(name, robot=sim.robot), seconds=HOLD_S)
            frames[name] = sim.render()
        return frames, sim.warnings()
