"""``--robot MODULE:CLASS``: any importable class with the robot interface, so other heads plug in.

Construction, as LeRobot robots are made:

- a class with a ``config_class`` (a LeRobot ``Robot`` subclass) is built as ``CLASS(config_class(**fields))``,
  the fields coming from the robot config's ``lerobot.config`` (``--robot-config FILE.yaml``);
- otherwise ``CLASS(config)`` if it takes one argument (a :class:`PluginConfig`), else ``CLASS()``.

It needs ``connect``, ``send_action``, ``get_observation`` and ``disconnect``. If its ``action_features`` is a
mapping (a LeRobot robot's ``{"jaw.pos": float, ...}``), our motors are mapped onto those features by
:class:`~singingbot.robots.feature_map.FeatureMap` (a table in the robot config, else by name, else in order) and
each value is converted to the feature's unit (the table's, the robot bus's ``norm_mode``, else LeRobot's
``RANGE_M100_100`` for ``.pos``); replies
and observations in the same dict form are converted back. Otherwise the command vector itself is passed.
The commands reaching this adapter are already clipped to [0, 1] and slew-limited (``SafeRobot``).
"""

import importlib
import inspect
import sys
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from singingbot.errors import RobotError
from singingbot.robot_interface.config import RobotConfig
from singingbot.robot_interface.robot import REQUIRED_METHODS, Robot
from singingbot.robots.feature_map import FeatureMap, read_section, robot_norm_modes


@dataclass(kw_only=True)
class PluginConfig(RobotConfig):
    """What a ``--robot MODULE:CLASS`` class written for SingingBot is given (plus ``layout_file`` and ``fps``).

    Attributes
    ----------
    port : serial device or address of the head (``--port``), if it has one
    baud : serial baud rate (``--baud``)
    timeout_s : read/write timeout in seconds
    """

    port: str | None = None
    baud: int | None = None
    timeout_s: float = 0.5


def load_class(spec: str) -> type:
    """Import ``MODULE:CLASS`` and check it has the robot methods.

    Raises
    ------
    RobotError
        The module cannot be imported, has no such class, or the class lacks a robot method.
    """
    module_name, _, class_name = spec.partition(":")
    if not module_name or not class_name:
        raise RobotError(f"--robot {spec!r}: expected MODULE:CLASS")
    try:
        module = importlib.import_module(module_name)
    except Exception as exc:  # the plug-in's own import errors are the user's to see, in one line
        raise RobotError(
            f"--robot {spec}: cannot import module {module_name!r} ({type(exc).__name__}: {exc})"
        ) from None
    cls = getattr(module, class_name, None)
    if not inspect.isclass(cls):
        raise RobotError(f"--robot {spec}: module {module_name!r} has no class {class_name!r}")
    missing = [m for m in REQUIRED_METHODS if not callable(getattr(cls, m, None))]
    if missing:
        raise RobotError(
            f"--robot {spec}: class {class_name} has no {', '.join(m + '()' for m in missing)}; "
            f"a robot needs {', '.join(REQUIRED_METHODS)}"
        )
    if inspect.isabstract(cls):
        raise RobotError(
            f"--robot {spec}: class {class_name} is abstract (no {', '.join(sorted(cls.__abstractmethods__))})"
        )
    return cls


def _config_fields(config_class: type, fields: dict[str, Any], base: Path) -> dict[str, Any]:
    """YAML strings for ``Path`` fields become paths (relative ones from the robot config's folder), as draccus does."""
    try:
        hints = typing.get_type_hints(config_class)
    except Exception:  # unresolvable annotations: pass the values as written
        return fields
    out = dict(fields)
    for name, value in fields.items():
        hint = hints.get(name)
        if isinstance(value, str) and (hint is Path or Path in typing.get_args(hint)):
            out[name] = Path(value) if Path(value).is_absolute() else base / value
    return out


def _one_line(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {' '.join(str(exc).split())}"


class PluginRobot(Robot):
    """Adapter from a plug-in object to :class:`Robot` (vector commands in, vector commands out).

    Attributes
    ----------
    inner : the plug-in robot object
    feature_map : FeatureMap or None
        Our motors -> its action features and units (None: it takes the vector itself).
    """

    name = "plugin"
    config_class = PluginConfig

    def __init__(self, spec: str, config: RobotConfig | None = None):
        if config is not None and not isinstance(config, PluginConfig):
            config = PluginConfig.from_fields(**config.as_fields())
        super().__init__(config)
        cls = load_class(spec)
        self.spec = spec
        self.inner: Any = self._construct(cls)
        try:
            features = getattr(self.inner, "action_features", None)
        except Exception as exc:
            raise RobotError(f"--robot {spec}: reading action_features failed ({_one_line(exc)})") from None
        self.feature_map: FeatureMap | None = None
        if isinstance(features, Mapping):
            modes = robot_norm_modes(self.inner)
            self.feature_map = FeatureMap(self.layout, list(features), spec=spec, robot_modes=modes)
            if self.feature_map.unsent_motors:
                print(f"--robot {spec}: {self.feature_map.describe()}", file=sys.stderr)

    def _construct(self, cls: type) -> Any:
        spec, path = self.spec, self.layout.path
        fields, _, _ = read_section(self.layout)
        config_class = getattr(cls, "config_class", None)
        if inspect.isclass(config_class):
            try:
                config = config_class(**_config_fields(config_class, fields, path.resolve().parent))
            except Exception as exc:
                raise RobotError(
                    f"--robot {spec}: {config_class.__name__}({', '.join(fields)}) failed ({_one_line(exc)}); "
                    f"set its fields under 'lerobot.config' in {path}"
                ) from None
            args: tuple[Any, ...] = (config,)
        elif fields:
            raise RobotError(
                f"--robot {spec}: class {cls.__name__} has no config_class to take 'lerobot.config' from {path}"
            )
        else:
            try:
                takes_config = len(inspect.signature(cls).parameters) >= 1
            except (TypeError, ValueError):
                takes_config = False
            args = (self.config,) if takes_config else ()
        try:
            return cls(*args)
        except Exception as exc:
            raise RobotError(f"--robot {spec}: constructing {cls.__name__} failed ({_one_line(exc)})") from None

    @property
    def is_connected(self) -> bool:
        return bool(getattr(self.inner, "is_connected", True))

    def connect(self) -> None:
        self.inner.connect()

    def _to_vector(self, value: Any, fallback: np.ndarray) -> np.ndarray | None:
        if isinstance(value, Mapping) and self.feature_map is not None:
            return self.feature_map.to_command(value, fallback)
        vector = np.asarray(value, dtype=float)
        return vector if vector.shape == fallback.shape else None

    def send_action(self, command: np.ndarray) -> np.ndarray:
        """Send ``command`` (n_motors,) in [0, 1], converted to the robot's features and units; return what went out.

        The robot's reply (a LeRobot robot returns the action it really sent, e.g. capped by its
        ``max_relative_target``) is converted back; motors it does not take keep the command's values.
        """
        command = np.asarray(command, dtype=float)
        action: Any = self.feature_map.to_action(command) if self.feature_map is not None else command
        sent = self.inner.send_action(action)
        if sent is None:
            return command
        vector = self._to_vector(sent, command)
        return command if vector is None else vector

    def get_observation(self) -> dict[str, Any]:
        """The robot's observation, plus ``motor_positions`` (n_motors,) normalized when its features are there.

        Motors the robot does not take read as their rest pose.
        """
        obs = dict(self.inner.get_observation() or {})
        rest = self.layout.rest
        if "motor_positions" in obs:
            vector = self._to_vector(obs["motor_positions"], rest)
        elif self.feature_map is not None and all(f in obs for f in self.feature_map.features):
            vector = self.feature_map.to_command(obs, rest)
        else:
            vector = None
        if vector is None:
            obs.pop("motor_positions", None)
        else:
            obs["motor_positions"] = vector
        return obs

    def disconnect(self) -> None:
        if self.is_connected:  # LeRobot robots raise when disconnected twice; ours is safe to call twice
            self.inner.disconnect()
