"""Robots: one interface (LeRobot-shaped), its configs, its backends, the factory and the safety layer.

- :class:`Robot` (``singingbot/robot_interface/robot.py``): ``connect / send_action(command in [0, 1]) -> sent / get_observation /
  disconnect``, ``action_features``, ``is_connected``, and the runtime hooks ``on_song_start``,
  ``keep_outputs``, ``late_frames``; the motor layout (:class:`~singingbot.motor_layout.MotorLayout`) comes
  from the robot YAML.
- :class:`RobotConfig` (``singingbot/robot_interface/config.py``): the config dataclass every backend's own extends: ``SimHeadConfig``
  (``sim/head_config.py``), ``MaestroConfig`` (``config_maestro.py``), ``PluginConfig`` (``plugin.py``).
- :func:`make_robot` (``factory.py``): a backend of the ``robot`` registry (``backends/``: ``sim``,
  ``maestro``) or ``"MODULE:CLASS"`` -> a robot; :func:`robot_help` is the ``--robot`` help.
- :class:`SafeRobot` (``safety.py``): clip + slew limit at the wire, ramps, watchdog, rest on stop, dry run.
- implementations: ``sim_head.py`` (the MuJoCo head in real time, physics in ``sim_physics.py``),
  ``maestro.py`` (Pololu Maestro), ``plugin.py`` (any class, LeRobot robots built from their ``config_class``).
- a plug-in's dict actions: ``feature_map.py`` (our motors -> its action features: table, name, order) and
  ``units.py`` (LeRobot's ``RANGE_M100_100`` / ``RANGE_0_100`` / ``DEGREES``).
"""

import importlib
from typing import Any

_EXPORTS = {
    "Robot": "singingbot.robot_interface.robot",
    "RobotConfig": "singingbot.robot_interface.config",
    "MaestroConfig": "singingbot.robots.config_maestro",
    "SimHeadConfig": "singingbot.sim.head_config",
    "ROBOTS": "singingbot.robots.factory",
    "make_config": "singingbot.robots.factory",
    "make_robot": "singingbot.robots.factory",
    "robot_choices": "singingbot.robots.factory",
    "robot_help": "singingbot.robots.factory",
    "WATCHDOG_S": "singingbot.robots.safety",
    "SafeRobot": "singingbot.robots.safety",
    "SafetyCounts": "singingbot.robots.safety",
}
"""Public name -> module; imported on first use, so ``--robot``'s help does not load the safety layer's SciPy."""

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name not in _EXPORTS:
        raise AttributeError(f"module 'singingbot.robots' has no attribute {name!r}")
    return getattr(importlib.import_module(_EXPORTS[name]), name)


def __dir__() -> list[str]:
    return [*globals(), *_EXPORTS]
