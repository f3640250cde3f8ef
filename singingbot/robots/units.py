"""Motor units of a plug-in robot: our normalized command in [0, 1] <-> the robot's value, per LeRobot's modes.

LeRobot's motor buses (``lerobot.motors.MotorNormMode``) read and write calibrated motors in one of three
units; :class:`NormMode` has the same names and values, plus ``NORMALIZED`` for robots written for SingingBot
that take our [0, 1] as is. For a command ``c`` of a motor whose robot config ``range_deg`` is ``[lo, hi]``:

- ``RANGE_M100_100``: ``200 c - 100`` (-100 at ``lo``, 100 at ``hi``), LeRobot's usual unit of ``<motor>.pos``;
- ``RANGE_0_100``: ``100 c`` (LeRobot's grippers);
- ``DEGREES``: ``(c - 0.5) (hi - lo)``, degrees from the middle of the range, as LeRobot reads a calibrated
  motor in degrees from the middle of its calibrated range;
- ``NORMALIZED``: ``c``.

The conversion is linear and exact both ways; it never clips: what reaches it is already clipped to [0, 1] and
slew-limited (:class:`singingbot.robots.safety.SafeRobot` comes first).
"""

from enum import StrEnum

import numpy as np

from singingbot.motor_layout import Motor


class NormMode(StrEnum):
    """A plug-in robot's unit for one action feature (values as LeRobot's ``MotorNormMode``)."""

    RANGE_M100_100 = "range_m100_100"
    RANGE_0_100 = "range_0_100"
    DEGREES = "degrees"
    NORMALIZED = "normalized"

    @classmethod
    def parse(cls, text: object) -> "NormMode":
        """``"RANGE_M100_100"`` or ``"range_m100_100"`` (any case) -> the mode; ValueError names the choices."""
        if isinstance(text, str):
            for mode in cls:
                if text.lower() in (mode.value, mode.name.lower()):
                    return mode
        raise ValueError(f"expected one of {', '.join(m.name for m in cls)}, got {text!r}")


def to_robot(command: float, motor: Motor, mode: NormMode) -> float:
    """Our normalized command (in [0, 1]) of ``motor`` -> the robot's value in ``mode``."""
    if mode is NormMode.RANGE_M100_100:
        return 200.0 * command - 100.0
    if mode is NormMode.RANGE_0_100:
        return 100.0 * command
    if mode is NormMode.DEGREES:
        return (command - 0.5) * motor.span_deg
    return float(command)


def from_robot(value: float, motor: Motor, mode: NormMode) -> float:
    """The robot's value in ``mode`` -> our normalized command (not clipped; the inverse of :func:`to_robot`)."""
    if mode is NormMode.RANGE_M100_100:
        return (value + 100.0) / 200.0
    if mode is NormMode.RANGE_0_100:
        return value / 100.0
    if mode is NormMode.DEGREES:
        return value / motor.span_deg + 0.5
    return float(value)


def is_finite_number(value: object) -> bool:
    """True for a real, finite number (a robot's reply may hold anything)."""
    return isinstance(value, (int, float, np.floating, np.integer)) and bool(np.isfinite(value))
