"""``make_robot(name_or_module_class, config)``: a robot backend from its ``--robot`` name.

The backends are plug-ins of the ``robot`` registry (:mod:`singingbot.registry`): one file each in
``singingbot/robots/backends/`` (``sim``, ``maestro``), or an entry point in group ``singingbot.robots`` of
another package, providing a :class:`~singingbot.robots.backend.RobotBackend`. Anything else of the form
``MODULE:CLASS`` is a class with the robot interface (:mod:`singingbot.robots.plugin`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from singingbot.errors import RobotError
from singingbot.registry import Registry
from singingbot.robot_interface.config import RobotConfig
from singingbot.robots.backend import RobotBackend

if TYPE_CHECKING:
    from singingbot.robot_interface.robot import Robot

ROBOTS: Registry[RobotBackend] = Registry("robot", "singingbot.robots.backends", order=("sim", "maestro"))
"""The ``--robot`` backends."""

MODULE_CLASS_HELP = "or MODULE:CLASS, a class with connect, send_action, get_observation, disconnect"


def robot_choices() -> tuple[str, ...]:
    """The ``--robot`` names (registry order); ``MODULE:CLASS`` is accepted besides these."""
    return ROBOTS.names()


def robot_help() -> str:
    """The ``--robot`` option's help: every backend with its one-line summary, then ``MODULE:CLASS``."""
    return f"{ROBOTS.help_text()}; {MODULE_CLASS_HELP}"


def _backend(name: str) -> RobotBackend | None:
    if name not in ROBOTS:
        return None
    return ROBOTS.load(name)


def make_config(name_or_module_class: str, **fields: Any) -> RobotConfig:
    """The config of backend ``name_or_module_class`` from ``fields``; fields it does not declare are left out.

    Raises
    ------
    RobotError
        Unknown name.
    """
    backend = _backend(name_or_module_class)
    if backend is not None:
        return backend.config_class.from_fields(**fields)
    if ":" in name_or_module_class:
        from singingbot.robots.plugin import PluginConfig

        return PluginConfig.from_fields(**fields)
    raise _unknown(name_or_module_class)


def make_robot(name_or_module_class: str, config: RobotConfig | None = None, **fields: Any) -> Robot:
    """The robot named ``name_or_module_class`` (a backend of :data:`ROBOTS` or ``MODULE:CLASS``), not yet connected.

    ``config`` is its settings (an instance of its config class; another :class:`RobotConfig` is converted,
    keeping the fields both have); without one, it is made from ``fields`` as :func:`make_config` does.

    Raises
    ------
    RobotError
        Unknown name, or a plug-in that cannot be imported or lacks the interface.
    """
    if config is None:
        config = make_config(name_or_module_class, **fields)
    elif fields:
        raise TypeError("make_robot: pass a config or fields, not both")
    backend = _backend(name_or_module_class)
    if backend is not None:
        if not isinstance(config, backend.config_class):
            config = backend.config_class.from_fields(**config.as_fields())
        return backend.make(config)
    if ":" in name_or_module_class:
        from singingbot.robots.plugin import PluginRobot

        return PluginRobot(name_or_module_class, config)
    raise _unknown(name_or_module_class)


def _unknown(name: str) -> RobotError:
    return RobotError(f"--robot {name!r}: unknown robot; expected {', '.join(ROBOTS.names())} or MODULE:CLASS")
