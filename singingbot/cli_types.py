"""Argument types shared by the command lines: each setting is validated once, here, for every command.

argparse turns their ``ArgumentTypeError`` into one line on stderr and exit code 2 (see ``singingbot.cli``).
"""

import argparse
import math
from collections.abc import Callable
from pathlib import Path

MIN_FPS, MAX_FPS = 1.0, 240.0
MIN_SIZE, MAX_SIZE = 16, 1024
MAX_SETTLE_S = 10.0


def _number(text: str, kind: type, what: str) -> float | int:
    try:
        value = kind(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
    if isinstance(value, float) and not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}")
    return value


def frame_rate(text: str) -> float:
    """A frame rate in frames per second, within [1, 240]."""
    value = _number(text, float, "frames per second")
    if not MIN_FPS <= value <= MAX_FPS:
        raise argparse.ArgumentTypeError(f"expected frames per second in [{MIN_FPS:g}, {MAX_FPS:g}], got {value}")
    return value


def positive_int(text: str) -> int:
    """An integer >= 1 (counts: ``--n``, ``--workers``, ``--chunk-size``, ``--budget``)."""
    value = _number(text, int, "a whole number >= 1")
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {value}")
    return value


def render_size(text: str) -> int:
    """A square render size in pixels: even (H.264 4:2:0), within [16, 1024]."""
    value = _number(text, int, "an even number of pixels")
    if value < MIN_SIZE or value > MAX_SIZE or value % 2:
        raise argparse.ArgumentTypeError(f"expected an even number of pixels in [{MIN_SIZE}, {MAX_SIZE}], got {value}")
    return value


def settle_seconds(text: str) -> float:
    """Seconds of physics a pose is held before it is read, in (0, 10]."""
    value = _number(text, float, "seconds")
    if not 0.0 < value <= MAX_SETTLE_S:
        raise argparse.ArgumentTypeError(f"expected seconds in (0, {MAX_SETTLE_S:g}], got {value}")
    return value


def settle_hold(text: str) -> float | str:
    """``still`` (hold until the face is still, see ``SimHobbs.settle_until_still``) or seconds in (0, 10]."""
    if text.strip().lower() == "still":
        return "still"
    try:
        return settle_seconds(text)
    except argparse.ArgumentTypeError as exc:
        raise argparse.ArgumentTypeError(f"{exc} (or 'still')") from None


def bounded(kind: type, low: float, high: float, what: str) -> Callable[[str], float | int]:
    """An argparse type: a ``kind`` (int or float) within [low, high], named ``what`` in the message."""

    def parse(text: str) -> float | int:
        value = _number(text, kind, what)
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"expected {what} in [{low:g}, {high:g}], got {value:g}")
        return value

    parse.__name__ = what.replace(" ", "_")
    return parse


def add_face_source_arguments(parser: argparse.ArgumentParser, *, motors_help: str) -> None:
    """The face source of ``play`` and ``perform``: one of ``--video`` / ``--track`` / ``--motors`` (none: the
    audio-only driver), and ``--timecode-fps`` for a Live Link Face ``--track``."""
    src = parser.add_mutually_exclusive_group()
    src.add_argument("--video", type=Path, help="a face video (avatar) to extract blendshapes from")
    src.add_argument("--track", type=Path, help="a BlendshapeTrack CSV (ours or Live Link Face)")
    src.add_argument("--motors", type=Path, help=motors_help)
    parser.add_argument(
        "--timecode-fps",
        type=frame_rate,
        default=None,
        help="Live Link Face timecode rate of --track (default: inferred)",
    )


def add_robot_arguments(parser: argparse.ArgumentParser) -> None:
    """Which head a live command drives and how to reach it (``perform``, ``mirror``)."""
    from singingbot.robots.factory import robot_help

    parser.add_argument("--robot", default="sim", help=f"{robot_help()} (default sim)")
    parser.add_argument("--robot-config", type=Path, default=None, help="robot YAML (default: the bundled hobbs.yaml)")
    parser.add_argument("--port", default=None, help="serial port of --robot maestro (e.g. /dev/ttyACM0)")
    parser.add_argument("--baud", type=int, default=None, help="serial baud rate (default: the channel table's)")
