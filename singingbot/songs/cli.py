"""``singingbot songs``: build the benchmark song corpus offline."""

import argparse
import sys

from singingbot.cli_options import add_output_option, add_seed_option
from singingbot.cli_types import positive_int
from singingbot.io.outputs import check_outputs
from singingbot.songs.lyrics import LYRICS
from singingbot.songs.styles import BENCHMARK_STYLES


def _csv(text: str) -> tuple[str, ...]:
    return tuple(t.strip() for t in text.split(",") if t.strip())


def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    p = subparsers.add_parser(
        "songs", parents=[common], help="generate a sung clip corpus (Festival / espeak-ng + WORLD) with a manifest"
    )
    p.add_argument("--n", type=positive_int, default=40, help="number of clips (default 40)")
    add_output_option(p, help="output folder (WAVs + manifest.json/.csv)", long="--out")
    add_seed_option(p)
    p.add_argument("--languages", type=_csv, default=tuple(LYRICS), help=f"comma list (default {','.join(LYRICS)})")
    p.add_argument(
        "--styles", type=_csv, default=BENCHMARK_STYLES, help="comma list (default tender,joyful,sad,powerful)"
    )
    p.add_argument("--sample-rate", type=int, default=16000)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from singingbot.songs.corpus import build_corpus

    check_outputs({"-o/--out": args.out}, folders=("-o/--out",))
    rows = build_corpus(
        args.n,
        args.out,
        seed=args.seed,
        languages=args.languages,
        styles=args.styles,
        sample_rate=args.sample_rate,
        quiet=args.quiet,
    )
    if not args.quiet:
        total = sum(r["duration"] for r in rows)
        langs = sorted({r["language"] for r in rows})
        styles = sorted({r["style"] for r in rows})
        print(
            f"wrote {len(rows)} clips ({total:.1f} s) to {args.out}: languages {','.join(langs)}; styles "
            f"{','.join(styles)}; manifest.json/.csv",
            file=sys.stderr,
        )
    return 0
