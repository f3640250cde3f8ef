"""``make_robot(name_or_module_class, options)``: a robot backend from its ``--robot`` name.

Built-in backends: ``sim`` (the MuJoCo head; real time for ``perform``, one frame per send for
``play``/``calibrate``/``latency``/``dataset`` with ``RobotOptions(realtime=False)``) and ``maestro``
(Pololu Maestro servo controllers). Anything else of the form ``MODULE:CLASS`` is a plug-in.
A new built-in backend is one new file plus one line in :data:`BACKENDS`.
"""

import importlib

from singingbot.errors import RobotError
from singingbot.robots.base import Robot
from singingbot.robots.options import RobotOptions

BACKENDS: dict[str, str] = {
    "sim": "singingbot.robots.sim:make_sim",
    "maestro": "singingbot.robots.maestro:MaestroRobot",
}
"""Built-in ``--robot`` names -> ``module:callable(options) -> Robot``."""


def make_robot(name_or_module_class: str, options: RobotOptions | None = None) -> Robot:
    """The robot named ``name_or_module_class`` (a :data:`BACKENDS` key or ``MODULE:CLASS``), not yet connected.

    Raises
    ------
    RobotError
        Unknown name, or a plug-in that cannot be imported or lacks the interface.
    """
    options = options or RobotOptions()
    if name_or_module_class in BACKENDS:
        module_name, _, attr = BACKENDS[name_or_module_class].partition(":")
        return getattr(importlib.import_module(module_name), attr)(options)
    if ":" in name_or_module_class:
        from singingbot.robots.plugin import PluginRobot

        return PluginRobot(name_or_module_class, options)
    raise RobotError(f"--robot {name_or_module_class!r}: unknown robot; expected {', '.join(BACKENDS)} or MODULE:CLASS")
