"""``singingbot map TRACK.csv -o MOTORS.csv``: smoothing + BS2Action on a blendshape track file."""

import argparse
import sys
from pathlib import Path

from singingbot.cli_options import add_fps_option, add_latency_option, add_output_option
from singingbot.cli_types import frame_rate
from singingbot.io.outputs import check_outputs
from singingbot.mapping.bs2action import load_mapping, retarget
from singingbot.mapping.config import mapping_path
from singingbot.tracks import read_blendshape_csv, write_motor_csv


def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    p = subparsers.add_parser(
        "map",
        parents=[common],
        help="blendshape track CSV -> motor track CSV (BS2Action)",
        description="Smooth a BlendshapeTrack (ours or Live Link Face CSV) and map it to Hobbs motor commands.",
    )
    p.add_argument("track", type=Path, help="BlendshapeTrack CSV or Live Link Face CSV")
    add_output_option(p, help="MotorTrack CSV to write")
    p.add_argument("--config", type=Path, default=None, help="mapping YAML (default: the bundled bs2action.yaml)")
    p.add_argument("--no-smooth", action="store_true", help="skip the Gaussian smoothing")
    add_fps_option(p, help="resample the track to this frame rate first", default=None)
    p.add_argument(
        "--timecode-fps", type=frame_rate, default=None, help="Live Link Face timecode rate (default: inferred)"
    )
    add_latency_option(p, help="do not send commands earlier by the robot config's measured latency_s")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    check_outputs({"-o/--output": args.output}, inputs={"TRACK": args.track, "--config": mapping_path(args.config)})
    mapper = load_mapping(args.config)
    track = read_blendshape_csv(args.track, timecode_fps=args.timecode_fps, quiet=args.quiet)
    if args.fps:
        track = track.resampled(args.fps)
    motors = retarget(
        track, config=mapper, smooth=not args.no_smooth, compensate_latency=not args.no_latency_compensation
    )
    write_motor_csv(motors, args.output)
    if not args.quiet:
        print(
            f"mapped {motors.n_frames} frames ({motors.duration:.2f} s at {motors.fps:g} fps) -> {args.output}",
            file=sys.stderr,
        )
    return 0
