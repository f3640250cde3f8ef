"""Option groups shared by the command lines: each option is spelled, typed and defaulted once, here.

A command adds the groups it has (``add_output_option(p, help="robot video to write (.mp4)")``); the
help may be worded for the command, the flag, its type and its default may not. Values are checked by
the types of :mod:`singingbot.cli_types`; output paths by :func:`singingbot.io.outputs.check_outputs`.
"""

import argparse
from pathlib import Path

from singingbot.cli_types import frame_rate, render_size

DEFAULT_SIZE = 256
DEFAULT_FPS = 30.0
SIZE_HELP = "render size in pixels (default 256)"
FPS_HELP = "output frame rate (default 30)"
MAPPING_HELP = "BS2Action YAML (default: the bundled bs2action.yaml)"

Options = argparse.ArgumentParser | argparse._ArgumentGroup
"""A parser or one of its argument groups: either takes the options."""


def add_quiet_option(parser: Options) -> None:
    """``--quiet`` / ``-q``: no progress bars or summaries (every command has it)."""
    parser.add_argument("--quiet", "-q", action="store_true", help="no progress bars or summaries")


def add_output_option(parser: Options, *, help: str, long: str = "--output", required: bool = True) -> None:
    """``-o`` / ``--output`` (or ``-o`` / ``--out`` with ``long="--out"``): the output path (required by default)."""
    if required:
        parser.add_argument("-o", long, type=Path, required=True, help=help)
    else:
        parser.add_argument("-o", long, type=Path, default=None, help=help)


def add_size_option(parser: Options, *, help: str = SIZE_HELP) -> None:
    """``--size``: square render size in pixels, even, in [16, 1024] (default 256)."""
    parser.add_argument("--size", type=render_size, default=DEFAULT_SIZE, help=help)


def add_fps_option(parser: Options, *, help: str | None = FPS_HELP, default: float | None = DEFAULT_FPS) -> None:
    """``--fps``: frames per second in [1, 240] (default 30; ``default=None``: keep the input's rate)."""
    parser.add_argument("--fps", type=frame_rate, default=default, help=help)


def add_seed_option(parser: Options, *, help: str | None = None) -> None:
    """``--seed``: an integer seed (default 0)."""
    parser.add_argument("--seed", type=int, default=0, help=help)


def add_mapping_option(parser: Options, *, help: str = MAPPING_HELP) -> None:
    """``--mapping``: the BS2Action YAML (default None: the bundled ``bs2action.yaml``)."""
    parser.add_argument("--mapping", type=Path, default=None, help=help)


def add_latency_option(parser: Options, *, help: str) -> None:
    """``--no-latency-compensation``: do not send commands earlier by the robot's measured latency."""
    parser.add_argument("--no-latency-compensation", action="store_true", help=help)


def add_robot_options(parser: Options, *, robots: str) -> None:
    """Which head a live command drives and how to reach it (``perform``, ``mirror``); ``robots`` is the
    ``--robot`` help that lists the backends (:func:`singingbot.robots.robot_help`)."""
    parser.add_argument("--robot", default="sim", help=f"{robots} (default sim)")
    parser.add_argument("--robot-config", type=Path, default=None, help="robot YAML (default: the bundled hobbs.yaml)")
    parser.add_argument("--port", default=None, help="serial port of --robot maestro (e.g. /dev/ttyACM0)")
    parser.add_argument("--baud", type=int, default=None, help="serial baud rate (default: the channel table's)")
