"""``python -m singingbot.sim play SONG.wav [--video V | --track T.csv | --motors M.csv] -o robot.mp4``.

Also registered as ``singingbot play``. With only a song, the audio-only driver makes the face track.
"""

import argparse
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from singingbot.cli_options import (
    add_fps_option,
    add_latency_option,
    add_mapping_option,
    add_output_option,
    add_seed_option,
    add_size_option,
)
from singingbot.errors import ConfigError
from singingbot.io.outputs import check_outputs
from singingbot.mapping.config import mapping_path
from singingbot.sources.selection import add_source_arguments, source_tracks
from singingbot.tracks import BlendshapeTrack, MotorTrack, write_motor_csv

if TYPE_CHECKING:
    from singingbot.avatar3d.side_by_side import AvatarCompanion
    from singingbot.sim.playback import PlayResult


def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    p = subparsers.add_parser(
        "play",
        parents=[common],
        help="drive the simulated robot head from a song and write robot.mp4",
        description="Drive the MuJoCo Hobbs head and render an H.264 mp4 with the song as its audio track. "
        "The face track comes from --motors (played as is), --track (BlendshapeTrack CSV, retargeted), "
        "--video (face video, extracted and retargeted) or, with none of them, the audio-only driver.",
    )
    p.add_argument("song", type=Path, help="the song (wav, flac, mp3, ...)")
    add_source_arguments(p, helps={"motors": "a MotorTrack CSV to play directly"})
    add_output_option(p, help="robot video to write (.mp4)")
    p.add_argument("--motors-out", type=Path, help="write the commanded MotorTrack CSV here")
    p.add_argument("--achieved-out", type=Path, help="write the achieved MotorTrack CSV here and print a report")
    p.add_argument("--rrd", type=Path, help="write a rerun recording here")
    p.add_argument("--spawn", action="store_true", help="also open the rerun viewer (needs a display)")
    add_size_option(p, help="frame size in pixels (default 256)")
    add_fps_option(p)
    add_mapping_option(p)
    add_seed_option(p, help="seed of the audio-only driver and the sim (default 0)")
    p.add_argument(
        "--side-by-side",
        action="store_true",
        help="put the 3D ICT avatar singing the same face track left of the robot (needs the ICT face model)",
    )
    p.add_argument("--face-model", type=Path, default=None, help="ICT face model for --side-by-side (npz or folder)")
    p.add_argument("--identity", type=int, default=0, help="ICT avatar identity for --side-by-side (default 0)")
    add_latency_option(
        p, help="do not send commands earlier by the robot's measured latency (--motors are always played as is)"
    )
    p.set_defaults(func=run, outputs_together=True)


def run(args: argparse.Namespace) -> int:
    check_outputs(
        {
            "-o/--output": args.output,
            "--motors-out": args.motors_out,
            "--achieved-out": args.achieved_out,
            "--rrd": args.rrd,
        },
        inputs={
            "SONG": args.song,
            "--video": args.video,
            "--track": args.track,
            "--motors": args.motors,
            "--mapping": mapping_path(args.mapping),
            "--face-model": args.face_model,
        },
        suffixes={"-o/--output": ".mp4", "--rrd": ".rrd"},
    )
    face = None
    if args.side_by_side:
        from singingbot.avatar3d.face_model import load_face_model
        from singingbot.avatar3d.identity import identity_coefficients

        if args.motors is not None:
            raise ConfigError("--side-by-side needs a face track (--track, --video or the song's driver), not --motors")
        identity_coefficients(args.identity, 1)
        face = load_face_model(args.face_model)
    motors, track = source_tracks(args)
    companion = None
    if face is not None:
        from singingbot.avatar3d.side_by_side import AvatarCompanion

        companion = AvatarCompanion(track, face, args.size, args.identity)
    try:
        result = _play_to_files(args, motors, track, companion)
    finally:
        if companion is not None:
            companion.close()
    if not args.quiet:
        avatar = f", avatar busy {result.seconds['avatar']:.1f} s" if companion is not None else ""
        print(
            f"played {result.n_frames} frames ({result.achieved.duration:.2f} s at {result.achieved.fps:g} fps, "
            f"{args.size} px{', side by side' if companion is not None else ''}) in {result.seconds['total']:.1f} s "
            f"({result.realtime_factor:.2f}x real time{avatar}) -> {args.output}",
            file=sys.stderr,
        )
        if args.achieved_out is not None:
            print(result.report.format(), file=sys.stderr)
    return 0


def _play_to_files(
    args: argparse.Namespace, motors: MotorTrack, track: BlendshapeTrack | None, companion: "AvatarCompanion | None"
) -> "PlayResult":
    """Build the sim, the writer and the recorder from ``args``, play, then write the CSVs."""
    from singingbot.sim.playback import play
    from singingbot.sim.song_video import fitted_to_song, open_trace, open_video, sim_robot

    t_start = time.perf_counter()
    motors = fitted_to_song(args.song, motors, fps=args.fps, quiet=args.quiet)
    with open_trace(args.rrd, spawn=args.spawn) as recorder:
        with sim_robot(size=args.size, fps=motors.fps, seed=args.seed, layout=motors.layout) as robot:
            video = open_video(
                args.output, song=args.song, fps=motors.fps, size=args.size, side_by_side=bool(companion)
            )
            with video as writer:
                result = play(robot, motors, writer, recorder=recorder, companion=companion, quiet=args.quiet)
        if recorder is not None:
            if track is not None:
                recorder.log_blendshapes(track)
            recorder.log_audio(args.song, motors.fps)
    if args.motors_out is not None:
        write_motor_csv(motors, args.motors_out)
    if args.achieved_out is not None:
        write_motor_csv(result.achieved, args.achieved_out)
    result.seconds["total"] = time.perf_counter() - t_start
    return result
