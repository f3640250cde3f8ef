"""Docs that cannot drift: every command line in README.md, docs/*.md, the Makefile and the ``--help`` examples
is checked against the real parsers, the cheap ones are run on small inputs, and ``--help`` shows examples and
the commands by stage. See ``tests/docs_support.py`` for what counts as a command line."""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import numpy as np
import pytest
from docs_support import (
    CommandChecker,
    ShellCommand,
    all_parsers,
    classify,
    doc_commands,
    examples_of,
    help_text,
    makefile_commands,
    shell_lines,
    split_commands,
)

from singingbot.cli import build_parser
from singingbot.cli_help import STAGES, stage_listing
from singingbot.sim.__main__ import build_parser as build_sim_parser

ROOT = Path(__file__).resolve().parents[1]  # the checkout: README.md and docs/ are not package data
DOC_FILES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]

# Run for real (on the small inputs of `inputs`) when every input they name is one of those.
RUN_COMMANDS = {"drive", "map", "play", "perform"}
INPUTS = ("song.wav", "track.csv", "motors.csv", "lyrics.txt")
OUTPUT_OPTIONS = {"-o", "--output", "--out", "--motors-out", "--achieved-out", "--rrd", "--record", "--json", "--plot"}
FILE_NAME = re.compile(r"^[\w./~-]+\.[A-Za-z0-9]{2,4}$")


@pytest.fixture(scope="module")
def checker() -> CommandChecker:
    return CommandChecker({"singingbot": build_parser(), "singingbot.sim": build_sim_parser()}, ROOT)


def documented_commands() -> list[ShellCommand]:
    commands = [c for path in DOC_FILES for c in doc_commands(path, ROOT)]
    return commands + makefile_commands(ROOT / "Makefile", ROOT)


def example_commands() -> list[ShellCommand]:
    """The ``examples:`` lines of every ``--help``, as commands (``where`` = ``--help of <command>``)."""
    found = []
    for top in (build_parser(), build_sim_parser()):
        for _, parser in all_parsers(top):
            for line in examples_of(help_text(parser)):
                for words in split_commands(line):
                    kind_argv = classify(words)
                    assert kind_argv is not None, f"--help of {parser.prog}: {line!r} is not a singingbot command"
                    found.append(ShellCommand(f"--help of `{parser.prog}`", *kind_argv))
    return found


# --- the collector ------------------------------------------------------------------------------------------


def test_shell_lines_read_fences_continuations_comments_and_console_prompts() -> None:
    text = "\n".join(
        [
            "intro",  # 1
            "```bash",  # 2
            "singingbot map a.csv \\",  # 3
            "    -o b.csv   # a comment",  # 4
            "```",  # 5
            "```python",  # 6
            "singingbot not-shell",  # 7
            "```",  # 8
            "```console",  # 9
            "$ make demo",  # 10
            "demo: wrote out/robot.mp4",  # 11
            "```",  # 12
        ]
    )
    lines = list(shell_lines(text, "x.md"))
    assert lines == [("x.md:3", "singingbot map a.csv      -o b.csv   # a comment"), ("x.md:10", "make demo")]
    assert split_commands(lines[0][1]) == [["singingbot", "map", "a.csv", "-o", "b.csv"]]


def test_the_docs_show_commands_of_every_kind() -> None:
    commands = documented_commands()
    readme = [c for c in commands if c.where.startswith("README.md:")]
    assert {c.kind for c in readme} >= {"singingbot", "make"}
    assert {c.argv[0] for c in readme if c.kind == "make"} >= {"demo", "test"}
    assert {c.kind for c in commands} >= {"singingbot", "singingbot.sim", "script", "make"}
    assert len(commands) >= 40


# --- every command line against the real parsers -------------------------------------------------------------


def test_every_documented_command_parses_with_the_real_parsers(checker: CommandChecker) -> None:
    problems = [p for command in documented_commands() for p in checker.problems(command)]
    assert not problems, "\n".join(problems)


def test_every_help_example_parses_with_the_real_parsers(checker: CommandChecker) -> None:
    examples = example_commands()
    assert len(examples) >= 30
    problems = [p for command in examples for p in checker.problems(command)]
    assert not problems, "\n".join(problems)


def write_doc(tmp_path: Path, *lines: str) -> Path:
    doc = tmp_path / "guide.md"
    doc.write_text("# Guide\n\n```bash\n" + "\n".join(lines) + "\n```\n", encoding="utf-8")
    return doc


def test_an_option_removed_from_a_parser_fails_naming_file_line_and_option(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    doc = write_doc(tmp_path, "singingbot map track.csv -o motors.csv", "singingbot map track.csv -o m.csv --no-smooth")
    commands = doc_commands(doc, tmp_path)
    assert CommandChecker({"singingbot": build_parser()}, ROOT).problems(commands[1]) == []

    add_argument = argparse.ArgumentParser.add_argument

    def without_no_smooth(self: argparse.ArgumentParser, *names: str, **kwargs: object) -> argparse.Action | None:
        if "--no-smooth" in names and self.prog == "singingbot map":
            return None  # as if the option had been deleted from singingbot/mapping/cli.py
        return add_argument(self, *names, **kwargs)

    monkeypatch.setattr(argparse.ArgumentParser, "add_argument", without_no_smooth)
    checker = CommandChecker({"singingbot": build_parser()}, ROOT)
    assert [checker.problems(c) for c in commands] == [[], ["guide.md:5: `singingbot map` has no option --no-smooth"]]


@pytest.mark.parametrize(
    ("line", "problem"),
    [
        ("singingbot map t.csv -o m.csv --no-smoth", "guide.md:4: `singingbot map` has no option --no-smoth"),
        ("singingbot map t.csv -o m.csv --no-s", "guide.md:4: `singingbot map` has no option --no-s"),  # no prefixes
        ("singingbot eval robot.mp4 --audio s.wav --emotion x.onnx --jsn o.json",
         "guide.md:4: `singingbot eval` has no option --emotion\nguide.md:4: `singingbot eval` has no option --jsn"),
        ("singingbot mapp t.csv -o m.csv", "guide.md:4: `singingbot` has no command 'mapp' (has: map, "),
        ("singingbot study mk runs -o s/", "guide.md:4: `singingbot study` has no command 'mk' (has: make, serve, "),
        ("singingbot map t.csv", "guide.md:4: `singingbot map t.csv` does not parse: singingbot map: error: the "
         "following arguments are required: -o/--output (see --help)"),
        ("singingbot play s.wav -o r.mp4 --size 7", "guide.md:4: `singingbot play s.wav -o r.mp4 --size 7` does not "
         "parse: singingbot play: error: argument --size: expected an even number of pixels in [16, 1024], got 7"),
        ("make dem", "guide.md:4: make: no target 'dem' in the Makefile"),
        ("python benchmarks/table1.py --quik", "guide.md:4: `python benchmarks/table1.py` has no option --quik"),
        ("python benchmarks/bench_nothing.py", "guide.md:4: no script benchmarks/bench_nothing.py"),
    ],
)  # fmt: skip
def test_each_kind_of_drift_is_named(tmp_path: Path, checker: CommandChecker, line: str, problem: str) -> None:
    (command,) = doc_commands(write_doc(tmp_path, line), tmp_path)
    assert "\n".join(checker.problems(command)).startswith(problem)


def test_other_programs_and_prefixes_are_understood(tmp_path: Path, checker: CommandChecker) -> None:
    doc = write_doc(
        tmp_path,
        "cd out && MUJOCO_GL=egl nice -n 5 python -m singingbot.sim play s.wav -o r.mp4 > log.txt 2>&1",
        "git status; ffmpeg -i x.mp4 -y y.mp4 | tee log   # not ours: ignored",
        "/opt/venv/bin/python3 -m singingbot drive s.wav -o t.csv --style sad",
    )
    commands = doc_commands(doc, tmp_path)
    assert [(c.where, c.kind, c.argv[0]) for c in commands] == [
        ("guide.md:4", "singingbot.sim", "play"),
        ("guide.md:6", "singingbot", "drive"),
    ]
    assert [p for c in commands for p in checker.problems(c)] == []


# --- the cheap ones, run -------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def inputs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """song.wav (the bundled song's first 2.5 s), track.csv (the demo track, 2.5 s), motors.csv, lyrics.txt."""
    from singingbot.io.audio import load_audio, write_wav
    from singingbot.mapping import retarget
    from singingbot.paths import assets_dir
    from singingbot.tracks import BlendshapeTrack, read_blendshape_csv, write_blendshape_csv, write_motor_csv

    folder = tmp_path_factory.mktemp("doc-inputs")
    song = load_audio(assets_dir() / "default_song.wav", sample_rate=16000)
    write_wav(folder / "song.wav", song[: int(2.5 * 16000)], 16000)
    demo = read_blendshape_csv(assets_dir() / "demo_track.csv", quiet=True)
    n = int(2.5 * demo.fps)
    track = BlendshapeTrack(weights=demo.weights[:n], head_pose=demo.head_pose[:n], fps=demo.fps)
    write_blendshape_csv(track, folder / "track.csv")
    write_motor_csv(retarget(track), folder / "motors.csv")
    (folder / "lyrics.txt").write_text("la la la, sing along\n", encoding="utf-8")
    return folder


def run_plan(command: ShellCommand) -> tuple[list[str], list[str]] | None:
    """``(argv to run, outputs it must write)`` if the command is cheap and reads only :data:`INPUTS`, else None."""
    argv = list(command.argv)
    if command.kind not in {"singingbot", "singingbot.sim"} or not argv or argv[0] not in RUN_COMMANDS:
        return None
    outputs = [argv[i + 1] for i, w in enumerate(argv[:-1]) if w in OUTPUT_OPTIONS]
    reads = [w for w in argv if FILE_NAME.match(w) and w not in outputs]
    if any(Path(w).name != w or w not in INPUTS for w in reads) or any(argv.count(o) > 1 for o in outputs):
        return None  # another input, or an example of an output refused for being an input
    if "--viewer" in argv or "--side-by-side" in argv:
        return None  # needs a display / the user's ICT face model
    if argv[0] == "perform":  # moves nothing and plays no sound: the check for servos and sound cards
        argv += ["--dry-run", "--audio-out", "none"]
        outputs = [o for o in outputs if not argv[argv.index(o) - 1] == "--record"]
    return argv + ["--quiet"], outputs


@pytest.mark.slow
def test_cheap_documented_commands_run_on_small_inputs(
    inputs: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from singingbot.cli import main
    from singingbot.sim.__main__ import main as sim_main

    plans = {}  # one run per command and set of options: the same options on other files add nothing
    for command in documented_commands():
        plan = run_plan(command)
        if plan is not None:
            key = (command.kind, plan[0][0], frozenset(w for w in plan[0] if w.startswith("-")))
            plans.setdefault(key, (command, plan[0], plan[1]))
    assert {name for _, name, _ in plans} == RUN_COMMANDS, "the docs no longer show a cheap command of each kind"
    for (kind, _, _), (command, argv, outputs) in plans.items():
        work = tmp_path / f"run{len(list(tmp_path.iterdir()))}"
        work.mkdir()
        for name in INPUTS:
            (work / name).symlink_to(inputs / name)
        monkeypatch.chdir(work)
        code = (sim_main if kind == "singingbot.sim" else main)(list(argv))
        err = capsys.readouterr().err
        assert code == 0, f"{command.where}: `{command.text}` exited {code}: {err.strip()}"
        missing = [o for o in outputs if not (work / o).is_file() and not (work / o).is_dir()]
        assert not missing, f"{command.where}: `{command.text}` did not write {missing}"
        if argv[0] in {"map", "play"} and "motors.csv" not in argv:
            motors = next((work / o for o in outputs if o.endswith(".csv")), None)
            if motors is not None:
                from singingbot.tracks import read_motor_csv

                values = read_motor_csv(motors, quiet=True).values
                assert values.shape[0] > 60 and np.all((values >= 0) & (values <= 1))


# --- --help ---------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("top", [build_parser, build_sim_parser], ids=["singingbot", "singingbot.sim"])
def test_every_commands_help_ends_with_one_or_two_examples(top: object) -> None:
    parsers = list(all_parsers(top()))
    assert len(parsers) >= (20 if top is build_parser else 2)
    for _, parser in parsers:
        text = help_text(parser)
        examples = examples_of(text)
        assert "\nexamples:\n" in text, f"{parser.prog} --help has no examples: section"
        assert 1 <= len(examples) <= 2, f"{parser.prog} --help: {len(examples)} examples"
        assert text.rstrip().endswith(examples[-1]), f"{parser.prog} --help: examples are not at the end"
        assert all(line.startswith(parser.prog) for line in examples), f"{parser.prog}: an example of another command"


def test_top_level_help_lists_the_commands_by_stage() -> None:
    parser = build_parser()
    text = help_text(parser)
    assert text.startswith("usage: singingbot [-h] [--version] COMMAND ...\n")
    listing = text[text.index("commands, by stage") : text.index("\noptions:")]
    stages = re.findall(r"^  (\w+):$", listing, flags=re.M)
    assert stages == ["sources", "mapping", "robot", "evaluation", "experiments"]
    listed = re.findall(r"^    ([\w-]+) ", listing, flags=re.M)
    registered = list(next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction)).choices)
    assert sorted(listed) == sorted(registered) and len(listed) == len(set(listed))
    where = {name: stage for stage, names in STAGES for name in names}
    assert where["drive"] == "sources" and where["map"] == "mapping" and where["perform"] == "robot"
    assert where["eval"] == "evaluation" and where["study"] == "experiments"
    # each command sits under its stage's heading
    for stage, names in STAGES:
        block = listing.split(f"  {stage}:\n", 1)[1].split(":\n", 1)[0]
        assert all(re.search(rf"^    {re.escape(n)} ", block, flags=re.M) for n in names), stage


def test_a_command_without_a_stage_is_listed_under_other() -> None:
    parser = argparse.ArgumentParser(prog="singingbot")
    sub = parser.add_subparsers(dest="command")
    sub.add_parser("map", help="track -> motors")
    sub.add_parser("sparkle", help="new and unsorted")
    assert stage_listing(parser).splitlines() == [
        "commands, by stage (singingbot COMMAND --help for each):",
        "  mapping:",
        "    map      track -> motors",
        "  other:",
        "    sparkle  new and unsorted",
    ]


def test_every_link_and_picture_in_the_docs_points_at_a_file() -> None:
    broken = []
    for path in DOC_FILES:
        text = path.read_text(encoding="utf-8")
        for number, line in enumerate(text.splitlines(), 1):
            for target in re.findall(r"\]\(([^)#\s]+)[^)]*\)|<img src=\"([^\"]+)\"", line):
                target = next(t for t in target if t)
                if not re.match(r"^[a-z]+://", target) and not (path.parent / target).exists():
                    broken.append(f"{path.relative_to(ROOT)}:{number}: {target}")
    assert not broken, "\n".join(broken)
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert all(f"docs/images/{name}.png" in readme for name in ("strip", "motor_trace", "edr_hull"))
