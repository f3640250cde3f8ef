"""``singingbot calibrate`` (anchor search) and ``singingbot latency`` (step-response lag), on the sim."""

import argparse
import sys
from pathlib import Path

from singingbot.cli_options import add_fps_option, add_output_option, add_size_option
from singingbot.cli_types import positive_int, settle_seconds
from singingbot.io.outputs import check_output, check_outputs
from singingbot.mapping.config import mapping_path


def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    p = subparsers.add_parser(
        "calibrate",
        parents=[common],
        help="search each mapping anchor's pose so the perceived robot face reads as its blendshape",
        description="Closed-loop calibration of BS2Action anchors on the simulated head (MuJoCo + MediaPipe).",
    )
    p.add_argument(
        "--config", type=Path, default=None, help="mapping to start from (default: the bundled bs2action.yaml)"
    )
    add_output_option(p, help="calibrated mapping YAML to write")
    p.add_argument("--work-dir", type=Path, default=None, help="resumable state, images, report (default: OUTPUT.d/)")
    p.add_argument("--budget", type=positive_int, default=30, help="face readings per anchor (default 30)")
    p.add_argument("--only", default=None, help="comma-separated mapping functions to calibrate (default: all)")
    add_size_option(p)
    p.add_argument("--settle", type=settle_seconds, default=0.4, help="seconds of physics per pose (default 0.4)")
    p.set_defaults(func=run_calibrate)

    q = subparsers.add_parser(
        "latency",
        parents=[common],
        help="measure command -> perceived-face lag per channel group from step responses in the sim",
    )
    q.add_argument("--config", type=Path, default=None, help="mapping whose anchors give the step poses")
    q.add_argument("--write", type=Path, default=None, help="store the lags as latency_s in this robot config")
    add_size_option(q)
    add_fps_option(q, help=None)
    q.set_defaults(func=run_latency)


def run_calibrate(args: argparse.Namespace) -> int:
    from singingbot.calibration.anchor_calibration import calibrate, summarize_anchor_errors, write_report
    from singingbot.calibration.perception import SimPerception
    from singingbot.mapping.config import load_mapping_config
    from singingbot.mapping.writer import write_mapping_config
    from singingbot.robots import SimHeadConfig, make_robot
    from singingbot.sources.face_extractor import FaceExtractor

    work = args.work_dir or args.output.with_suffix(".d")
    check_outputs(
        {"-o/--output": args.output, "--work-dir": work},
        inputs={"--config": mapping_path(args.config)},
        folders=("--work-dir",),
    )
    config = load_mapping_config(args.config)
    check_output(args.output, inputs={"--config": config.path, "robot config (named by --config)": config.robot.path})
    only = [s.strip() for s in args.only.split(",")] if args.only else None
    sim = make_robot("sim", SimHeadConfig(size=args.size, realtime=False))
    sim.connect()
    try:
        with FaceExtractor() as extractor:
            calibrated, results = calibrate(
                config,
                SimPerception(sim, extractor, args.settle, rest_command=config.rest),
                work,
                budget=args.budget,
                functions=only,
                quiet=args.quiet,
                settings={"size": args.size, "settle": args.settle},
            )
    finally:
        sim.disconnect()
    write_mapping_config(calibrated, args.output, f"calibrated from {config.path.name} on the MuJoCo head")
    write_report(results, work / "report.md", calibrated)
    s = summarize_anchor_errors(results)
    if not args.quiet:
        print(
            f"calibrated {s['anchors']} anchors: mean |achieved - target| {s['mae_before']:.3f} -> {s['mae_after']:.3f}; "
            f"wrote {args.output} and {work / 'report.md'}",
            file=sys.stderr,
        )
    return 0


def run_latency(args: argparse.Namespace) -> int:
    from singingbot.calibration.latency import PROBES, step_response, write_latency
    from singingbot.calibration.perception import ExtractorClock
    from singingbot.mapping.config import load_mapping_config
    from singingbot.motor_layout import load_motor_layout
    from singingbot.robots import SimHeadConfig, make_robot
    from singingbot.sources.face_extractor import FaceExtractor

    if args.write is not None:
        check_output(args.write, option="--write")
        load_motor_layout(args.write)  # the file the lags go into must be a robot config: say so before the work
    config = load_mapping_config(args.config)
    sim = make_robot("sim", SimHeadConfig(size=args.size, fps=args.fps, realtime=False))
    sim.connect()
    lags = {}
    try:
        with FaceExtractor() as extractor:
            clock = ExtractorClock(extractor, step_ms=max(1, int(round(1000 / args.fps))))
            for group in PROBES:
                response = step_response(sim, clock, config, group)
                lags[group] = round(max(0.0, response.lag_s), 4)
                print(f"{group:6s} lag {response.lag_frames:5.2f} frames = {response.lag_s * 1000:6.1f} ms")
    finally:
        sim.disconnect()
    if args.write:
        write_latency(args.write, lags)
        print(f"wrote latency_s to {args.write}", file=sys.stderr)
    return 0
