"""The robot interface every head implements (LeRobot-shaped) and the config base every backend's settings extend.

- :class:`Robot` (``robot.py``): ``connect / send_action / get_observation / disconnect`` and the runtime hooks.
- :class:`RobotConfig` (``config.py``): ``layout_file`` and ``fps``; one subclass per backend.

It sits below both the simulator (:mod:`singingbot.sim`, whose head implements it) and the backends
(:mod:`singingbot.robots`, which choose and wrap a head), so neither imports the other to reach it.
"""

from singingbot.robot_interface.config import RobotConfig
from singingbot.robot_interface.robot import Robot

__all__ = ["Robot", "RobotConfig"]
