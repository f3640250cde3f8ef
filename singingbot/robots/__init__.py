"""Robots: one interface (LeRobot-shaped), its configs, its backends, the factory and the safety layer.

- :class:`Robot` (``base.py``): ``connect / send_action(command in [0, 1]) -> sent / get_observation /
  disconnect``, ``action_features``, ``is_connected``, and the runtime hooks ``on_song_start``,
  ``keep_outputs``, ``late_frames``; the motor layout (:class:`~singingbot.motor_layout.MotorLayout`) comes
  from the robot YAML.
- :class:`RobotConfig` (``config.py``): the config dataclass every backend's own extends: ``SimHeadConfig``
  (``config_sim_head.py``), ``MaestroConfig`` (``config_maestro.py``), ``PluginConfig`` (``plugin.py``).
- :func:`make_robot` (``factory.py``): a backend of the ``robot`` registry (``backends/``: ``sim``,
  ``maestro``) or ``"MODULE:CLASS"`` -> a robot; :func:`robot_help` is the ``--robot`` help.
- :class:`SafeRobot` (``safety.py``): clip + slew limit at the wire, ramps, watchdog, rest on stop, dry run.
- implementations: ``sim_head.py`` (the MuJoCo head in real time, physics in ``sim_physics.py``),
  ``maestro.py`` (Pololu Maestro), ``plugin.py`` (any class, LeRobot robots built from their ``config_class``).
- a plug-in's dict actions: ``feature_map.py`` (our motors -> its action features: table, name, order) and
  ``units.py`` (LeRobot's ``RANGE_M100_100`` / ``RANGE_0_100`` / ``DEGREES``).
"""

from singingbot.robots.base import Robot
from singingbot.robots.config import RobotConfig
from singingbot.robots.config_maestro import MaestroConfig
from singingbot.robots.config_sim_head import SimHeadConfig
from singingbot.robots.factory import ROBOTS, make_config, make_robot, robot_choices, robot_help
from singingbot.robots.safety import WATCHDOG_S, SafeRobot, SafetyCounts

__all__ = [
    "ROBOTS",
    "WATCHDOG_S",
    "MaestroConfig",
    "Robot",
    "RobotConfig",
    "SafeRobot",
    "SafetyCounts",
    "SimHeadConfig",
    "make_config",
    "make_robot",
    "robot_choices",
    "robot_help",
]
