"""``RobotBackend``: what a robot plug-in file provides (its ``PLUGIN``): its config class and its maker."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from singingbot.robot_interface.config import RobotConfig
    from singingbot.robot_interface.robot import Robot


@dataclass(frozen=True)
class RobotBackend:
    """One ``--robot`` backend.

    Attributes
    ----------
    config_class : the :class:`~singingbot.robot_interface.config.RobotConfig` subclass holding its settings
    make : ``make(config) -> Robot``, the robot (not yet connected)
    """

    config_class: type[RobotConfig]
    make: Callable[[RobotConfig], Robot]
