"""A head's motor layout and per-motor limits, as data from its robot YAML (``singingbot/data/configs/hobbs.yaml``).

:class:`MotorLayout` holds the motors in column order with their servo class and latency group. It is passed
to what needs it (tracks, mappings, robots, the sim); :func:`default_layout` reads the default YAML once, when
first called, for callers that are given none. No motor names are written in code, and no module keeps a
layout in a global, so several heads can be loaded in one process.
A motor command is a normalized servo position in [0, 1]; ``range_deg`` maps it to the servo horn
angle. The slew limit (normalized units per second) is derived from the servo speed and range.
"""

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from singingbot.errors import ConfigError
from singingbot.paths import configs_dir
from singingbot.yaml_io import load_yaml, require_mapping, require_number

DEFAULT_LAYOUT_FILE = "hobbs.yaml"
"""The default robot YAML, in :func:`singingbot.paths.configs_dir`."""
GROUPS: tuple[str, ...] = ("face", "neck")
SIDES: tuple[str, ...] = ("left", "right", "center")
SERVO_CLASSES: tuple[str, ...] = ("face", "lips", "jaw", "neck")
"""Servo classes of the robot YAML's ``servo_class`` (their physical parameters: ``sim.model.servos.SERVOS``)."""
LATENCY_GROUPS: tuple[str, ...] = ("jaw", "lips", "lids", "brows", "eyes", "neck")
"""Channel groups whose command-to-perception lag is measured and compensated separately."""


@dataclass(frozen=True)
class Motor:
    """One servo: its normalized rest command, horn range (degrees), speed (degrees/s), servo class and latency group."""

    name: str
    group: str
    side: str
    rest: float
    range_deg: tuple[float, float]
    max_speed_deg_s: float
    servo_class: str = "face"
    latency_group: str = "lips"

    @property
    def span_deg(self) -> float:
        return self.range_deg[1] - self.range_deg[0]

    def to_normalized(self, angle_deg: float) -> float:
        """Servo angle in degrees -> normalized command (not clipped)."""
        return (angle_deg - self.range_deg[0]) / self.span_deg

    def to_degrees(self, command: float) -> float:
        """Normalized command -> servo angle in degrees."""
        return self.range_deg[0] + command * self.span_deg


@dataclass(frozen=True)
class MotorLayout:
    """A head's motor layout as data: motors in column order, slew safety factor, measured latencies.

    Everything that depends on which motors a head has (names, order, count, servo class, latency
    group, neck or face) is read from here, i.e. from the robot YAML, never from name patterns.
    ``latency_s`` maps a group of :data:`LATENCY_GROUPS` to the lag in seconds from a motor command
    to the face reading it (measured by ``singingbot latency``); missing groups have no lag.
    ``maestro`` names the servo-controller channel table (a YAML file next to this one) used by
    ``singingbot.robots.maestro``, or is None. ``lerobot`` is the YAML's ``lerobot:`` section as written
    (the fields of a ``--robot MODULE:CLASS`` robot's ``config_class`` and the motor -> action feature table;
    read by :mod:`singingbot.robots.feature_map`), empty if absent.
    """

    name: str
    motors: tuple[Motor, ...]
    slew_safety: float
    path: Path
    latency_s: dict[str, float] = field(default_factory=dict)
    maestro: Path | None = None
    lerobot: dict[str, Any] = field(default_factory=dict)

    @property
    def motor_names(self) -> tuple[str, ...]:
        """Motor names in column order (the motor CSV's columns after ``time``)."""
        return tuple(m.name for m in self.motors)

    @property
    def n_motors(self) -> int:
        return len(self.motors)

    @property
    def motor_index(self) -> dict[str, int]:
        """Motor name -> column."""
        return {m.name: i for i, m in enumerate(self.motors)}

    @property
    def neck_motors(self) -> tuple[str, ...]:
        """Names of the motors in group ``neck``, in column order."""
        return tuple(m.name for m in self.motors if m.group == "neck")

    @property
    def face_motors(self) -> tuple[str, ...]:
        """Names of the motors not in group ``neck``, in column order."""
        return tuple(m.name for m in self.motors if m.group != "neck")

    @property
    def motor_latency_s(self) -> np.ndarray:
        """Per-motor lag in seconds, shape (n_motors,), from each motor's ``latency_group``."""
        return np.array([self.latency_s.get(m.latency_group, 0.0) for m in self.motors])

    @property
    def rest(self) -> np.ndarray:
        """Rest commands, shape (n_motors,), in [0, 1]."""
        return np.array([m.rest for m in self.motors])

    @property
    def max_slew_per_s(self) -> np.ndarray:
        """Largest allowed command change per second for each motor, shape (n_motors,), normalized units."""
        return np.array([self.slew_safety * m.max_speed_deg_s / m.span_deg for m in self.motors])

    def motor(self, name: str) -> Motor:
        return self.motors[self.motor_index[name]]


def load_motor_layout(path: str | Path | None = None, *, expect: tuple[str, ...] | None = None) -> MotorLayout:
    """Read and validate a robot YAML's motor layout (default ``singingbot/data/configs/hobbs.yaml``).

    ``expect``: the motor names the caller needs, in order (default: the default layout's, because the
    shipped mappings and the MuJoCo model are made for it); ``()`` accepts any layout of uniquely named motors.

    Raises
    ------
    ConfigError
        On malformed YAML, missing/unknown/misordered motors or bad values; the message names the
        file and the key.
    """
    path = Path(path) if path is not None else configs_dir() / DEFAULT_LAYOUT_FILE
    doc = require_mapping(load_yaml(path), path, "<top level>")
    safety = require_number(doc.get("slew_safety", 1.0), path, "slew_safety")
    if not 0 < safety <= 1:
        raise ConfigError(f"{path}: key 'slew_safety': expected a number in (0, 1], got {safety}")
    entries = doc.get("motors")
    if expect is None:
        expect = default_layout().motor_names
    _check_motor_names(path, entries, expect)
    motors = tuple(_read_motor(path, entry) for entry in entries)
    latency = _read_latency(path, doc.get("latency_s", {}) or {})
    maestro = doc.get("maestro")
    if maestro is not None and not isinstance(maestro, str):
        raise ConfigError(f"{path}: key 'maestro': expected the file name of a channel table, got {maestro!r}")
    maestro_path = (path.resolve().parent / maestro) if maestro else None
    lerobot = dict(require_mapping(doc.get("lerobot") or {}, path, "lerobot"))
    name = str(doc.get("name", path.stem))
    return MotorLayout(name, motors, safety, path, latency, maestro_path, lerobot)


def _check_motor_names(path: Path, entries: Any, expect: tuple[str, ...]) -> None:
    """The ``motors`` list names unique motors, those of ``expect`` in its order when ``expect`` is not empty."""
    if not isinstance(entries, list) or not entries:
        count = f"{len(expect)} " if expect else ""
        raise ConfigError(f"{path}: key 'motors': expected a list of {count}motors")
    names = [e.get("name") if isinstance(e, dict) else None for e in entries]
    for name in names:
        if not isinstance(name, str) or not name:
            raise ConfigError(f"{path}: key 'motors': every motor needs a 'name', got {name!r}")
        if expect and name not in expect:
            raise ConfigError(f"{path}: key 'motors': unknown motor {name!r}; expected one of {', '.join(expect)}")
    if expect and tuple(names) != tuple(expect):
        missing = [n for n in expect if n not in names]
        detail = f"missing {', '.join(missing)}" if missing else "wrong order or duplicates"
        raise ConfigError(f"{path}: key 'motors': expected the {len(expect)} Hobbs motors in column order ({detail})")
    if len(set(names)) != len(names):
        raise ConfigError(f"{path}: key 'motors': duplicate motor names")


def _read_choice(path: Path, entry: dict, key: str, field_name: str, choices: tuple[str, ...]) -> str:
    value = entry.get(field_name)
    if value not in choices:
        raise ConfigError(f"{path}: key '{key}.{field_name}': expected one of {', '.join(choices)}, got {value!r}")
    return value


def _read_motor(path: Path, entry: dict) -> Motor:
    """One ``motors`` entry -> :class:`Motor` (values checked)."""
    key = f"motors.{entry['name']}"
    group, side = entry.get("group"), entry.get("side")
    if group not in GROUPS:
        raise ConfigError(f"{path}: key '{key}.group': expected one of {GROUPS}, got {group!r}")
    if side not in SIDES:
        raise ConfigError(f"{path}: key '{key}.side': expected one of {SIDES}, got {side!r}")
    servo = _read_choice(path, entry, key, "servo_class", SERVO_CLASSES)
    lag_group = _read_choice(path, entry, key, "latency_group", LATENCY_GROUPS)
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
    return Motor(entry["name"], group, side, rest, (lo, hi), speed, servo, lag_group)


def _read_latency(path: Path, raw: Any) -> dict[str, float]:
    """The ``latency_s`` section: latency group -> seconds in [0, 1]."""
    latency = require_mapping(raw, path, "latency_s")
    for group, lag in latency.items():
        if group not in LATENCY_GROUPS:
            raise ConfigError(
                f"{path}: key 'latency_s.{group}': unknown group; expected one of {', '.join(LATENCY_GROUPS)}"
            )
        lag = require_number(lag, path, f"latency_s.{group}")
        if not 0 <= lag <= 1:
            raise ConfigError(f"{path}: key 'latency_s.{group}': expected seconds in [0, 1], got {lag}")
        latency[group] = lag
    return latency


@lru_cache(maxsize=1)
def default_layout() -> MotorLayout:
    """The default head's layout (``singingbot/data/configs/hobbs.yaml``), read on first call and kept.

    Callers that are given no layout use this one; it is never read at import.
    """
    return load_motor_layout(expect=())
