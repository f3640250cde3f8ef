"""``python -m singingbot.sim play ...``: see :mod:`singingbot.sim.cli`."""

import argparse
from collections.abc import Sequence

from singingbot.cli import (
    OneLineParser,
    common_options,
    exit_frozen,
    interrupted,
    interrupted_import,
    run_guarded,
)
from singingbot.signals import interrupts_ignored, raise_recorded_interrupt, sigterm_as_interrupt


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
    with sigterm_as_interrupt():
        try:
            with interrupts_ignored():  # imports the command: a signal there waits for it to finish
                args = build_parser().parse_args(argv)
            raise_recorded_interrupt()
        except KeyboardInterrupt as exc:
            return interrupted("singingbot.sim", exc)
        except ImportError as exc:
            return interrupted_import("singingbot.sim", exc)
        return run_guarded(f"singingbot.sim {args.command}", args.func, args)


if __name__ == "__main__":
    exit_frozen(main())
