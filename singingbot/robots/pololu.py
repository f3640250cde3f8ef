"""Pololu Maestro serial protocol, "Pololu protocol" form: ``0xAA, device number, command & 0x7F, data...``.

The device number lets several Maestros share one serial line. Targets and positions are in
quarter-microseconds of servo pulse width, sent as two 7-bit bytes (low first). Reference:
Pololu Maestro Servo Controller User's Guide, section 5.e "Serial Servo Commands".
"""

from collections.abc import Sequence

POLOLU_START = 0xAA
SET_TARGET = 0x04  # compact 0x84
SET_MULTIPLE_TARGETS = 0x1F  # compact 0x9F; Mini Maestro 12/18/24 only
GET_POSITION = 0x10  # compact 0x90; reply: 2 bytes, quarter-us, low byte first
GET_ERRORS = 0x21  # compact 0xA1; reply: 2 bytes, error bits, low byte first
MAX_TARGET = 0x3FFF
"""Largest target a 14-bit command can carry (quarter-microseconds)."""


def _data14(value: int) -> list[int]:
    if not 0 <= value <= MAX_TARGET:
        raise ValueError(f"Maestro target {value} quarter-us is outside 0..{MAX_TARGET}")
    return [value & 0x7F, (value >> 7) & 0x7F]


def set_target(device: int, channel: int, target_qus: int) -> bytes:
    """Set one channel's target (quarter-microseconds)."""
    return bytes([POLOLU_START, device, SET_TARGET, channel, *_data14(target_qus)])


def set_multiple_targets(device: int, first_channel: int, targets_qus: Sequence[int]) -> bytes:
    """Set consecutive channels ``first_channel, first_channel + 1, ...`` in one command."""
    data = [b for t in targets_qus for b in _data14(int(t))]
    return bytes([POLOLU_START, device, SET_MULTIPLE_TARGETS, len(targets_qus), first_channel, *data])


def get_position(device: int, channel: int) -> bytes:
    """Ask for one channel's current pulse width (reply: 2 bytes, quarter-microseconds)."""
    return bytes([POLOLU_START, device, GET_POSITION, channel])


def get_errors(device: int) -> bytes:
    """Ask for (and clear) the device's error bits (reply: 2 bytes)."""
    return bytes([POLOLU_START, device, GET_ERRORS])


def reply_value(reply: bytes) -> int:
    """A 2-byte reply (low byte first) as an integer."""
    return reply[0] | (reply[1] << 8)
