"""``RobotConfig``: the configuration dataclass every robot backend's own config extends (LeRobot's habit).

Each backend declares its settings in one subclass (``SimHeadConfig``, ``MaestroConfig``, ``PluginConfig``)
and its robot class names it as ``config_class``. The fields every backend has are here: the robot YAML with the
motor layout, and the command rate.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

C = TypeVar("C", bound="RobotConfig")


@dataclass(kw_only=True)
class RobotConfig:
    """Settings every robot backend takes.

    Attributes
    ----------
    layout_file : Path or None
        Robot YAML with the motor layout, limits and latency (``--robot-config``; default
        ``singingbot/data/configs/hobbs.yaml``, see :func:`singingbot.motor_layout.default_layout`).
    fps : float
        Command rate in frames per second.
    """

    layout_file: Path | None = None
    fps: float = 30.0

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        """The names of this config's fields."""
        return tuple(f.name for f in dataclasses.fields(cls))

    @classmethod
    def from_fields(cls: type[C], **fields: Any) -> C:
        """This config from ``fields``, keeping only the ones it declares.

        A command's shared robot options (``--port``, ``--size``, ...) reach every backend; each takes its own
        and leaves the rest, as a serial port means nothing to the simulator.
        """
        names = cls.field_names()
        return cls(**{k: v for k, v in fields.items() if k in names})

    def as_fields(self) -> dict[str, Any]:
        """``{field: value}`` of this config (shallow)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
