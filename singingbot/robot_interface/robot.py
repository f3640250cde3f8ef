"""The robot interface every backend implements, shaped like LeRobot's ``lerobot.robots.Robot``.

A robot takes one motor command per frame: a float vector in the layout's column order
(:attr:`Robot.action_features`), each value a normalized servo position in [0, 1].
``send_action`` returns what actually went out. Backends do not need to clip or rate-limit: the
safety layer (:class:`singingbot.robots.safety.SafeRobot`) does it in one place for all of them.

Besides LeRobot's four methods, the runtimes (``perform``, ``mirror``) use three hooks with defaults here, so a
backend overrides only what it needs: :meth:`Robot.on_song_start`, :attr:`Robot.keep_outputs` and
:attr:`Robot.late_frames`.
"""

from abc import ABC, abstractmethod
from typing import Any, ClassVar

import numpy as np

from singingbot.motor_layout import MotorLayout, load_motor_layout
from singingbot.robot_interface.config import RobotConfig


class Robot(ABC):
    """A head that takes normalized motor commands.

    Parameters
    ----------
    config : RobotConfig
        Backend settings (an instance of the class's :attr:`config_class`; default ``config_class()``).
    layout : MotorLayout, optional
        The motor layout; default: read from ``config.layout_file`` (the default head's YAML when None).

    Attributes
    ----------
    name : str
        Backend name as given to ``--robot`` (class attribute).
    config_class : type
        The :class:`RobotConfig` subclass this backend takes (class attribute).
    config : RobotConfig
    layout : MotorLayout
        The motor layout (names, order, rest pose, slew limits, latency).
    keep_outputs : bool
        True until the runtime clears it before :meth:`disconnect` because the run failed or was interrupted:
        files the backend writes at disconnect (a sim's ``record`` and ``achieved_out``) are then discarded,
        leaving older ones as they were. Backends that write nothing ignore it.
    late_frames : int
        Frame slots the backend could not keep up with (a real-time sim that fell behind); 0 for backends
        that cannot fall behind. Read after :meth:`disconnect`.
    """

    name: ClassVar[str] = ""
    config_class: ClassVar[type[RobotConfig]] = RobotConfig
    late_frames: int = 0

    def __init__(self, config: RobotConfig | None = None, *, layout: MotorLayout | None = None):
        self.config = config if config is not None else self.config_class()
        self.layout: MotorLayout = layout if layout is not None else load_motor_layout(self.config.layout_file)
        self.keep_outputs = True

    @property
    def action_features(self) -> dict[str, type]:
        """Motor name -> value type (``float``, normalized [0, 1]), in command column order."""
        return {name: float for name in self.layout.motor_names}

    @property
    def observation_features(self) -> dict[str, Any]:
        """Observation key -> shape: ``motor_positions`` (achieved or last commanded, normalized)."""
        return {"motor_positions": (self.layout.n_motors,)}

    @property
    @abstractmethod
    def is_connected(self) -> bool:
        """True between :meth:`connect` and :meth:`disconnect`."""

    @abstractmethod
    def connect(self) -> None:
        """Open the device (port, simulator); the head may be anywhere afterwards (see get_observation)."""

    @abstractmethod
    def send_action(self, command: np.ndarray) -> np.ndarray:
        """Send one command, shape (n_motors,), values in [0, 1]; return the command that was sent."""

    @abstractmethod
    def get_observation(self) -> dict[str, Any]:
        """``{"motor_positions": (n_motors,) normalized}`` and whatever else the backend reads."""

    @abstractmethod
    def disconnect(self) -> None:
        """Release the device. Safe to call twice."""

    def on_song_start(self) -> None:
        """Called by the runtime at the moment the song starts (after the ramp-in). Default: nothing.

        A real-time sim starts its recording and ``achieved_out`` here.
        """
        return None

    def __enter__(self) -> "Robot":
        self.connect()
        return self

    def __exit__(self, *exc: object) -> None:
        self.disconnect()


REQUIRED_METHODS: tuple[str, ...] = ("connect", "send_action", "get_observation", "disconnect")
"""What a class needs to be used as a robot (``--robot MODULE:CLASS``)."""
