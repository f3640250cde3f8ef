"""``singingbot study make | serve | report``: the paper's user study (Table II) as a tool."""

import argparse
from pathlib import Path

from singingbot.cli_options import add_output_option, add_seed_option
from singingbot.cli_types import bounded, positive_int

CLIP_SECONDS = bounded(float, 0.5, 600, "seconds")
TCP_PORT = bounded(int, 0, 65535, "a TCP port")


def _methods(text: str) -> tuple[str, ...]:
    names = tuple(m.strip() for m in text.split(",") if m.strip())
    if not names:
        raise argparse.ArgumentTypeError("expected comma-separated method folder names, e.g. rt,nnr,zhu,ours")
    return names


def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    """Add ``study`` with its ``make``, ``serve`` and ``report`` subcommands."""
    p = subparsers.add_parser(
        "study",
        help="user study (paper Table II): clip kit, web survey with SQLite, report",
        description="The paper's user study as a tool: cut anonymous clips, run the web survey, report Table II.",
    )
    sub = p.add_subparsers(dest="study_command", required=True, metavar="STEP")

    m = sub.add_parser("make", parents=[common], help="cut anonymous clips with audio and write the manifest")
    m.add_argument("runs", type=Path, metavar="RUNS_DIR", help="folder of <method>/<song>.mp4 (table1.py's runs/)")
    add_output_option(m, help="study folder to create")
    m.add_argument("--questions", type=positive_int, default=16, help="questions (multiple of the methods; 16)")
    m.add_argument("--clip-s", type=CLIP_SECONDS, default=7.0, help="clip length in seconds (default 7)")
    add_seed_option(m, help="seeds songs, excerpts and question order (default 0)")
    m.add_argument("--methods", type=_methods, default=None, help="method folders (default rt,nnr,zhu,ours or all)")
    m.add_argument("--reference", type=Path, default=None, help="folder of <song>.mp4 shown left of each clip")
    m.set_defaults(func=run_make)

    s = sub.add_parser("serve", parents=[common], help="serve the survey (loopback by default)")
    s.add_argument("study", type=Path, help="study folder made by `study make`")
    s.add_argument("--db", type=Path, required=True, help="responses SQLite file (created if absent)")
    s.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    s.add_argument("--port", type=TCP_PORT, default=8000, help="TCP port (default 8000)")
    s.set_defaults(func=run_serve)

    r = sub.add_parser("report", parents=[common], help="Table II, Friedman + Wilcoxon/Holm, plot")
    src = r.add_mutually_exclusive_group(required=True)
    src.add_argument("--db", type=Path, help="responses SQLite file")
    src.add_argument("--from-csv", type=Path, help="responses CSV (the --export-csv format)")
    r.add_argument("--export-csv", type=Path, help="write one row per rating here")
    r.add_argument("--json", type=Path, help="write Table II and the tests as JSON here")
    r.add_argument("--plot", type=Path, help="write the box/violin plot (PNG) here")
    r.set_defaults(func=run_report)


def run_make(args: argparse.Namespace) -> int:
    from singingbot.study.kit import make_study

    manifest = make_study(
        args.runs,
        args.output,
        questions=args.questions,
        clip_s=args.clip_s,
        seed=args.seed,
        methods=args.methods,
        reference=args.reference,
        quiet=args.quiet,
    )
    if not args.quiet:
        songs = len({q.song for q in manifest.questions})
        print(
            f"wrote {len(manifest.questions)} clips of {manifest.clip_s:g} s ({len(manifest.methods)} methods x "
            f"{len(manifest.questions) // len(manifest.methods)} excerpts from {songs} songs) to "
            f"{manifest.media}; manifest {manifest.folder / 'manifest.json'} (keep it off the web)"
        )
    return 0


def run_serve(args: argparse.Namespace) -> int:
    from singingbot.study.server import serve_study

    serve_study(args.study, args.db, host=args.host, port=args.port, quiet=args.quiet)
    return 0


def run_report(args: argparse.Namespace) -> int:
    from singingbot.io.json_file import write_json
    from singingbot.io.outputs import check_outputs
    from singingbot.study.ratings import load_ratings, write_ratings_csv
    from singingbot.study.report import markdown_report, report_json
    from singingbot.study.stats import criterion_tests, table2

    check_outputs(
        {"--export-csv": args.export_csv, "--json": args.json, "--plot": args.plot},
        inputs={"--db": args.db, "--from-csv": args.from_csv},
    )
    ratings = load_ratings(db=args.db, csv_path=args.from_csv)
    table, tests = table2(ratings), criterion_tests(ratings)
    if args.export_csv is not None:
        write_ratings_csv(ratings, args.export_csv)
    if args.json is not None:
        write_json(report_json(table, tests), args.json, indent=2)
    if args.plot is not None:
        from singingbot.study.plot import plot_table2

        plot_table2(ratings, args.plot)
    print(markdown_report(ratings, table, tests), end="")
    return 0
