"""A tiny deterministic stand-in for SimHobbs + FaceExtractor (tests, dry runs: ``singingbot dataset --fake``).

The fake sim "renders" the command into a 4x8 image (one motor per pixel, 8-bit), the fake extractor decodes it
and reports blendshapes ``clip(decoded @ mixing_matrix(n_motors), 0, 1)`` with a fixed seeded mixing matrix, head pose from the three
neck motors, and **no face** whenever the first motor's command exceeds ``no_face_above``. It enforces the real
extractor's rule that timestamps increase strictly, and can be told to crash after a number of samples per
process (env ``SINGINGBOT_FAKE_FAIL_AFTER``, to test resuming; an env var so the chunk plan stays the same), and
be slowed down by ``SINGINGBOT_FAKE_DELAY_S`` seconds per sample (to interrupt a run in the middle, in tests).
"""

import os
import time

import numpy as np

from singingbot.dataset.pairs import N_BLENDSHAPES
from singingbot.motor_layout import default_layout

MIX_SEED = 12345


def mixing_matrix(n_motors: int) -> np.ndarray:
    """The fixed seeded (n_motors, 52) matrix that turns decoded motor positions into blendshape weights."""
    return np.random.default_rng(MIX_SEED).uniform(0.0, 2.0 / n_motors * 1.5, size=(n_motors, N_BLENDSHAPES))


class _Face:
    def __init__(self, weights: np.ndarray, head_pose: np.ndarray, confidence: float):
        self.weights, self.head_pose, self.confidence = weights, head_pose, confidence


class FakeSim:
    def __init__(self, fail_after: int | None = None, delay_s: float = 0.0):
        self.cmd = np.zeros(default_layout().n_motors)
        self.samples = 0
        self.fail_after = fail_after
        self.delay_s = delay_s

    def settle(self, cmd: np.ndarray, seconds: float = 0.5) -> None:
        if self.fail_after is not None and self.samples >= self.fail_after:
            raise RuntimeError(f"fake sim: simulated crash after {self.samples} samples")
        if self.delay_s:
            time.sleep(self.delay_s)
        self.cmd = np.clip(np.asarray(cmd, dtype=np.float64), 0.0, 1.0)
        self.samples += 1

    def settle_until_still(self, cmd: np.ndarray) -> float:
        self.settle(cmd)
        return 1 / 30

    def get_observation(self) -> dict:
        img = np.zeros((4, 8, 3), np.uint8)
        img[..., 0] = np.round(self.cmd * 255).astype(np.uint8).reshape(4, 8)
        return {"motor_positions": self.cmd.copy(), "image": img}


class FakeExtractor:
    def __init__(self, no_face_above: float = 0.9):
        self.no_face_above = no_face_above
        self.last_ms: int | None = None
        layout = default_layout()
        self.mix = mixing_matrix(layout.n_motors)
        self.neck = [layout.motor_index[m] for m in layout.neck_motors][:3]

    def detect(self, rgb: np.ndarray, timestamp_ms: int) -> _Face | None:
        if self.last_ms is not None and timestamp_ms <= self.last_ms:
            raise ValueError(f"timestamp {timestamp_ms} ms does not increase after {self.last_ms} ms")
        self.last_ms = timestamp_ms
        decoded = rgb[..., 0].reshape(-1).astype(np.float64) / 255.0
        if decoded[0] > self.no_face_above:
            return None
        weights = np.clip(decoded @ self.mix, 0.0, 1.0)
        head = (decoded[self.neck] - 0.5) * 0.6  # +-0.3 rad
        return _Face(weights, head, 0.99)


class FakeRig:
    """Fake sim + extractor with the :class:`~singingbot.dataset.rig.SimRig` interface."""

    def __init__(self, no_face_above: float = 0.9):
        env = os.environ.get("SINGINGBOT_FAKE_FAIL_AFTER")
        delay = float(os.environ.get("SINGINGBOT_FAKE_DELAY_S") or 0.0)
        self.sim = FakeSim(int(env) if env else None, delay)
        self.extractor = FakeExtractor(no_face_above)
        self.clock_ms = [0]
        self.resets = 0

    def reset(self) -> None:
        self.sim.cmd = np.zeros(default_layout().n_motors)
        self.resets += 1

    def close(self) -> None:
        pass
