"""Pololu Maestro servo controllers (needs --port)"""

from singingbot.robots.backend import RobotBackend
from singingbot.robots.config_maestro import MaestroConfig
from singingbot.robots.maestro import MaestroRobot

PLUGIN = RobotBackend(config_class=MaestroConfig, make=MaestroRobot)
