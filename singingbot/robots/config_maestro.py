"""``MaestroConfig``: the settings of Pololu Maestro servo controllers (``--robot maestro``)."""

from __future__ import annotations

from dataclasses import dataclass

from singingbot.robot_interface.config import RobotConfig


@dataclass(kw_only=True)
class MaestroConfig(RobotConfig):
    """The serial line to the Maestros (plus :class:`RobotConfig`'s ``layout_file`` and ``fps``).

    Attributes
    ----------
    port : serial device, e.g. ``/dev/ttyACM0`` (required to build the robot)
    baud : serial baud rate (None: the channel table's ``baud``)
    timeout_s : serial read/write timeout in seconds
    """

    port: str | None = None
    baud: int | None = None
    timeout_s: float = 0.5
