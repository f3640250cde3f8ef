"""``singingbot eval ROBOT.mp4 --audio SONG.wav``: every registered metric of a robot video, and ``eval-plot``.

The metric flags (``--syncnet-weights``, ``--emotion-backend``, ``--plot``...) are the options the metric plug-ins
declare (:class:`~singingbot.metrics.metric.MetricOption`); this file names none of them.
"""

import argparse
import json
from pathlib import Path

from singingbot.cli_options import add_output_option
from singingbot.errors import ConfigError
from singingbot.io.outputs import check_outputs, write_text
from singingbot.metrics.edr_plot import FIGURE_SUFFIXES
from singingbot.metrics.metric import MetricOption
from singingbot.metrics.registry import METRICS, metric_name, metric_options
from singingbot.registry import UnknownPluginError


def _metric_list(text: str) -> tuple[str, ...]:
    """``--metrics lse,edr`` -> registered names (an earlier name such as ``sync`` maps to today's)."""
    names = [t.strip() for t in text.split(",") if t.strip()]
    if not names:
        raise argparse.ArgumentTypeError("expected a comma list of metric names")
    try:
        return tuple(dict.fromkeys(metric_name(n) for n in names))
    except UnknownPluginError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_metric_options(parser: argparse.ArgumentParser, options: tuple[MetricOption, ...]) -> None:
    """Add each declared metric option as a flag (``--syncnet-weights``) whose value lands in ``args.<name>``."""
    for option in options:
        kwargs: dict = {"type": option.type, "dest": option.name, "help": option.help_text(), "default": None}
        if option.choices is not None:
            kwargs["choices"] = tuple(option.choices())
        parser.add_argument(option.flag, **kwargs)


def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    """Add the ``eval`` and ``eval-plot`` subcommands."""
    p = subparsers.add_parser(
        "eval",
        parents=[common],
        help="score a robot video: LSE-D/LSE-C, weight-free sync, EDR, retargeting fidelity",
        description="Score a robot video against its song: LSE-D/LSE-C (SyncNet, user-supplied weights), a "
        "weight-free lip-sync score, Emotion Dynamic Range and, with --track, closed-loop retargeting fidelity.",
    )
    p.add_argument("video", type=Path, help="robot performance video (mp4)")
    p.add_argument("--audio", type=Path, required=True, help="the song (vocal) the video performs")
    p.add_argument("--track", type=Path, help="driving blendshape CSV (enables closed-loop fidelity)")
    p.add_argument("--json", type=Path, help="write the results as JSON here")
    p.add_argument(
        "--metrics",
        type=_metric_list,
        default=None,
        metavar="NAME[,NAME...]",
        help=f"metrics to compute (default: all): {METRICS.help_text()}",
    )
    add_metric_options(p, metric_options())
    p.set_defaults(func=run, outputs_together=True)

    c = subparsers.add_parser(
        "eval-plot",
        parents=[common],
        help="plot several eval JSON files' valence-arousal points and EDR hulls in one PNG (paper Fig. 3)",
    )
    c.add_argument("json_files", type=Path, nargs="+", help="outputs of singingbot eval --json")
    add_output_option(c, help="PNG to write")
    c.add_argument("--labels", nargs="+", help="one name per JSON file (default: file names)")
    c.set_defaults(func=run_compare)


def _check_suffix(path: Path | None, option: str, suffixes: tuple[str, ...]) -> None:
    if path is not None and suffixes and path.suffix.lower() not in suffixes:
        raise ConfigError(f"{path}: {option}: expected a {'/'.join(suffixes)} file name")


def _check_files(args: argparse.Namespace, options: tuple[MetricOption, ...]) -> None:
    """Refuse a bad output name, or an output over an input, before any work."""
    outputs = {"--json": args.json}
    inputs = {"VIDEO": args.video, "--audio": args.audio, "--track": args.track}
    for option in options:
        value = getattr(args, option.name)
        if option.file == "output":
            _check_suffix(value, option.flag, option.suffixes)
            outputs[option.flag] = value
        elif option.file == "input":
            inputs[option.flag] = value
    check_outputs(outputs, inputs=inputs)


def run(args: argparse.Namespace) -> int:
    """Evaluate, print the table, write JSON/PNG if asked."""
    options = metric_options()
    _check_files(args, options)
    from singingbot.metrics.eval_report import format_report
    from singingbot.metrics.evaluator import evaluate

    res = evaluate(
        args.video,
        args.audio,
        track=args.track,
        metrics=args.metrics,
        quiet=args.quiet,
        **{option.name: getattr(args, option.name) for option in options},
    )
    if args.json is not None:
        write_text(args.json, json.dumps(res.to_dict(), indent=2) + "\n")
    print(format_report(res))
    return 0


def run_compare(args: argparse.Namespace) -> int:
    """Write the comparison PNG and print each method's EDR."""
    from singingbot.metrics.compare_plot import compare_plot

    _check_suffix(args.output, "-o/--output", FIGURE_SUFFIXES)
    check_outputs({"-o/--output": args.output}, inputs={f"JSON {p}": p for p in args.json_files})
    for label, edr in compare_plot(args.json_files, args.output, labels=args.labels).items():
        print(f"{label}\tEDR {edr:.4f}")
    print(f"wrote {args.output}")
    return 0
