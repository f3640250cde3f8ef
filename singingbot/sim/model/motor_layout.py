"""The motor layout the generator builds a model for (the one place this package imports the layout class).

The layout is data (the robot YAML): which motors exist, in which column order, with which range, rest
command and servo class. The generator takes it as a parameter; without one it reads the default robot
YAML when called, never at import.
"""

from pathlib import Path

from singingbot.robot import RobotConfig as MotorLayout
from singingbot.robot import load_robot_config

__all__ = ["MotorLayout", "face_motors", "load_layout", "neck_motors"]


def load_layout(path: str | Path | None = None) -> MotorLayout:
    """The layout of the robot YAML ``path`` (default: ``singingbot/data/configs/hobbs.yaml``), read now."""
    return load_robot_config(path)


def neck_motors(motors: MotorLayout) -> tuple[str, ...]:
    """Names of the layout's neck motors (group ``neck``), in column order."""
    return tuple(m.name for m in motors.motors if m.group == "neck")


def face_motors(motors: MotorLayout) -> tuple[str, ...]:
    """Names of the layout's face motors (every motor not in group ``neck``), in column order."""
    return tuple(m.name for m in motors.motors if m.group != "neck")
