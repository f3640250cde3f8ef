"""``python -m singingbot.sim play ...``: see :mod:`singingbot.sim.cli`."""

import sys
from collections.abc import Sequence

from singingbot.cli import OneLineParser, common_options, run_guarded
from singingbot.signals import sigterm_as_interrupt
from singingbot.sim import cli


def main(argv: Sequence[str] | None = None) -> int:
    parser = OneLineParser(prog="python -m singingbot.sim", description="The simulated Hobbs head.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    cli.register(sub, common_options())
    args = parser.parse_args(argv)
    with sigterm_as_interrupt():
        return run_guarded(f"singingbot.sim {args.command}", args.func, args)


if __name__ == "__main__":
    sys.exit(main())
