"""What calibration aims at: one target per (mapped blendshape, anchor intensity).

Left/right functions with the same stem and the same anchor intensities (``mouthSmileLeft`` and
``mouthSmileRight``) are calibrated *together*: the face is posed symmetrically and both channels
must read the intensity. MediaPipe reads one-sided expressions far weaker than symmetric ones, and
an animator sets a symmetric smile too; under Eq. 4 the two halves add up to that pose again.
"""

from dataclasses import dataclass

import numpy as np

from singingbot.errors import ConfigError
from singingbot.mapping.config import MappingConfig, MappingFunction, did_you_mean
from singingbot.vocabulary import ARKIT_INDEX

KEY_CHANNELS: tuple[str, ...] = (
    "jawOpen", "mouthFunnel", "mouthPucker", "mouthSmileLeft", "mouthSmileRight",
    "mouthStretchLeft", "mouthStretchRight", "eyeBlinkLeft", "eyeBlinkRight", "browInnerUp",
    "browOuterUpLeft", "browOuterUpRight", "browDownLeft", "browDownRight",
    "noseSneerLeft", "noseSneerRight",
)  # fmt: skip
"""Channels whose calibration is reported, and whose drift from rest counts as a side effect."""

CHANNEL_GROUPS: dict[str, tuple[str, ...]] = {
    "jawOpen": ("jawOpen",),
    "mouthFunnel": ("mouthFunnel",),
    "mouthPucker": ("mouthPucker",),
    "mouthSmile": ("mouthSmileLeft", "mouthSmileRight"),
    "mouthStretch": ("mouthStretchLeft", "mouthStretchRight"),
    "eyeBlink": ("eyeBlinkLeft", "eyeBlinkRight"),
    "browInnerUp": ("browInnerUp",),
    "browOuterUp": ("browOuterUpLeft", "browOuterUpRight"),
    "browDown": ("browDownLeft", "browDownRight"),
}
"""The channel groups the mapping drives (a name -> its channels, L and R together), each posed or held as one."""


@dataclass(frozen=True)
class AnchorTarget:
    """One anchor (or a symmetric pair of anchors) to calibrate.

    Attributes
    ----------
    functions : tuple of str
        Mapping functions whose anchor this is (one, or a Left/Right pair).
    inputs : tuple of str
        ARKit channels whose mean should read ``intensity``.
    anchor : int
        Index of the anchor within each function.
    intensity : float
        Target reading in (0, 1].
    motors : np.ndarray of int
        Motors the search may move: those the functions' anchors move (their semantics).
    owners : tuple of tuple of str
        For each entry of ``motors``, the functions that move it (its delta is shared between them).
    start : np.ndarray, shape (32,)
        The current pose (rest + the functions' deltas at this anchor), where the search starts.
    alternatives : tuple of np.ndarray, shape (32,) each
        Other starting poses tried first (the better one is searched from): for an anchor below the
        strongest, rest + (intensity / strongest intensity) x the strongest anchor's delta.
    rest : np.ndarray, shape (32,), optional
        The config's rest command (the search tries the motors furthest from it first).
    """

    functions: tuple[str, ...]
    inputs: tuple[str, ...]
    anchor: int
    intensity: float
    motors: np.ndarray
    owners: tuple[tuple[str, ...], ...]
    start: np.ndarray
    alternatives: tuple[np.ndarray, ...] = ()
    rest: np.ndarray | None = None

    @property
    def name(self) -> str:
        """``jawOpen``, or ``mouthSmile[L+R]`` for a pair."""
        if len(self.functions) == 2:
            return self.functions[0].removesuffix("Left") + "[L+R]"
        return self.functions[0]

    @property
    def key(self) -> str:
        return f"{self.name}@{self.intensity:g}"

    @property
    def input_columns(self) -> np.ndarray:
        return np.array([ARKIT_INDEX[n] for n in self.inputs])


def _moved(f: MappingFunction) -> np.ndarray:
    return np.flatnonzero(np.any(np.abs(f.function.deltas) > 1e-9, axis=0))


def _groups(config: MappingConfig, pair_sides: bool) -> list[tuple[MappingFunction, ...]]:
    by_name = {f.name: f for f in config.functions}
    groups, used = [], set()
    for f in config.functions:
        if f.name in used:
            continue
        partner = by_name.get(f.name.removesuffix("Left") + "Right") if f.name.endswith("Left") else None
        if pair_sides and partner is not None and np.array_equal(partner.function.intensities, f.function.intensities):
            groups.append((f, partner))
            used |= {f.name, partner.name}
        else:
            groups.append((f,))
            used.add(f.name)
    return groups


def anchor_targets(
    config: MappingConfig, *, functions: list[str] | None = None, pair_sides: bool = True
) -> list[AnchorTarget]:
    """Every anchor of every mapping function (or of the named ones, by function name or pair stem).

    With ``pair_sides`` (default), Left/Right functions become one symmetric target per anchor.
    Raises ConfigError for a name that is neither a function of ``config`` nor a Left/Right stem.
    """
    wanted = set(functions) if functions else None
    known = [f.name for f in config.functions]
    known += sorted({n.removesuffix("Left") for n in known if n.endswith("Left")})
    for name in functions or []:
        if name not in known:
            raise ConfigError(f"{config.path}: no mapping function '{name}'{did_you_mean(name, known)}")
    targets = []
    for group in _groups(config, pair_sides):
        names = tuple(f.name for f in group)
        stem = names[0].removesuffix("Left")
        if wanted is not None and not (wanted & set(names) or stem in wanted):
            continue
        moved = sorted(set(np.concatenate([_moved(f) for f in group]).tolist()))
        owners = tuple(tuple(f.name for f in group if m in set(_moved(f).tolist())) for m in moved)
        inputs = tuple(n for f in group for n in f.inputs)
        betas = group[0].function.intensities
        strongest = np.clip(config.rest + sum(f.function.deltas[-1] for f in group), 0.0, 1.0)
        for k, beta in enumerate(betas):
            start = np.clip(config.rest + sum(f.function.deltas[k] for f in group), 0.0, 1.0)
            scaled = config.rest + (beta / betas[-1]) * (strongest - config.rest)
            alternatives = (scaled,) if k < len(betas) - 1 and not np.allclose(scaled, start) else ()
            targets.append(
                AnchorTarget(
                    names, inputs, k, float(beta), np.array(moved, dtype=int), owners, start, alternatives, config.rest
                )
            )
    return targets
