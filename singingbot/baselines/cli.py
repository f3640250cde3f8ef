"""``singingbot baselines``: train the paper's baselines on paired data, or run one on a blendshape track."""

import argparse
import json
import sys
from pathlib import Path

from singingbot.baselines.registry import BASELINES
from singingbot.cli_options import add_output_option, add_seed_option
from singingbot.cli_types import frame_rate
from singingbot.io.outputs import check_outputs, write_text


def _csv(text: str) -> tuple[str, ...]:
    return tuple(t.strip() for t in text.split(",") if t.strip())


def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    """Add ``baselines train`` and ``baselines map``."""
    p = subparsers.add_parser(
        "baselines", parents=[common], help="train / run the paper's baselines (RT, NNR, Zhu et al.)"
    )
    sub = p.add_subparsers(dest="action", required=True, metavar="ACTION")
    t = sub.add_parser("train", parents=[common], help="fit baselines on a pairs.npz and save them")
    t.add_argument("--pairs", type=Path, required=True, help="paired data from `singingbot dataset`")
    add_output_option(t, long="--out", help="folder for <method>.npz models and report.json")
    t.add_argument(
        "--methods",
        type=_csv,
        default=BASELINES.names(),
        metavar="NAME[,NAME...]",
        help=f"baselines to train (default: all): {BASELINES.help_text()}",
    )
    add_seed_option(t)
    t.set_defaults(func=run_train)
    m = sub.add_parser("map", parents=[common], help="blendshape CSV -> motor CSV with a saved baseline")
    m.add_argument(
        "--model",
        type=Path,
        required=True,
        help=f"a saved baseline (.npz of `baselines train`: {', '.join(BASELINES)})",
    )
    m.add_argument("track", type=Path, help="blendshape CSV (ours or Live Link Face)")
    add_output_option(m, long="--out", help="motor CSV")
    m.add_argument("--no-smooth", action="store_true", help="skip the Gaussian smoothing (ablation)")
    m.add_argument(
        "--timecode-fps", type=frame_rate, default=None, help="Live Link Face timecode rate (default: inferred)"
    )
    m.set_defaults(func=run_map)


def run_train(args: argparse.Namespace) -> int:
    """Fit the ``--methods`` on ``--pairs``; save ``<method>.npz`` and ``report.json`` in ``--out``."""
    from singingbot.baselines.train import check_methods, train_baselines
    from singingbot.dataset.pairs import load_pairs

    check_methods(args.methods)
    check_outputs({"-o/--out": args.out}, inputs={"--pairs": args.pairs}, folders=("-o/--out",))
    check_outputs(
        {f"-o/--out {name}.npz": args.out / f"{name}.npz" for name in args.methods},
        inputs={"--pairs": args.pairs},
    )
    data = load_pairs(args.pairs)
    reports = train_baselines(data, args.out, methods=args.methods, seed=args.seed)
    write_text(args.out / "report.json", json.dumps(reports, indent=1) + "\n")
    if not args.quiet:
        for name, rep in reports.items():
            extra = f", val RMSE {rep['val_rmse']:.4f}" if rep.get("val_rmse") is not None else ""
            print(f"{name}: {rep['n_train']} training pairs{extra} -> {rep['path']}", file=sys.stderr)
    return 0


def run_map(args: argparse.Namespace) -> int:
    """Map a blendshape CSV to a motor CSV with a saved baseline model."""
    from singingbot.baselines.saved_model import load_baseline
    from singingbot.tracks import read_blendshape_csv, write_motor_csv

    check_outputs({"-o/--out": args.out}, inputs={"--model": args.model, "TRACK": args.track})
    model = load_baseline(args.model)
    track = read_blendshape_csv(args.track, timecode_fps=args.timecode_fps, quiet=args.quiet)
    write_motor_csv(model.map(track, smooth=not args.no_smooth), args.out)
    return 0
