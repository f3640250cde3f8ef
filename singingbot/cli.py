"""The ``singingbot`` command line: one subcommand per pipeline stage.

Each stage's module exposes ``register(subparsers, common)``; this file only wires them and turns
every :class:`~singingbot.errors.SingingBotError` into one line on stderr and exit code 2.
"""

import sys

try:  # a Ctrl-C while the command starts: the same one line as later, not a traceback of an import
    import argparse
    import gc
    import importlib
    from collections.abc import Callable, Sequence
    from typing import NoReturn

    from singingbot.cli_options import add_quiet_option
    from singingbot.errors import SingingBotError
    from singingbot.io.outputs import Terminated, outputs_together
    from singingbot.signals import interrupt_behind, interrupts_ignored, sigterm_as_interrupt
except KeyboardInterrupt:
    print("singingbot: interrupted; no partial output was left", file=sys.stderr)
    raise SystemExit(130) from None

COMMAND_MODULES: tuple[str, ...] = (
    "singingbot.mapping.cli",
    "singingbot.sources.cli",
    "singingbot.songs.cli",
    "singingbot.baselines.cli",
    "singingbot.dataset.cli",
    "singingbot.metrics.cli",
    "singingbot.calibration.cli",
    "singingbot.sim.cli",
    "singingbot.perform.cli",
    "singingbot.mirror.cli",
    "singingbot.study.cli",
    "singingbot.tune.cli",
)


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line on stderr (exit 2), like every other user error."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def common_options() -> argparse.ArgumentParser:
    """Options every subcommand takes."""
    common = OneLineParser(add_help=False)
    add_quiet_option(common)
    return common


def interrupted(prog: str, exc: KeyboardInterrupt) -> int:
    """Say that ``prog`` stopped on Ctrl-C (exit 130) or SIGTERM (exit 143)."""
    if isinstance(exc, Terminated):
        print(f"{prog}: terminated (SIGTERM); no partial output was left", file=sys.stderr)
        return 143
    print(f"{prog}: interrupted; no partial output was left", file=sys.stderr)
    return 130


def interrupted_import(prog: str, exc: ImportError) -> int:
    """:func:`interrupted` for the Ctrl-C or SIGTERM an ImportError stands for (a compiled module's init that was
    interrupted); any other ImportError is raised again."""
    cause = interrupt_behind(exc)
    if cause is None:
        raise exc
    return interrupted(prog, cause)


def run_guarded(prog: str, func: Callable[[argparse.Namespace], int | None], args: argparse.Namespace) -> int:
    """Run ``func(args)``; report a SingingBotError as one line and return 2, Ctrl-C 130, SIGTERM 143."""
    try:
        if getattr(args, "outputs_together", False):  # all of the command's files, or none of them
            with outputs_together():
                return int(func(args) or 0)
        return int(func(args) or 0)
    except SingingBotError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        return interrupted(prog, exc)
    except ImportError as exc:
        return interrupted_import(prog, exc)


DESCRIPTION = "SingingBot: make a robot face sing (song -> blendshapes -> motors -> MuJoCo head -> metrics)."


def build_parser() -> argparse.ArgumentParser:
    """The ``singingbot`` parser: every stage's subcommands, listed by stage, each ``--help`` ending in examples."""
    from singingbot import __version__
    from singingbot.cli_help import add_examples, stage_listing

    parser = OneLineParser(prog="singingbot")
    parser.add_argument("--version", action="version", version=f"singingbot {__version__}")
    # The flat list of commands is hidden (so usage names COMMAND itself): the description lists them by stage.
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", help=argparse.SUPPRESS)
    parser.usage = "%(prog)s [-h] [--version] COMMAND ..."  # set after add_subparsers: subcommands' prog stays short
    common = common_options()
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub, common)
    parser.description = f"{DESCRIPTION}\n\n{stage_listing(parser)}"
    add_examples(parser)
    return parser


def run_command_line(
    prog: str, parser_factory: Callable[[], argparse.ArgumentParser], argv: Sequence[str] | None
) -> int:
    """Build the parser, parse ``argv`` and run the chosen command (:func:`run_guarded`); the exit code.

    SIGTERM removes temporary outputs as Ctrl-C does, from start-up on. Building the parser imports every command:
    a signal there is held until the imports are done (C code under an import cannot take the exception), then
    reported as one line with 130 / 143.
    """
    with sigterm_as_interrupt():
        try:
            with interrupts_ignored():
                args = parser_factory().parse_args(argv)
        except KeyboardInterrupt as exc:
            return interrupted(prog, exc)
        except ImportError as exc:
            return interrupted_import(prog, exc)
        return run_guarded(f"{prog} {args.command}", args.func, args)


def main(argv: Sequence[str] | None = None) -> int:
    """The ``singingbot`` command on ``argv`` (default ``sys.argv[1:]``); the exit code."""
    return run_command_line("singingbot", build_parser, argv)


def exit_frozen(status: int) -> NoReturn:
    """Exit with ``status`` after a command has returned (every output written and closed): the heap is frozen
    first, which spares the interpreter's exit a last collection of every module's objects (rerun alone is ~720
    modules: 0.4-1.2 s of a play's wall time). For entry points only; a program that calls a command's ``main``
    keeps collecting."""
    gc.freeze()
    sys.exit(status)


def entry() -> NoReturn:
    """The console script and ``python -m singingbot``: :func:`main`, then :func:`exit_frozen` with its status."""
    exit_frozen(main())


if __name__ == "__main__":
    entry()
