"""``--robot maestro --port /dev/ttyACM0``: Pololu Maestro USB servo controllers over pyserial.

Several Maestros share one port, each addressed by its device number (Pololu protocol). Each frame
is one write: per device, runs of consecutive channels go out as one Set Multiple Targets command
where the device supports it (Mini Maestro 12/18/24), other channels as Set Target. On connect every
device is asked for its errors (a device that does not answer is a one-line error) and for its
positions (the safety layer ramps from there to the first frame). The wiring and pulse ranges are the
channel table (:mod:`singingbot.robots.channel_table`, default ``singingbot/data/configs/hobbs_maestro.yaml``).
"""

from typing import Any

import numpy as np

from singingbot.errors import RobotError
from singingbot.robot_interface.robot import Robot
from singingbot.robots import pololu
from singingbot.robots.channel_table import ChannelTable, load_channel_table
from singingbot.robots.config_maestro import MaestroConfig


def frame_bytes(table: ChannelTable, command: np.ndarray) -> bytes:
    """The bytes that set every motor to ``command`` (n_motors,) in [0, 1]."""
    targets = table.targets_qus(command)
    out = bytearray()
    for number, device in sorted(table.devices.items()):
        wired = sorted((ch.channel, t) for ch, t in zip(table.channels, targets, strict=True) if ch.device == number)
        i = 0
        while i < len(wired):
            j = i + 1
            while device.multiple_targets and j < len(wired) and wired[j][0] == wired[j - 1][0] + 1:
                j += 1
            if j - i >= 2:
                out += pololu.set_multiple_targets(number, wired[i][0], [t for _, t in wired[i:j]])
            else:
                out += pololu.set_target(number, *wired[i])
            i = j
    return bytes(out)


class MaestroRobot(Robot):
    """Hobbs (or any layout) on Pololu Maestros.

    Attributes
    ----------
    table : ChannelTable
    errors : {device number: error bits} read on connect (0 = none)
    """

    name = "maestro"
    config_class = MaestroConfig
    config: MaestroConfig

    def __init__(self, config: MaestroConfig | None = None):
        super().__init__(config)
        if self.layout.maestro is None:
            raise RobotError(f"{self.layout.path}: key 'maestro': missing; name the Maestro channel table there")
        if not self.config.port:
            raise RobotError("--robot maestro: needs --port (the Maestro's command port, e.g. /dev/ttyACM0)")
        self.table = load_channel_table(self.layout.maestro, self.layout)
        self.port: Any = None
        self.errors: dict[int, int] = {}

    @property
    def is_connected(self) -> bool:
        return self.port is not None

    def connect(self) -> None:
        """Open the port and check that every device answers Get Errors."""
        name = self.config.port
        import serial

        try:
            self.port = serial.Serial(
                name,
                baudrate=self.config.baud or self.table.baud,
                timeout=self.config.timeout_s,
                write_timeout=self.config.timeout_s,
            )
        except (serial.SerialException, OSError, ValueError) as exc:
            raise RobotError(f"{name}: cannot open serial port ({_reason(exc)})") from None
        try:
            self.port.reset_input_buffer()
            for number in sorted(self.table.devices):
                self.errors[number] = pololu.reply_value(
                    self._ask(pololu.get_errors(number), f"device {number} Get Errors")
                )
        except BaseException:
            self.disconnect()
            raise

    def _ask(self, query: bytes, what: str) -> bytes:
        self._write(query)
        reply = self._read(2)
        if len(reply) != 2:
            raise RobotError(
                f"{self.config.port}: Maestro {what}: no reply within {self.config.timeout_s:g} s "
                "(check the device number, and that the Maestro's serial mode is USB Dual Port or USB Chained)"
            )
        return reply

    def _write(self, data: bytes) -> None:
        import serial

        try:
            self.port.write(data)
        except (serial.SerialException, OSError) as exc:
            raise RobotError(f"{self.config.port}: serial device lost ({_reason(exc)})") from None

    def _read(self, n: int) -> bytes:
        import serial

        try:
            return bytes(self.port.read(n))
        except (serial.SerialException, OSError) as exc:
            raise RobotError(f"{self.config.port}: serial device lost ({_reason(exc)})") from None

    def send_action(self, command: np.ndarray) -> np.ndarray:
        """Write one frame; returns the command the quarter-microsecond targets stand for."""
        if self.port is None:
            raise RobotError("--robot maestro: not connected")
        command = np.asarray(command, dtype=float)
        self._write(frame_bytes(self.table, command))
        return np.array(
            [ch.command_of(t) for ch, t in zip(self.table.channels, self.table.targets_qus(command), strict=True)]
        )

    def get_observation(self) -> dict[str, Any]:
        """``{"motor_positions": (n_motors,)}`` from Get Position (the pulse each channel sends now)."""
        if self.port is None:
            raise RobotError("--robot maestro: not connected")
        self._write(b"".join(pololu.get_position(ch.device, ch.channel) for ch in self.table.channels))
        reply = self._read(2 * len(self.table.channels))
        if len(reply) != 2 * len(self.table.channels):
            raise RobotError(
                f"{self.config.port}: Maestro Get Position: {len(reply)} of {2 * len(self.table.channels)} reply bytes"
            )
        positions = [
            ch.command_of(pololu.reply_value(reply[2 * i : 2 * i + 2])) for i, ch in enumerate(self.table.channels)
        ]
        return {"motor_positions": np.array(positions), "errors": dict(self.errors)}

    def disconnect(self) -> None:
        if self.port is not None:
            try:
                self.port.close()
            except OSError:
                pass
            self.port = None


def _reason(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return text[0] if text else type(exc).__name__
