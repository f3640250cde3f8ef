"""The shared argparse types and argument groups of singingbot.cli_types: exact bounds and messages."""

import argparse

import pytest

from singingbot.cli_options import add_robot_options
from singingbot.cli_types import bounded
from singingbot.sources.selection import add_source_arguments


def test_bounded_accepts_its_closed_range_and_names_it_when_not():
    port = bounded(int, 0, 65535, "a TCP port")
    assert port("0") == 0 and port("65535") == 65535 and isinstance(port("80"), int)
    with pytest.raises(argparse.ArgumentTypeError, match=r"^expected a TCP port in \[0, 65535\], got 65536$"):
        port("65536")
    with pytest.raises(argparse.ArgumentTypeError, match=r"^expected a TCP port, got '8.5'$"):
        port("8.5")
    seconds = bounded(float, 0.5, 600, "seconds")
    assert seconds("0.5") == 0.5 and seconds("600") == 600.0
    for bad, message in (("0.49", "expected seconds in [0.5, 600], got 0.49"), ("nan", "expected seconds, got 'nan'")):
        with pytest.raises(argparse.ArgumentTypeError) as exc:
            seconds(bad)
        assert str(exc.value) == message


def test_shared_groups_parse_as_each_command_had_them():
    p = argparse.ArgumentParser()
    add_source_arguments(p, helps={"motors": "motors"})
    add_robot_options(p, robots="sim, maestro or MODULE:CLASS")
    assert "sim, maestro or MODULE:CLASS (default sim)" in p.format_help()
    args = p.parse_args(["--track", "t.csv", "--timecode-fps", "60", "--robot", "maestro", "--port", "/dev/x"])
    assert (str(args.track), args.video, args.motors, args.timecode_fps) == ("t.csv", None, None, 60.0)
    assert (args.robot, args.port, args.baud, args.robot_config) == ("maestro", "/dev/x", None, None)
    assert p.parse_args([]).robot == "sim"
    with pytest.raises(SystemExit):  # --video, --track and --motors exclude one another
        p.parse_args(["--track", "t.csv", "--motors", "m.csv"])
