"""``--robot MODULE:CLASS``: any importable class with the robot interface, so other heads plug in.

The class is constructed as ``CLASS(options)`` if it takes one argument (a :class:`RobotOptions`),
else ``CLASS()``. It needs ``connect``, ``send_action``, ``get_observation`` and ``disconnect``.
If its ``action_features`` is a mapping of motor names (as a LeRobot robot's ``{"jaw_open.pos": float}``),
commands are passed as ``{feature: value}`` dicts in that order and a returned dict is read back
in the same order; otherwise as the float vector itself.
"""

import importlib
import inspect
from collections.abc import Mapping
from typing import Any

import numpy as np

from singingbot.errors import RobotError
from singingbot.robots.base import REQUIRED_METHODS, Robot
from singingbot.robots.options import RobotOptions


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
    return cls


class PluginRobot(Robot):
    """Adapter from a plug-in object to :class:`Robot` (vector commands in, vector commands out)."""

    name = "plugin"

    def __init__(self, spec: str, options: RobotOptions | None = None):
        super().__init__(options)
        cls = load_class(spec)
        self.spec = spec
        try:
            takes_options = len(inspect.signature(cls).parameters) >= 1
        except (TypeError, ValueError):
            takes_options = False
        try:
            self.inner: Any = cls(self.options) if takes_options else cls()
        except Exception as exc:
            raise RobotError(
                f"--robot {spec}: constructing {cls.__name__} failed ({type(exc).__name__}: {exc})"
            ) from None
        features = getattr(self.inner, "action_features", None)
        self._keys = list(features) if isinstance(features, Mapping) else None
        if self._keys is not None and len(self._keys) != self.layout.n_motors:
            raise RobotError(
                f"--robot {spec}: action_features has {len(self._keys)} entries; "
                f"the robot config {self.layout.path} has {self.layout.n_motors} motors"
            )

    @property
    def is_connected(self) -> bool:
        return bool(getattr(self.inner, "is_connected", True))

    def connect(self) -> None:
        self.inner.connect()

    def _to_vector(self, value: Any) -> np.ndarray:
        if isinstance(value, Mapping) and self._keys is not None:
            return np.array([float(value[k]) for k in self._keys])
        return np.asarray(value, dtype=float)

    def send_action(self, command: np.ndarray) -> np.ndarray:
        command = np.asarray(command, dtype=float)
        action: Any = dict(zip(self._keys, command.tolist(), strict=True)) if self._keys is not None else command
        sent = self.inner.send_action(action)
        return command if sent is None else self._to_vector(sent)

    def get_observation(self) -> dict[str, Any]:
        obs = dict(self.inner.get_observation() or {})
        if "motor_positions" in obs:
            obs["motor_positions"] = self._to_vector(obs["motor_positions"])
        elif self._keys is not None and all(k in obs for k in self._keys):
            obs["motor_positions"] = self._to_vector(obs)
        return obs

    def disconnect(self) -> None:
        self.inner.disconnect()
