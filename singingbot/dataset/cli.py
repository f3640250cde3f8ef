"""``singingbot dataset``: random motor commands -> settled sim -> rendered face -> blendshapes, as pairs.npz."""

import argparse
import functools
import sys

from singingbot.cli_options import add_output_option, add_seed_option, add_size_option
from singingbot.cli_types import positive_int, settle_hold
from singingbot.io.outputs import check_outputs


def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    p = subparsers.add_parser(
        "dataset", parents=[common], help="collect (motor, blendshape) pairs from the sim for the baselines"
    )
    p.add_argument("--n", type=positive_int, default=10000, help="number of pairs (default 10000)")
    add_output_option(p, help="output .npz (chunks go to <stem>.chunks/)", long="--out")
    p.add_argument(
        "--workers", type=positive_int, default=2, help="worker processes, one sim + extractor each (default 2)"
    )
    add_seed_option(p)
    p.add_argument("--resume", action="store_true", help="keep finished chunks of an interrupted run")
    p.add_argument("--chunk-size", type=positive_int, default=100, help="pairs per chunk file (default 100)")
    p.add_argument(
        "--settle",
        type=settle_hold,
        default="still",
        help="how long each command is held: 'still' (until no skin vertex moves faster than 0.5 mm/s, at most 2 s; "
        "the default) or seconds",
    )
    p.add_argument(
        "--order",
        choices=("chain", "generated"),
        default="generated",
        help="the order each chunk's commands are held in: 'generated' (as drawn; the default) or 'chain' (nearest "
        "neighbour first: shorter slew ramps, ~2%% less physics); rows are stored in that order, command_index maps "
        "them back",
    )
    add_size_option(p)
    p.add_argument("--executor", choices=("process", "ray"), default="process")
    p.add_argument(
        "--ray-address", default=None, help="with --executor ray: a running cluster (ray.init(address=...)), e.g. auto"
    )
    p.add_argument("--fake", action="store_true", help="use the built-in fake sim/extractor (dry run, tests)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from singingbot.dataset.runner import build_dataset, chunk_dir_for

    check_outputs({"-o/--out": args.out, "-o/--out chunks": chunk_dir_for(args.out)}, folders=("-o/--out chunks",))
    if args.fake:
        from singingbot.dataset.fake import FakeRig

        factory = functools.partial(FakeRig)
    else:
        from singingbot.dataset.rig import SimRig

        factory = functools.partial(SimRig, size=args.size)
    data = build_dataset(
        args.n,
        args.out,
        factory,
        workers=args.workers,
        seed=args.seed,
        resume=args.resume,
        chunk_size=args.chunk_size,
        settle_s=args.settle,
        order=args.order,
        executor=args.executor,
        quiet=args.quiet,
        ray_address=args.ray_address,
    )
    if not args.quiet:
        m = data.meta
        print(
            f"wrote {args.out}: {len(data)} pairs, {data.n_detected} with a face, {len(data) - data.n_detected} without; "
            f"{m['chunks_computed']} chunk(s) computed, {m['chunks_resumed']} resumed; wall {m['wall_seconds']:.1f} s; "
            f"held {m.get('held_mean_s', float('nan')):.3f} s per sample on average; peak memory per worker "
            f"{', '.join(f'{mb:.0f}' for mb in m['worker_peak_rss_mb'].values()) or '-'} MB",
            file=sys.stderr,
        )
    return 0
