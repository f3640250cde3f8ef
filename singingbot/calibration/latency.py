"""Measure command-to-perceived-face latency per channel group from step responses."""

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from singingbot.calibration.perception import ExtractorClock
from singingbot.errors import ConfigError, NoFaceError
from singingbot.mapping.config import MappingConfig
from singingbot.vocabulary import ARKIT_INDEX

PROBES: dict[str, tuple[str, ...]] = {
    "jaw": ("jawOpen",),
    "lips": ("mouthSmileLeft", "mouthSmileRight"),
    "lids": ("eyeBlinkLeft", "eyeBlinkRight"),
    "brows": ("browInnerUp",),
}
"""Latency group -> mapping functions posed together at their strongest anchor for the step test."""


@dataclass(frozen=True)
class StepResponse:
    """One group's step test: commanded 0/1 wave, perceived channel and the measured lag."""

    group: str
    commanded: np.ndarray
    perceived: np.ndarray
    lag_frames: float
    fps: float

    @property
    def lag_s(self) -> float:
        return self.lag_frames / self.fps


def probe_pose(config: MappingConfig, functions: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """The pose (32,) with each function at its top anchor, and the ARKit columns it should move."""
    pose = config.rest.copy()
    cols = []
    for f in config.functions:
        if f.name in functions:
            pose += f.function.deltas[-1]
            cols += [ARKIT_INDEX[n] for n in f.inputs]
    return np.clip(pose, 0.0, 1.0), np.array(cols)


def half_rise_lag(commanded: np.ndarray, perceived: np.ndarray) -> float:
    """Mean frames from each command edge until the perceived signal has covered half of its step.

    Each edge's step is measured from the level just before the edge to the level just before the
    next edge (the settled response); the crossing is linearly interpolated between frames and
    counted from where an instant face would cross (half-way between the frame before the edge and
    the edge frame ``e``, the first frame rendered after the command changed). So an instant face
    has lag 0 and a pure delay of d frames has lag d.
    """
    edges = np.flatnonzero(np.diff(commanded) != 0) + 1
    bounds = np.r_[edges, len(commanded)]
    lags = []
    for e, end in zip(bounds[:-1], bounds[1:], strict=True):
        before = perceived[e - 1]
        after = perceived[end - 1]
        if abs(after - before) < 0.05:
            continue  # the face did not visibly follow this step
        r = (perceived[e - 1 : end] - before) / (after - before)  # r[0] = 0 at frame e - 1
        k = int(np.argmax(r >= 0.5))
        crossing = k - 1 + (0.5 - r[k - 1]) / (r[k] - r[k - 1])  # frames after frame e - 1
        lags.append(crossing - 0.5)  # an instant face crosses half-way at e - 0.5
    return float(np.mean(lags)) if lags else float("nan")


def step_response(
    sim: Any, clock: ExtractorClock, config: MappingConfig, group: str, hold_frames: int = 15, cycles: int = 3
) -> StepResponse:
    """Drive ``sim`` (``send_action`` advances one frame) with a rest/pose square wave and read each frame.

    ``clock`` wraps the extractor (one per run, so its timestamps keep increasing across groups).
    Raises NoFaceError if the extractor loses the face.
    """
    pose, cols = probe_pose(config, PROBES[group])
    commanded = np.tile(np.r_[np.zeros(hold_frames), np.ones(hold_frames)], cycles)
    commanded = np.r_[np.zeros(hold_frames), commanded]
    sim.settle(config.rest, seconds=0.5)
    perceived = np.empty(len(commanded))
    fps = float(getattr(sim, "fps", 30.0))
    for t, c in enumerate(commanded):
        sim.send_action(pose if c else config.rest)
        weights = clock.read(sim.get_observation()["image"])
        if weights is None:
            raise NoFaceError(f"latency: no face found at frame {t} of the {group} step test")
        perceived[t] = weights[cols].mean()
    return StepResponse(group, commanded, perceived, half_rise_lag(commanded, perceived), fps)


def write_latency(robot_path: str | Path, latency_s: dict[str, float]) -> None:
    """Set ``latency_s`` in a robot config file in place, keeping its comments and layout."""
    path = Path(robot_path)
    text = path.read_text()
    entries = ", ".join(f"{g}: {v:.4f}" for g, v in latency_s.items())
    line = f"latency_s: {{{entries}}}  # measured by `singingbot latency` (command -> perceived face, seconds)"
    if re.search(r"^latency_s:.*$", text, flags=re.M):
        text = re.sub(r"^latency_s:.*$", line, text, flags=re.M)
    elif re.search(r"^motors:", text, flags=re.M):
        text = re.sub(r"^motors:", line + "\nmotors:", text, count=1, flags=re.M)
    else:
        raise ConfigError(f"{path}: key 'motors': not found; is this a robot config?")
    path.write_text(text)
