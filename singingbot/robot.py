"""The Hobbs motor layout and its per-motor limits (``configs/hobbs.yaml``).

A motor command is a normalized servo position in [0, 1]; ``range_deg`` maps it to the servo horn
angle. The slew limit (normalized units per second) is derived from the servo speed and range.
"""

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from singingbot.errors import ConfigError
from singingbot.paths import configs_dir
from singingbot.yaml_io import load_yaml, require_mapping, require_number

MOTOR_NAMES: tuple[str, ...] = (
    "brow_inner_up_l", "brow_inner_up_r", "brow_outer_up_l", "brow_outer_up_r",
    "brow_down_l", "brow_down_r", "upper_lid_l", "upper_lid_r", "lower_lid_l", "lower_lid_r",
    "eye_yaw", "eye_pitch", "cheek_raise_l", "cheek_raise_r", "nose_sneer",
    "upper_lip_raise_l", "upper_lip_raise_r", "lower_lip_depress_l", "lower_lip_depress_r",
    "mouth_corner_pull_l", "mouth_corner_pull_r", "mouth_corner_depress_l", "mouth_corner_depress_r",
    "mouth_stretch_l", "mouth_stretch_r", "lip_pucker", "jaw_open", "jaw_lateral", "jaw_forward",
    "neck_yaw", "neck_pitch", "neck_roll",
)  # fmt: skip
"""The 32 motors (29 face + 3 neck) in motor-CSV column order."""

MOTOR_INDEX: dict[str, int] = {name: i for i, name in enumerate(MOTOR_NAMES)}
N_MOTORS = len(MOTOR_NAMES)
NECK_MOTORS: tuple[str, ...] = ("neck_yaw", "neck_pitch", "neck_roll")
DEFAULT_ROBOT_CONFIG = "hobbs.yaml"
_GROUPS = ("face", "neck")
_SIDES = ("left", "right", "center")


@dataclass(frozen=True)
class Motor:
    """One servo: its normalized rest command, horn range (degrees) and speed (degrees/s)."""

    name: str
    group: str
    side: str
    rest: float
    range_deg: tuple[float, float]
    max_speed_deg_s: float

    @property
    def span_deg(self) -> float:
        return self.range_deg[1] - self.range_deg[0]

    def to_normalized(self, angle_deg: float) -> float:
        """Servo angle in degrees -> normalized command (not clipped)."""
        return (angle_deg - self.range_deg[0]) / self.span_deg

    def to_degrees(self, command: float) -> float:
        """Normalized command -> servo angle in degrees."""
        return self.range_deg[0] + command * self.span_deg


LATENCY_GROUPS: tuple[str, ...] = ("jaw", "lips", "lids", "brows", "eyes", "neck")
"""Channel groups whose command-to-perception lag is measured and compensated separately."""


def latency_group(motor_name: str) -> str:
    """The latency group a motor belongs to (by its name)."""
    if motor_name.startswith("jaw_"):
        return "jaw"
    if motor_name.startswith(("upper_lid", "lower_lid")):
        return "lids"
    if motor_name.startswith("brow_"):
        return "brows"
    if motor_name.startswith("eye_"):
        return "eyes"
    if motor_name.startswith("neck_"):
        return "neck"
    return "lips"  # lips, mouth corners, pucker, cheeks, nose


@dataclass(frozen=True)
class RobotConfig:
    """All 32 motors in column order, the slew safety factor and the measured latencies.

    ``latency_s`` maps a group of :data:`LATENCY_GROUPS` to the lag in seconds from a motor command
    to the face reading it (measured by ``singingbot latency``); missing groups have no lag.
    """

    name: str
    motors: tuple[Motor, ...]
    slew_safety: float
    path: Path
    latency_s: dict[str, float] = field(default_factory=dict)

    @property
    def motor_latency_s(self) -> np.ndarray:
        """Per-motor lag in seconds, shape (32,), from each motor's latency group."""
        return np.array([self.latency_s.get(latency_group(m.name), 0.0) for m in self.motors])

    @property
    def rest(self) -> np.ndarray:
        """Rest commands, shape (32,), in [0, 1]."""
        return np.array([m.rest for m in self.motors])

    @property
    def max_slew_per_s(self) -> np.ndarray:
        """Largest allowed command change per second for each motor, shape (32,), normalized units."""
        return np.array([self.slew_safety * m.max_speed_deg_s / m.span_deg for m in self.motors])

    def motor(self, name: str) -> Motor:
        return self.motors[MOTOR_INDEX[name]]


def load_robot_config(path: str | Path | None = None) -> RobotConfig:
    """Read and validate a robot config (default ``configs/hobbs.yaml``).

    Raises
    ------
    ConfigError
        On malformed YAML, missing/unknown/misordered motors or bad values; the message names the
        file and the key.
    """
    path = Path(path) if path is not None else configs_dir() / DEFAULT_ROBOT_CONFIG
    doc = require_mapping(load_yaml(path), path, "<top level>")
    safety = require_number(doc.get("slew_safety", 1.0), path, "slew_safety")
    if not 0 < safety <= 1:
        raise ConfigError(f"{path}: key 'slew_safety': expected a number in (0, 1], got {safety}")
    entries = doc.get("motors")
    if not isinstance(entries, list):
        raise ConfigError(f"{path}: key 'motors': expected a list of {N_MOTORS} motors")
    names = [e.get("name") if isinstance(e, dict) else None for e in entries]
    for name in names:
        if name not in MOTOR_INDEX:
            raise ConfigError(f"{path}: key 'motors': unknown motor {name!r}; expected one of {', '.join(MOTOR_NAMES)}")
    if tuple(names) != MOTOR_NAMES:
        missing = [n for n in MOTOR_NAMES if n not in names]
        detail = f"missing {', '.join(missing)}" if missing else "wrong order or duplicates"
        raise ConfigError(f"{path}: key 'motors': expected the {N_MOTORS} Hobbs motors in column order ({detail})")
    motors = []
    for entry in entries:
        key = f"motors.{entry['name']}"
        group, side = entry.get("group"), entry.get("side")
        if group not in _GROUPS:
            raise ConfigError(f"{path}: key '{key}.group': expected one of {_GROUPS}, got {group!r}")
        if side not in _SIDES:
            raise ConfigError(f"{path}: key '{key}.side': expected one of {_SIDES}, got {side!r}")
        rest = require_number(entry.get("rest"), path, f"{key}.rest")
        if not 0 <= rest <= 1:
            raise ConfigError(f"{path}: key '{key}.rest': expected a value in [0, 1], got {rest}")
        rng = entry.get("range_deg")
        if not (isinstance(rng, list) and len(rng) == 2):
            raise ConfigError(f"{path}: key '{key}.range_deg': expected [min, max] in degrees, got {rng!r}")
        lo, hi = (require_number(v, path, f"{key}.range_deg") for v in rng)
        if hi <= lo:
            raise ConfigError(f"{path}: key '{key}.range_deg': expected min < max, got [{lo}, {hi}]")
        speed = require_number(entry.get("max_speed_deg_s"), path, f"{key}.max_speed_deg_s")
        if speed <= 0:
            raise ConfigError(f"{path}: key '{key}.max_speed_deg_s': expected a positive number, got {speed}")
        motors.append(Motor(entry["name"], group, side, rest, (lo, hi), speed))
    latency = require_mapping(doc.get("latency_s", {}) or {}, path, "latency_s")
    for group, lag in latency.items():
        if group not in LATENCY_GROUPS:
            raise ConfigError(
                f"{path}: key 'latency_s.{group}': unknown group; expected one of {', '.join(LATENCY_GROUPS)}"
            )
        lag = require_number(lag, path, f"latency_s.{group}")
        if not 0 <= lag <= 1:
            raise ConfigError(f"{path}: key 'latency_s.{group}': expected seconds in [0, 1], got {lag}")
        latency[group] = lag
    return RobotConfig(str(doc.get("name", path.stem)), tuple(motors), safety, path, latency)
