"""The Maestro channel table: motor -> (device, channel, min_us, max_us, reversed), from YAML.

The table is named by the robot config (``maestro: hobbs_maestro.yaml`` in ``singingbot/data/configs/hobbs.yaml``)
and lists every motor of the layout. A command ``c`` in [0, 1] becomes the pulse
``min_us + c * (max_us - min_us)`` (``reversed``: ``1 - c``), sent in quarter-microseconds.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from singingbot.errors import ConfigError
from singingbot.motor_layout import MotorLayout
from singingbot.yaml_io import load_yaml, require_mapping, require_number

PULSE_RANGE_US = (64.0, 4000.0)
"""Pulse widths a Maestro can send (its targets are 14-bit quarter-microseconds)."""


@dataclass(frozen=True)
class MaestroDevice:
    """One controller on the line: its device number, channel count and whether it has Set Multiple Targets."""

    number: int
    channels: int
    multiple_targets: bool
    model: str = ""


@dataclass(frozen=True)
class ServoChannel:
    """Where one motor is wired and its pulse range (microseconds)."""

    motor: str
    device: int
    channel: int
    min_us: float
    max_us: float
    reversed: bool = False

    def target_qus(self, command: float) -> int:
        """Normalized command in [0, 1] -> Maestro target in quarter-microseconds."""
        c = 1.0 - command if self.reversed else command
        return int(round(4.0 * (self.min_us + c * (self.max_us - self.min_us))))

    def command_of(self, target_qus: int) -> float:
        """Inverse of :meth:`target_qus` (not clipped)."""
        c = (target_qus / 4.0 - self.min_us) / (self.max_us - self.min_us)
        return 1.0 - c if self.reversed else c


@dataclass(frozen=True)
class ChannelTable:
    """Devices on the line and one :class:`ServoChannel` per motor, in the layout's column order."""

    devices: dict[int, MaestroDevice]
    channels: tuple[ServoChannel, ...]
    baud: int
    path: Path

    def targets_qus(self, command: np.ndarray) -> list[int]:
        """One target per motor (column order)."""
        return [ch.target_qus(float(c)) for ch, c in zip(self.channels, command, strict=True)]


def load_channel_table(path: str | Path, layout: MotorLayout) -> ChannelTable:
    """Read and validate a channel table for ``layout``.

    Raises
    ------
    ConfigError
        Missing file or key, a motor missing or unknown, an unknown device, a channel out of the
        device's range or used twice, a pulse range outside 64-4000 us or with min >= max.
    """
    path = Path(path)
    doc = require_mapping(load_yaml(path), path, "<top level>")
    baud = int(require_number(doc.get("baud", 115200), path, "baud"))
    devices = {}
    for number, entry in require_mapping(doc.get("devices"), path, "devices").items():
        key = f"devices.{number}"
        if not isinstance(number, int) or not 0 <= number <= 127:
            raise ConfigError(f"{path}: key '{key}': expected a device number 0-127")
        entry = require_mapping(entry, path, key)
        channels = int(require_number(entry.get("channels"), path, f"{key}.channels"))
        if channels not in (6, 12, 18, 24):
            raise ConfigError(f"{path}: key '{key}.channels': expected 6, 12, 18 or 24, got {channels}")
        multi = entry.get("multiple_targets", channels > 6)
        if not isinstance(multi, bool):
            raise ConfigError(f"{path}: key '{key}.multiple_targets': expected true or false, got {multi!r}")
        devices[number] = MaestroDevice(number, channels, multi, str(entry.get("model", "")))
    motors = require_mapping(doc.get("motors"), path, "motors")
    unknown = [m for m in motors if m not in layout.motor_index]
    if unknown:
        raise ConfigError(f"{path}: key 'motors.{unknown[0]}': not a motor of {layout.path.name}")
    table, used = [], {}
    for name in layout.motor_names:
        key = f"motors.{name}"
        if name not in motors:
            raise ConfigError(f"{path}: key '{key}': missing; every motor of {layout.path.name} needs a channel")
        entry = require_mapping(motors[name], path, key)
        device = entry.get("device")
        if device not in devices:
            raise ConfigError(f"{path}: key '{key}.device': {device!r} is not listed under 'devices'")
        channel = entry.get("channel")
        if not isinstance(channel, int) or not 0 <= channel < devices[device].channels:
            raise ConfigError(
                f"{path}: key '{key}.channel': expected 0-{devices[device].channels - 1} on device {device}, got {channel!r}"
            )
        if (device, channel) in used:
            raise ConfigError(
                f"{path}: key '{key}.channel': device {device} channel {channel} is also {used[device, channel]}"
            )
        used[device, channel] = name
        lo = require_number(entry.get("min_us"), path, f"{key}.min_us")
        hi = require_number(entry.get("max_us"), path, f"{key}.max_us")
        if not PULSE_RANGE_US[0] <= lo < hi <= PULSE_RANGE_US[1]:
            raise ConfigError(f"{path}: key '{key}': expected 64 <= min_us < max_us <= 4000, got [{lo:g}, {hi:g}]")
        rev = entry.get("reversed", False)
        if not isinstance(rev, bool):
            raise ConfigError(f"{path}: key '{key}.reversed': expected true or false, got {rev!r}")
        table.append(ServoChannel(name, device, channel, lo, hi, rev))
    return ChannelTable(devices, tuple(table), baud, path)
