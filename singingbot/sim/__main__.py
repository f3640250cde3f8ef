"""``python -m singingbot.sim play ...``: see :mod:`singingbot.sim.cli`."""

import argparse
from collections.abc import Sequence

from singingbot.cli import OneLineParser, common_options, exit_frozen, run_command_line


def build_parser() -> argparse.ArgumentParser:
    """The ``python -m singingbot.sim`` parser (its one command, ``play``, is also ``singingbot play``)."""
    from singingbot.cli_help import add_examples
    from singingbot.sim import cli

    parser = OneLineParser(prog="python -m singingbot.sim", description="The simulated Hobbs head.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    cli.register(sub, common_options())
    add_examples(parser, program="python -m singingbot.sim")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m singingbot.sim`` on ``argv`` (default ``sys.argv[1:]``); the exit code."""
    return run_command_line("singingbot.sim", build_parser, argv)


if __name__ == "__main__":
    exit_frozen(main())
