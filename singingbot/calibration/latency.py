"""Measure command-to-perceived-face latency per channel group from step responses."""

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from singingbot.calibration.perception import ExtractorClock
from singingbot.errors import ConfigError, NoFaceError
from singingbot.io.outputs import write_text
from singingbot.mapping.config import MappingConfig
from singingbot.mapping.slew import safe_commands
from singingbot.vocabulary import ARKIT_INDEX

PROBES: dict[str, tuple[str, ...]] = {
    "jaw": ("jawOpen",),
    "lips": ("mouthSmileLeft", "mouthSmileRight"),
    "lids": ("eyeBlinkLeft", "eyeBlinkRight"),
    "brows": ("browInnerUp",),
}
"""Latency group -> mapping functions posed together at their strongest anchor for the step test."""
LOW_LEVEL, HIGH_LEVEL = 0.25, 0.75
"""The step test alternates between these fractions of the probe pose (from rest)."""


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


def _half_crossing(signal: np.ndarray, e: int, end: int) -> float | None:
    """Frames after ``e - 1`` at which ``signal`` covers half of its step over [e - 1, end - 1]."""
    before, after = signal[e - 1], signal[end - 1]
    if abs(after - before) < 0.05:
        return None  # no visible step
    r = (signal[e - 1 : end] - before) / (after - before)  # r[0] = 0 at frame e - 1
    k = int(np.argmax(r >= 0.5))
    return k - 1 + (0.5 - r[k - 1]) / (r[k] - r[k - 1])


def half_rise_lag(commanded: np.ndarray, perceived: np.ndarray, reference: np.ndarray | None = None) -> float:
    """Mean frames by which ``perceived`` covers half of each step later than ``reference`` does.

    ``commanded`` is the 0/1 wave whose edges delimit the steps. Each step is measured from the
    level just before its edge to the level just before the next edge; crossings are linearly
    interpolated between frames. ``reference`` defaults to ``commanded`` itself (an ideal step,
    crossing half-way between the frame before the edge and the edge frame), so an instant face has
    lag 0 and a pure delay of d frames has lag d. Pass the slew-limited command progress as
    ``reference`` to leave out the ramp time that the command itself already contains.
    """
    reference = commanded if reference is None else reference
    edges = np.flatnonzero(np.diff(commanded) != 0) + 1
    bounds = np.r_[edges, len(commanded)]
    lags = []
    for e, end in zip(bounds[:-1], bounds[1:], strict=True):
        seen, sent = _half_crossing(perceived, e, end), _half_crossing(reference, e, end)
        if seen is not None and sent is not None:
            lags.append(seen - sent)
    return float(np.mean(lags)) if lags else float("nan")


def step_response(
    sim: Any, clock: ExtractorClock, config: MappingConfig, group: str, *, hold_frames: int = 15, cycles: int = 3
) -> StepResponse:
    """Drive ``sim`` (``send_action`` advances one frame) with a rest/pose square wave and read each frame.

    ``clock`` wraps the extractor (one per run, so its timestamps keep increasing across groups).
    Raises NoFaceError if the extractor loses the face.
    """
    pose, cols = probe_pose(config, PROBES[group])
    commanded = np.tile(np.r_[np.zeros(hold_frames), np.ones(hold_frames)], cycles)
    commanded = np.r_[np.zeros(hold_frames), commanded]
    fps = float(getattr(sim, "fps", 30.0))
    # Send the step as the mapping would: rate-limited. Its ramp is in the command already, so the
    # lag is measured against the command's own progress, not against the ideal step.
    # Steps between 25 % and 75 % of the pose: the reading is closer to linear there than near
    # rest (dead zone) or near the top (saturation), which would bias the half-way crossing.
    level = np.where(commanded > 0, HIGH_LEVEL, LOW_LEVEL)[:, None]
    targets = config.rest + level * (pose - config.rest)
    commands = safe_commands(targets, fps, config.robot.max_slew_per_s, config.rest)
    main = int(np.argmax(np.abs(pose - config.rest)))
    progress = (commands[:, main] - config.rest[main]) / (pose[main] - config.rest[main])
    sim.settle(targets[0], seconds=0.5)
    perceived = np.empty(len(commanded))
    for t, command in enumerate(commands):
        sim.send_action(command)
        weights = clock.read(sim.get_observation()["image"])
        if weights is None:
            raise NoFaceError(f"latency: no face found at frame {t} of the {group} step test")
        perceived[t] = weights[cols].mean()
    return StepResponse(group, commanded, perceived, half_rise_lag(commanded, perceived, progress), fps)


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
    write_text(path, text)
