"""Which of our motors drives which action feature of a plug-in robot, and in which unit.

The robot config's ``lerobot:`` section (``--robot-config FILE.yaml``) may hold a table::

    lerobot:
      norm_mode: RANGE_M100_100          # unit of the robot's "<name>.pos" features (this is the default)
      features:                          # our motor -> its action feature, optionally with its own unit
        jaw_open: jaw.pos
        neck_yaw: {feature: head_pan.pos, norm_mode: DEGREES}

Each of the robot's action features gets a motor: from the table, else by name (``<motor>.pos`` or ``<motor>``),
else, when the features left and the motors left are as many, in order. A feature left without a motor is an
error; motors left without a feature are not sent. A feature's unit is its table entry's ``norm_mode``, else
the robot's own (a LeRobot robot's ``bus.motors[name].norm_mode`` for ``<name>.pos``), else ``norm_mode`` for
``.pos`` features, else ``NORMALIZED`` (our [0, 1], for robots written for SingingBot).
"""

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from singingbot.errors import ConfigError, RobotError
from singingbot.motor_layout import MotorLayout
from singingbot.robots.units import NormMode, from_robot, is_finite_number, to_robot

SECTION_KEYS = ("config", "norm_mode", "features")
"""The keys of the robot config's ``lerobot:`` section."""


@dataclass(frozen=True)
class FeatureLink:
    """Motor column ``index`` drives action feature ``feature`` in unit ``mode``; ``how``: table, name or order."""

    index: int
    feature: str
    mode: NormMode
    how: str


def _mode(value: object, layout: MotorLayout, key: str) -> NormMode:
    try:
        return NormMode.parse(value)
    except ValueError as exc:
        raise ConfigError(f"{layout.path}: key '{key}': {exc}") from None


def read_section(layout: MotorLayout) -> tuple[dict[str, Any], NormMode, dict[str, tuple[str, NormMode | None]]]:
    """The ``lerobot:`` section as (config fields, ``.pos`` unit, ``{motor: (feature, unit or None)}``).

    Raises
    ------
    ConfigError
        An unknown key, a motor the layout lacks, a feature that is not a string, an unknown unit.
    """
    section = layout.lerobot
    unknown = [k for k in section if k not in SECTION_KEYS]
    if unknown:
        raise ConfigError(f"{layout.path}: key 'lerobot.{unknown[0]}': unknown; expected {', '.join(SECTION_KEYS)}")
    fields = section.get("config") or {}
    if not isinstance(fields, dict):
        raise ConfigError(f"{layout.path}: key 'lerobot.config': expected a mapping of the robot config's fields")
    pos_mode = _mode(section.get("norm_mode", NormMode.RANGE_M100_100.name), layout, "lerobot.norm_mode")
    table = section.get("features") or {}
    if not isinstance(table, dict):
        raise ConfigError(f"{layout.path}: key 'lerobot.features': expected a mapping motor -> action feature")
    links: dict[str, tuple[str, NormMode | None]] = {}
    for motor, entry in table.items():
        key = f"lerobot.features.{motor}"
        if motor not in layout.motor_index:
            raise ConfigError(f"{layout.path}: key '{key}': no motor {motor!r} in this robot config")
        if isinstance(entry, dict):
            extra = set(entry) - {"feature", "norm_mode"}
            if extra or not isinstance(entry.get("feature"), str):
                raise ConfigError(
                    f"{layout.path}: key '{key}': expected FEATURE or {{feature: FEATURE, norm_mode: MODE}}"
                )
            mode = _mode(entry["norm_mode"], layout, f"{key}.norm_mode") if "norm_mode" in entry else None
            links[motor] = (entry["feature"], mode)
        elif isinstance(entry, str) and entry:
            links[motor] = (entry, None)
        else:
            raise ConfigError(f"{layout.path}: key '{key}': expected the name of an action feature, got {entry!r}")
    return dict(fields), pos_mode, links


def robot_norm_modes(robot: object) -> dict[str, NormMode]:
    """``{"<motor>.pos": unit}`` from a LeRobot robot's motor bus (``robot.bus.motors[name].norm_mode``), if it has one."""
    motors = getattr(getattr(robot, "bus", None), "motors", None)
    if not isinstance(motors, Mapping):
        return {}
    modes = {}
    for name, motor in motors.items():
        mode = getattr(motor, "norm_mode", None)
        try:
            modes[f"{name}.pos"] = NormMode.parse(getattr(mode, "value", mode))
        except ValueError:  # a unit we do not know: the table or the default decides
            continue
    return modes


def _listing(names: list[str], limit: int = 6) -> str:
    shown = ", ".join(names[:limit])
    return shown + (f" and {len(names) - limit} more" if len(names) > limit else "")


class FeatureMap:
    """Our motor vector <-> a plug-in robot's ``{feature: value}`` dicts.

    Parameters
    ----------
    layout : our robot config (motors, ranges, the ``lerobot:`` table)
    features : the robot's ``action_features`` keys, in its order
    spec : ``MODULE:CLASS`` (for messages)
    robot_modes : units the robot declares per feature (:func:`robot_norm_modes`)

    Raises
    ------
    ConfigError
        The table is malformed (:func:`read_section`).
    RobotError
        The table names a feature the robot lacks, maps two motors onto one feature, or a feature is left
        without a motor.
    """

    def __init__(
        self,
        layout: MotorLayout,
        features: list[str],
        *,
        spec: str,
        robot_modes: Mapping[str, NormMode] | None = None,
    ):
        self.layout = layout
        _, pos_mode, table = read_section(layout)
        known = set(features)
        links: dict[str, FeatureLink] = {}

        def unit(feature: str, explicit: NormMode | None) -> NormMode:
            if explicit is not None:
                return explicit
            if robot_modes and feature in robot_modes:
                return robot_modes[feature]
            return pos_mode if feature.endswith(".pos") else NormMode.NORMALIZED

        for motor, (feature, mode) in table.items():
            if feature not in known:
                raise RobotError(
                    f"--robot {spec}: {layout.path} maps {motor} to {feature!r}, which is not among its action "
                    f"features ({_listing(features)})"
                )
            if feature in links:
                raise RobotError(f"--robot {spec}: {layout.path} maps two motors to {feature!r}")
            links[feature] = FeatureLink(layout.motor_index[motor], feature, unit(feature, mode), "table")
        used = {link.index for link in links.values()}
        for motor, index in layout.motor_index.items():
            if index in used:
                continue
            for feature in (f"{motor}.pos", motor):
                if feature in known and feature not in links:
                    links[feature] = FeatureLink(index, feature, unit(feature, None), "name")
                    used.add(index)
                    break
        left_features = [f for f in features if f not in links]
        left_motors = [i for i in range(layout.n_motors) if i not in used]
        if left_features and len(left_features) == len(left_motors):
            for feature, index in zip(left_features, left_motors, strict=True):
                links[feature] = FeatureLink(index, feature, unit(feature, None), "order")
        elif left_features:
            raise RobotError(
                f"--robot {spec}: action features {_listing(left_features)} have no motor ({len(left_motors)} of "
                f"our motors are left); map them under 'lerobot.features' (motor: feature) in {layout.path}"
            )
        self.links: list[FeatureLink] = [links[f] for f in features]

    @property
    def features(self) -> list[str]:
        return [link.feature for link in self.links]

    @property
    def unsent_motors(self) -> list[str]:
        """Our motors that no feature takes (they are not sent)."""
        used = {link.index for link in self.links}
        return [m for i, m in enumerate(self.layout.motor_names) if i not in used]

    def to_action(self, command: np.ndarray) -> dict[str, float]:
        """A command vector (n_motors,) in [0, 1] -> ``{feature: value in its unit}`` in the robot's order."""
        motors = self.layout.motors
        return {k.feature: to_robot(float(command[k.index]), motors[k.index], k.mode) for k in self.links}

    def to_command(self, values: Mapping[str, Any], fallback: np.ndarray) -> np.ndarray | None:
        """The robot's ``{feature: value}`` -> a command vector; motors it does not report keep ``fallback``.

        None if a mapped feature is missing or not a finite number (the robot's reply cannot be read).
        """
        out = np.array(fallback, dtype=float)
        motors = self.layout.motors
        for link in self.links:
            value = values.get(link.feature)
            if not is_finite_number(value):
                return None
            out[link.index] = from_robot(float(value), motors[link.index], link.mode)
        return out

    def describe(self) -> str:
        """One line: how many features were matched by table, name and order, their units, what is not sent."""
        counts = {how: sum(link.how == how for link in self.links) for how in ("table", "name", "order")}
        units = sorted({link.mode.name for link in self.links})
        text = (
            f"{len(self.links)} action features ({counts['table']} from the table, {counts['name']} by name, "
            f"{counts['order']} in order; units {', '.join(units)})"
        )
        unsent = self.unsent_motors
        return text + (f"; not sent: {_listing(unsent)}" if unsent else "")
