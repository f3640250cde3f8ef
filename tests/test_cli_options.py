"""The shared option groups: one spelling, type and default per option, in every command that has it."""

import argparse
from pathlib import Path

import pytest

from singingbot.cli import build_parser
from singingbot.cli_options import (
    add_fps_option,
    add_latency_option,
    add_mapping_option,
    add_output_option,
    add_quiet_option,
    add_seed_option,
    add_size_option,
)
from singingbot.cli_types import frame_rate, render_size


def _commands(parser: argparse.ArgumentParser, name: str = "singingbot"):
    yield name, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub, child in action.choices.items():
                yield from _commands(child, f"{name} {sub}")


def _option(parser: argparse.ArgumentParser, flag: str) -> argparse.Action | None:
    return next((a for a in parser._actions if flag in a.option_strings), None)


OWN_RULES = {"singingbot avatar": {"--size"}}
"""The ICT avatar renders up to 2048 px (its own type); every other --size is the sim's render size."""


def test_every_command_types_and_defaults_the_shared_options_alike():
    seen = {"--size": 0, "--fps": 0, "--seed": 0, "--quiet": 0}
    for name, parser in _commands(build_parser()):
        for flag, kind, default in (("--size", render_size, 256), ("--seed", int, 0), ("--quiet", None, False)):
            action = _option(parser, flag)
            if action is None or flag in OWN_RULES.get(name, ()):
                continue
            seen[flag] += 1
            assert (action.type, action.default) == (kind, default), (name, flag)
        fps = _option(parser, "--fps")
        if fps is not None:
            seen["--fps"] += 1
            assert fps.type is frame_rate and fps.default in (30.0, None), name
        output = _option(parser, "-o")
        if output is not None:
            assert output.type is Path and output.option_strings[1] in ("--output", "--out"), name
    assert seen["--size"] >= 6 and seen["--fps"] >= 5 and seen["--seed"] >= 6 and seen["--quiet"] >= 15


def test_groups_parse_their_defaults_and_values():
    p = argparse.ArgumentParser()
    add_quiet_option(p)
    add_output_option(p, help="out", long="--out")
    add_size_option(p)
    add_fps_option(p, default=None)
    add_seed_option(p)
    add_mapping_option(p)
    add_latency_option(p, help="no lag")
    args = p.parse_args(["-o", "x.csv"])
    assert (str(args.out), args.size, args.fps, args.seed, args.mapping, args.no_latency_compensation, args.quiet) == (
        "x.csv", 256, None, 0, None, False, False,
    )  # fmt: skip
    args = p.parse_args(["-q", "--out", "y", "--size", "64", "--fps", "25", "--seed", "7", "--mapping", "m.yaml"])
    assert (args.quiet, args.size, args.fps, args.seed, str(args.mapping)) == (True, 64, 25.0, 7, "m.yaml")


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--size", "255"], "argument --size: expected an even number of pixels in [16, 1024], got 255"),
        (["--fps", "0.5"], "argument --fps: expected frames per second in [1, 240], got 0.5"),
        (["--seed", "x"], "argument --seed: invalid int value: 'x'"),
        ([], "the following arguments are required: -o/--output"),
    ],
)
def test_bad_values_are_one_line_naming_the_option(capsys, argv, message):
    p = argparse.ArgumentParser(prog="x")
    add_output_option(p, help="out")
    add_size_option(p)
    add_fps_option(p)
    add_seed_option(p)
    with pytest.raises(SystemExit):
        p.parse_args(argv if not argv or argv[0] == "-o" else ["-o", "y", *argv])
    assert capsys.readouterr().err.splitlines()[-1] == f"x: error: {message}"
