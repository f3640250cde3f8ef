"""``singingbot perform SONG.wav [--track T.csv | --motors M.csv | --video V.mp4] --robot sim|maestro|MODULE:CLASS``."""

import argparse
import sys
from pathlib import Path

from singingbot.cli_options import (
    add_fps_option,
    add_latency_option,
    add_mapping_option,
    add_robot_options,
    add_seed_option,
    add_size_option,
)
from singingbot.robots.factory import robot_help
from singingbot.robots.sim_head import missed_frames_note
from singingbot.sources.selection import add_source_arguments, source_tracks


def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    p = subparsers.add_parser(
        "perform",
        parents=[common],
        help="play a song and move a robot head in time with it (sim, Pololu Maestro or a plug-in)",
        description="Play the song and stream one motor command per frame to the robot, scheduled from the audio "
        "clock. Source as in play: --motors (as is), --track / --video (smoothing + BS2Action) or the audio-only "
        "driver. Every command is clipped to [0, 1] and to the slew limit at the wire; the head ramps in from its "
        "pose, and back to rest at the end, on Ctrl-C/SIGTERM or on any error; a watchdog returns it to rest if "
        "no command goes out for 0.25 s.",
    )
    p.add_argument("song", type=Path, help="the song (wav, flac, mp3, ...)")
    add_source_arguments(p, helps={"motors": "a MotorTrack CSV to perform as is (slew-limited again at the wire)"})
    add_robot_options(p, robots=robot_help())
    p.add_argument("--viewer", action="store_true", help="sim: open MuJoCo's viewer window (needs a display)")
    p.add_argument("--record", type=Path, default=None, help="sim: render what the audience saw to this .mp4")
    p.add_argument("--achieved-out", type=Path, default=None, help="sim: write the achieved MotorTrack CSV here")
    add_size_option(p, help="sim: --record frame size in pixels (default 256)")
    p.add_argument("--audio-out", default="device", help="device (PortAudio, default), none (no sound) or FILE.wav")
    p.add_argument("--audio-device", default=None, help="PortAudio output device index or name")
    p.add_argument("--dry-run", action="store_true", help="print the commands that would be sent; move nothing")
    add_fps_option(p, help="command rate (default 30)")
    add_mapping_option(p)
    add_seed_option(p, help="seed of the audio-only driver and the sim (default 0)")
    add_latency_option(
        p, help="do not send commands earlier by the robot's measured latency (--motors are always sent as is)"
    )
    p.set_defaults(func=run, outputs_together=True)


def _device(text: str | None) -> int | str | None:
    if text is None:
        return None
    return int(text) if text.isdigit() else text


def _announce(args: argparse.Namespace, motors: object) -> None:
    print(
        f"perform: {args.song.name} started on {args.robot} ({motors.n_frames} frames at {motors.fps:g} fps; Ctrl-C "
        "returns the head to rest)",
        file=sys.stderr,
        flush=True,
    )


def run(args: argparse.Namespace) -> int:
    from singingbot.io.audio import audio_info
    from singingbot.io.outputs import check_outputs
    from singingbot.perform.run import perform
    from singingbot.robots import make_config, make_robot
    from singingbot.sim.song_fit import fit_to_song

    wav_out = Path(args.audio_out) if args.audio_out not in ("device", "none") else None
    check_outputs(
        {"--record": args.record, "--achieved-out": args.achieved_out, "--audio-out": wav_out},
        inputs={"SONG": args.song, "--motors": args.motors, "--track": args.track, "--video": args.video},
        suffixes={"--record": ".mp4"},
    )
    song_seconds = audio_info(args.song).duration  # a missing or broken song fails before the driver runs
    config = make_config(
        args.robot,
        layout_file=args.robot_config,
        fps=args.fps,
        port=args.port,
        baud=args.baud,
        size=args.size,
        seed=args.seed,
        realtime=True,
        viewer=args.viewer,
        record=args.record,
        record_audio=args.song,
        achieved_out=args.achieved_out,
    )
    robot = make_robot(args.robot, config)
    motors, _ = source_tracks(args)
    if abs(motors.fps - args.fps) > 1e-9:
        motors = motors.resampled(args.fps)
    motors, _ = fit_to_song(motors, song_seconds)  # a shorter track eases to rest and holds it to the song's end
    result = perform(
        args.song,
        motors,
        robot,
        audio_out=args.audio_out,
        audio_device=_device(args.audio_device),
        dry_run=args.dry_run,
        on_start=None if args.quiet else lambda: _announce(args, motors),
    )
    if not args.quiet:
        print(f"perform ({args.robot}): {result.format()}", file=sys.stderr)
        missed = missed_frames_note(robot, "perform")
        if missed:
            print(missed, file=sys.stderr)
    return 0
