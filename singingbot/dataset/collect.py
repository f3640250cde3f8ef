"""Collect one chunk of (motor command, perceived blendshapes) pairs with one sim and one face extractor.

Commands are uniform in [0, 1] per motor (the normalized command spans each motor's full range; neck included),
drawn from ``SeedSequence([seed, chunk_index])`` so a chunk is the same whoever computes it and whenever.
:func:`collect_chunk` holds commands in the order given (the runner gives them as drawn, or in the chunk's
nearest-neighbour chain, :mod:`singingbot.dataset.order`). Each command is held on the sim until the face is still
(``sim.settle_until_still(cmd)``; or for a fixed time, ``sim.settle(cmd, seconds)``), the face is rendered
(``sim.get_observation()["image"]``) and read by the extractor. Frames get timestamps 1 s apart, so the extractor's
VIDEO-mode clock always increases.
"""

import time
from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from singingbot.dataset.pairs import N_BLENDSHAPES, PairedData
from singingbot.motor_layout import MotorLayout, default_layout

FRAME_GAP_MS = 1000


class SimLike(Protocol):
    def settle(self, cmd: np.ndarray, seconds: float = 0.5) -> Any: ...
    def settle_until_still(self, cmd: np.ndarray) -> float: ...
    def get_observation(self) -> dict: ...


class ExtractorLike(Protocol):
    def detect(self, rgb: np.ndarray, timestamp_ms: int) -> Any: ...


def chunk_commands(seed: int, chunk_index: int, n: int, *, layout: MotorLayout | None = None) -> np.ndarray:
    """The ``n`` commands (n, n_motors) of chunk ``chunk_index``: uniform in [0, 1], deterministic.

    ``layout`` is the head (default: the default head's 32 motors).
    """
    n_motors = (layout or default_layout()).n_motors
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), int(chunk_index)]))
    return rng.uniform(0.0, 1.0, size=(n, n_motors))


def collect_chunk(
    sim: SimLike,
    extractor: ExtractorLike,
    commands: np.ndarray,
    settle_s: float | str,
    clock_ms: list[int],
    on_sample: Callable[[], None] | None = None,
    *,
    layout: MotorLayout | None = None,
) -> PairedData:
    """Settle, render and read every command; ``clock_ms`` ([int]) carries the extractor's last timestamp.

    ``settle_s``: ``"still"`` holds each command until the face is still; a number holds it that many seconds.
    Returns pairs with ``detected=False`` and zero weights/pose where the extractor found no face; ``meta``
    holds the collection time and the seconds of physics held per sample (mean and max). ``layout`` is the head
    whose motors the commands' columns are (default: the default head).
    """
    layout = layout or default_layout()
    n = len(commands)
    weights = np.zeros((n, N_BLENDSHAPES))
    head = np.zeros((n, 3))
    detected = np.zeros(n, bool)
    conf = np.zeros(n)
    achieved = np.zeros((n, layout.n_motors))
    held = np.zeros(n)
    t0 = time.perf_counter()
    for i, cmd in enumerate(commands):
        if settle_s == "still":
            held[i] = sim.settle_until_still(cmd)
        else:
            sim.settle(cmd, seconds=float(settle_s))
            held[i] = float(settle_s)
        obs = sim.get_observation()
        achieved[i] = np.clip(np.asarray(obs["motor_positions"], dtype=np.float64), 0.0, 1.0)
        clock_ms[0] += FRAME_GAP_MS
        face = extractor.detect(obs["image"], clock_ms[0])
        if face is not None:
            weights[i], head[i], conf[i], detected[i] = face.weights, face.head_pose, face.confidence, True
        if on_sample is not None:
            on_sample()
    meta = {"seconds": time.perf_counter() - t0, "held_mean_s": float(held.mean()), "held_max_s": float(held.max())}
    return PairedData(commands, weights, head, detected, conf, meta=meta, achieved=achieved, layout=layout)
