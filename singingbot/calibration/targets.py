"""What calibration aims at: one target per (mapped blendshape, anchor intensity)."""

from dataclasses import dataclass

import numpy as np

from singingbot.mapping.config import MappingConfig
from singingbot.vocabulary import ARKIT_INDEX

KEY_CHANNELS: tuple[str, ...] = (
    "jawOpen", "mouthFunnel", "mouthPucker", "mouthSmileLeft", "mouthSmileRight",
    "mouthStretchLeft", "mouthStretchRight", "eyeBlinkLeft", "eyeBlinkRight", "browInnerUp",
    "browOuterUpLeft", "browOuterUpRight", "browDownLeft", "browDownRight",
    "noseSneerLeft", "noseSneerRight",
)  # fmt: skip
"""Channels whose calibration is reported, and whose drift from rest counts as a side effect."""


@dataclass(frozen=True)
class AnchorTarget:
    """One anchor to calibrate.

    Attributes
    ----------
    function : str
        Mapping function name (a blendshape, or a merged pair such as ``noseSneer``).
    inputs : tuple of str
        ARKit channels whose mean should read ``intensity``.
    anchor : int
        Index of the anchor within the function.
    intensity : float
        Target reading in (0, 1].
    motors : np.ndarray of int
        Motors the search may move: those the function's anchors move (its semantics).
    start : np.ndarray, shape (32,)
        The anchor's current pose (rest + delta), where the search starts.
    """

    function: str
    inputs: tuple[str, ...]
    anchor: int
    intensity: float
    motors: np.ndarray
    start: np.ndarray

    @property
    def key(self) -> str:
        return f"{self.function}@{self.intensity:g}"

    @property
    def input_columns(self) -> np.ndarray:
        return np.array([ARKIT_INDEX[n] for n in self.inputs])


def anchor_targets(config: MappingConfig, functions: list[str] | None = None) -> list[AnchorTarget]:
    """Every anchor of every mapping function (or of the named ones), in config order."""
    wanted = set(functions) if functions else None
    targets = []
    for f in config.functions:
        if wanted is not None and f.name not in wanted:
            continue
        moved = np.flatnonzero(np.any(np.abs(f.function.deltas) > 1e-9, axis=0))
        for k, beta in enumerate(f.function.intensities):
            start = np.clip(config.rest + f.function.deltas[k], 0.0, 1.0)
            targets.append(AnchorTarget(f.name, f.inputs, k, float(beta), moved, start))
    return targets
