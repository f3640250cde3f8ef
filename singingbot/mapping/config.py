"""Reading a BS2Action mapping config (YAML) into validated arrays.

Layout (see ``singingbot/data/configs/bs2action.yaml`` for the shipped one)::

    robot: hobbs.yaml            # robot config, relative to this file
    rest: {}                     # overrides of the robot config's rest pose (pose file or inline)
    units: normalized            # units of inline poses: normalized | degrees
    blendshapes:                 # one entry per mapped ARKit blendshape
      jawOpen:
        - {intensity: 0.5, pose: {jaw_open: 0.5}}
        - {intensity: 1.0, pose: poses/jaw_open_100.yaml}
    merged:                      # pairs that share an actuator: input = mean of the pair
      noseSneer: {inputs: [noseSneerLeft, noseSneerRight], anchors: [...]}
    excluded:                    # blendshapes with no physical counterpart, with the reason
      cheekPuff: no actuator can puff the cheeks
    neck:                        # head pose -> neck motors, linear with limits
      neck_yaw: {source: head_yaw, scale: 1.0, limits: [0.05, 0.95]}

A pose names servo values for the motors it moves; a pose *file* may say ``units: degrees`` and
list them under ``servos:``. Degrees are normalized with each motor's ``range_deg``. An anchor's
contribution is its pose minus the rest pose, for the motors it names (others: 0).
Neck: ``command = rest + scale * degrees(head angle) / span_deg``, clipped to ``limits``.
Every one of the 52 ARKit names must appear exactly once: in ``blendshapes``, in one ``merged``
entry's ``inputs``, or in ``excluded``.
"""

import difflib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from singingbot.errors import ConfigError
from singingbot.mapping.piecewise import PiecewiseLinear
from singingbot.motor_layout import MotorLayout, load_motor_layout
from singingbot.paths import configs_dir
from singingbot.vocabulary import ARKIT_INDEX, ARKIT_NAMES, HEAD_POSE_NAMES
from singingbot.yaml_io import load_yaml, require_mapping, require_number

DEFAULT_MAPPING = "bs2action.yaml"
UNITS = ("normalized", "degrees")
_TOP_KEYS = {"robot", "rest", "units", "blendshapes", "merged", "excluded", "neck", "description"}


@dataclass(frozen=True)
class MappingFunction:
    """One ``Psi_j``: its name, the ARKit inputs averaged into its intensity, and the function."""

    name: str
    inputs: tuple[str, ...]
    function: PiecewiseLinear


@dataclass(frozen=True)
class NeckLink:
    """``command = rest + gain * angle_rad``, clipped to ``limits``, for one neck motor."""

    motor: str
    source: str
    gain_per_rad: float
    limits: tuple[float, float]


@dataclass(frozen=True)
class MappingConfig:
    """A validated BS2Action config."""

    robot: MotorLayout
    rest: np.ndarray
    functions: tuple[MappingFunction, ...]
    excluded: dict[str, str]
    neck: tuple[NeckLink, ...]
    path: Path


def did_you_mean(name: str, choices: tuple[str, ...] | list[str]) -> str:
    """`` (did you mean 'x'?)`` for the closest of ``choices``, or an empty string."""
    close = difflib.get_close_matches(name, choices, n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _read_pose(value: Any, base: Path, units: str, robot: MotorLayout, path: Path, key: str) -> dict[str, float]:
    """A pose (file name or inline mapping) -> {motor: normalized command}."""
    where = path
    if isinstance(value, str):
        where = (base / value).resolve()
        doc = load_yaml(where)
        doc = require_mapping(doc, where, "<top level>")
        if "servos" in doc:
            units = doc.get("units", "degrees")
            if units not in UNITS:
                raise ConfigError(f"{where}: key 'units': expected one of {UNITS}, got {units!r}")
            value = require_mapping(doc["servos"], where, "servos")
        else:
            value = doc
        key = "servos"
    value = require_mapping(value, where, key)
    pose = {}
    for motor, raw in value.items():
        if motor not in robot.motor_index:
            raise ConfigError(
                f"{where}: key '{key}.{motor}': unknown motor{did_you_mean(str(motor), robot.motor_names)}"
            )
        number = require_number(raw, where, f"{key}.{motor}")
        spec = robot.motor(motor)
        if units == "degrees":
            lo, hi = spec.range_deg
            if not lo - 1e-9 <= number <= hi + 1e-9:
                raise ConfigError(
                    f"{where}: key '{key}.{motor}': {number} degrees is outside the motor range [{lo:g}, {hi:g}]"
                )
            number = spec.to_normalized(number)
        elif not -1e-9 <= number <= 1 + 1e-9:
            raise ConfigError(f"{where}: key '{key}.{motor}': {number} is outside the normalized range [0, 1]")
        pose[motor] = float(np.clip(number, 0.0, 1.0))
    return pose


def _read_anchors(
    raw: Any, base: Path, units: str, robot: MotorLayout, rest: np.ndarray, path: Path, key: str
) -> PiecewiseLinear:
    if not isinstance(raw, list) or not raw:
        raise ConfigError(f"{path}: key '{key}': expected a non-empty list of {{intensity, pose}} anchors")
    intensities, deltas = [], []
    for k, anchor in enumerate(raw):
        akey = f"{key}[{k}]"
        anchor = require_mapping(anchor, path, akey)
        unknown = set(anchor) - {"intensity", "pose"}
        if unknown or "intensity" not in anchor or "pose" not in anchor:
            raise ConfigError(f"{path}: key '{akey}': expected exactly the keys 'intensity' and 'pose'")
        beta = require_number(anchor["intensity"], path, f"{akey}.intensity")
        if not 0 < beta <= 1:
            raise ConfigError(f"{path}: key '{akey}.intensity': expected a value in (0, 1], got {beta}")
        if intensities and beta <= intensities[-1]:
            raise ConfigError(
                f"{path}: key '{akey}.intensity': anchor intensities must increase, got {beta} after {intensities[-1]}"
            )
        pose = _read_pose(anchor["pose"], base, units, robot, path, f"{akey}.pose")
        delta = np.zeros(robot.n_motors)
        index = robot.motor_index
        for motor, cmd in pose.items():
            delta[index[motor]] = cmd - rest[index[motor]]
        intensities.append(beta)
        deltas.append(delta)
    return PiecewiseLinear(np.array(intensities), np.array(deltas))


def _check_blendshape(name: Any, path: Path, key: str) -> str:
    if name not in ARKIT_INDEX:
        raise ConfigError(f"{path}: key '{key}': unknown blendshape {name!r}{did_you_mean(str(name), ARKIT_NAMES)}")
    return name


def mapping_path(path: str | Path | None = None) -> Path:
    """The mapping config file a command reads: ``path``, or the default ``singingbot/data/configs/bs2action.yaml``."""
    return Path(path) if path is not None else configs_dir() / DEFAULT_MAPPING


def load_mapping_config(path: str | Path | None = None, *, layout: MotorLayout | None = None) -> MappingConfig:
    """Read and validate a mapping config (default ``singingbot/data/configs/bs2action.yaml``).

    ``layout``: the head it maps onto (default: the robot YAML its ``robot`` key names, else the default head's).

    Raises
    ------
    ConfigError
        Malformed YAML, unknown blendshape or motor names, non-increasing anchor intensities, poses
        outside the motor range, ARKit names covered twice or not at all; the one-line message names
        the file and the key.
    """
    path = mapping_path(path)
    base = path.resolve().parent
    doc = require_mapping(load_yaml(path), path, "<top level>")
    unknown = set(doc) - _TOP_KEYS
    if unknown:
        raise ConfigError(
            f"{path}: key {str(sorted(unknown)[0])!r}: unknown key; expected some of {', '.join(sorted(_TOP_KEYS))}"
        )
    robot = layout or load_motor_layout(base / doc["robot"] if "robot" in doc else None)
    units = doc.get("units", "normalized")
    if units not in UNITS:
        raise ConfigError(f"{path}: key 'units': expected one of {UNITS}, got {units!r}")
    rest = robot.rest.copy()
    if "rest" in doc:
        for motor, cmd in _read_pose(doc["rest"], base, units, robot, path, "rest").items():
            rest[robot.motor_index[motor]] = cmd

    functions, excluded = _read_functions(doc, base, units, robot, rest, path)
    neck = _read_neck(doc, robot, path)
    return MappingConfig(robot, rest, functions, excluded, neck, path)


def _read_functions(
    doc: dict, base: Path, units: str, robot: MotorLayout, rest: np.ndarray, path: Path
) -> tuple[tuple[MappingFunction, ...], dict[str, str]]:
    """The ``blendshapes``, ``merged`` and ``excluded`` sections: every ARKit name covered exactly once."""
    seen: dict[str, str] = {}

    def claim(name: str, key: str) -> None:
        if name in seen:
            raise ConfigError(f"{path}: key '{key}': blendshape '{name}' is already covered by '{seen[name]}'")
        seen[name] = key

    functions = []
    for name, anchors in require_mapping(doc.get("blendshapes", {}), path, "blendshapes").items():
        key = f"blendshapes.{name}"
        claim(_check_blendshape(name, path, key), key)
        fn = _read_anchors(anchors, base, units, robot, rest, path, key)
        functions.append(MappingFunction(name, (name,), fn))
    for name, entry in require_mapping(doc.get("merged", {}) or {}, path, "merged").items():
        key = f"merged.{name}"
        entry = require_mapping(entry, path, key)
        inputs = entry.get("inputs")
        if not (isinstance(inputs, list) and len(inputs) >= 2):
            raise ConfigError(f"{path}: key '{key}.inputs': expected a list of at least two blendshape names")
        for i, b in enumerate(inputs):
            claim(_check_blendshape(b, path, f"{key}.inputs[{i}]"), key)
        fn = _read_anchors(entry.get("anchors"), base, units, robot, rest, path, f"{key}.anchors")
        functions.append(MappingFunction(name, tuple(inputs), fn))
    excluded = {}
    for name, reason in require_mapping(doc.get("excluded", {}) or {}, path, "excluded").items():
        key = f"excluded.{name}"
        claim(_check_blendshape(name, path, key), key)
        excluded[name] = str(reason)
    missing = [n for n in ARKIT_NAMES if n not in seen]
    if missing:
        raise ConfigError(
            f"{path}: blendshape(s) {', '.join(missing)} not covered; map them under 'blendshapes'/'merged' or list them under 'excluded'"
        )
    return tuple(functions), excluded


def _read_neck(doc: dict, robot: MotorLayout, path: Path) -> tuple[NeckLink, ...]:
    """The ``neck`` section: head angle -> neck motor links."""
    neck = []
    for motor, entry in require_mapping(doc.get("neck", {}) or {}, path, "neck").items():
        key = f"neck.{motor}"
        if motor not in robot.neck_motors:
            raise ConfigError(f"{path}: key '{key}': expected a neck motor ({', '.join(robot.neck_motors)})")
        entry = require_mapping(entry, path, key)
        source = entry.get("source")
        if source not in HEAD_POSE_NAMES:
            raise ConfigError(
                f"{path}: key '{key}.source': expected one of {', '.join(HEAD_POSE_NAMES)}, got {source!r}"
            )
        scale = require_number(entry.get("scale", 1.0), path, f"{key}.scale")
        limits = entry.get("limits", [0.0, 1.0])
        if not (isinstance(limits, list) and len(limits) == 2):
            raise ConfigError(f"{path}: key '{key}.limits': expected [low, high] in [0, 1], got {limits!r}")
        lo, hi = (require_number(v, path, f"{key}.limits") for v in limits)
        if not 0 <= lo < hi <= 1:
            raise ConfigError(f"{path}: key '{key}.limits': expected 0 <= low < high <= 1, got [{lo}, {hi}]")
        gain = scale * np.degrees(1.0) / robot.motor(motor).span_deg
        neck.append(NeckLink(motor, source, float(gain), (lo, hi)))
    return tuple(neck)
