"""The ``singingbot`` command line: one subcommand per pipeline stage.

Each stage's module exposes ``register(subparsers, common)``; this file only wires them and turns
every :class:`~singingbot.errors.SingingBotError` into one line on stderr and exit code 2.
"""

import argparse
import importlib
import sys
from collections.abc import Callable, Sequence

from singingbot.errors import SingingBotError

COMMAND_MODULES: tuple[str, ...] = (
    "singingbot.mapping.cli",
    "singingbot.sources.cli",
    "singingbot.songs.cli",
    "singingbot.baselines.cli",
    "singingbot.dataset.cli",
    "singingbot.metrics.cli",
    "singingbot.calibration.cli",
    "singingbot.sim.cli",
    "singingbot.study.cli",
)


def common_options() -> argparse.ArgumentParser:
    """Options every subcommand takes."""
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--quiet", "-q", action="store_true", help="no progress bars or summaries")
    return common


def run_guarded(prog: str, func: Callable[[argparse.Namespace], int | None], args: argparse.Namespace) -> int:
    """Run ``func(args)``; report a SingingBotError as one line and return 2."""
    try:
        return int(func(args) or 0)
    except SingingBotError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="singingbot",
        description="SingingBot: make a robot face sing (song -> blendshapes -> motors -> MuJoCo head -> metrics).",
    )
    from singingbot import __version__

    parser.add_argument("--version", action="version", version=f"singingbot {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    common = common_options()
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub, common)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return run_guarded(f"singingbot {args.command}", args.func, args)


if __name__ == "__main__":
    sys.exit(main())
