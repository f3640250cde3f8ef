"""``singingbot mirror (--camera N | --stream VIDEO) --robot sim|MODULE:CLASS [--record OUT.mp4] ...``."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any

import numpy as np

from singingbot.cli_options import add_mapping_option, add_robot_options, add_seed_option, add_size_option
from singingbot.errors import ConfigError
from singingbot.io.outputs import check_outputs
from singingbot.robot_interface.robot import Robot
from singingbot.robots.factory import robot_help
from singingbot.robots.sim_head import missed_frames_note

MIRROR_PRIORITY = 5
"""SCHED_FIFO priority of ``--realtime-priority``: below perform's sender (10), which only wakes to send."""
MIRROR_PHYSICS_NICE = 0
"""Nice value of the ``--robot sim`` physics process in a mirror run: level with the pipeline, not ahead of it
(see :class:`~singingbot.sim.head_config.SimHeadConfig`); the sim stands in for the head's own controller."""


def _camera(text: str) -> int | str:
    """A camera index (0, 1, ...) or a device path / URL for OpenCV."""
    try:
        value = int(text)
    except ValueError:
        return text
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected a camera index >= 0 or a device path, got {value}")
    return value


def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    p = subparsers.add_parser(
        "mirror",
        parents=[common],
        help="a face in front of a camera (or a video fed in real time) drives the head live",
        description="Live mirroring: frames -> MediaPipe -> causal smoothing -> BS2Action -> safety layer -> "
        "robot, one command per frame. Frames the pipeline cannot keep up with are dropped (newest wins). "
        "A lost face is held 0.25 s, then eased to rest over 0.5 s. Prints frames dropped and the latency "
        "from frame arrival to command sent (p50/p99/max) at the end.",
    )
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--camera", type=_camera, metavar="N", help="camera index (or device path) for OpenCV")
    src.add_argument("--stream", type=Path, metavar="VIDEO", help="a video file fed at its own frame rate in real time")
    add_robot_options(p, robots=robot_help())
    p.add_argument(
        "--record", type=Path, metavar="OUT.mp4", help="sim: render what the audience sees, with the stream's audio"
    )
    add_mapping_option(p)
    p.add_argument("--viewer", action="store_true", help="sim: open MuJoCo's viewer window (needs a display)")
    p.add_argument(
        "--rrd", type=Path, metavar="TRACE.rrd", help="rerun recording: frames, blendshapes, commands, latency"
    )
    p.add_argument(
        "--audio-out",
        default="device",
        help="the stream's audio: device (PortAudio, default), none (software clock) or FILE.wav",
    )
    p.add_argument("--audio-device", default=None, help="PortAudio output device index or name")
    p.add_argument(
        "--lockstep",
        action="store_true",
        help="--stream only: process every frame, on a clock that follows the frames instead of real time "
        "(nothing dropped, deterministic, no audio played; for tests and machines too slow for real time)",
    )
    p.add_argument(
        "--realtime-priority",
        action="store_true",
        help="run the pipeline (MediaPipe included) under SCHED_FIFO where permitted: fewer drops and lower "
        "latency on a loaded machine, at the expense of everything else on it",
    )
    add_size_option(p, help="sim: --record frame size in pixels (default 256)")
    add_seed_option(p, help="sim seed (default 0)")
    p.set_defaults(func=run, outputs_together=True)


def _device(text: str | None) -> int | str | None:
    if text is None:
        return None
    return int(text) if text.isdigit() else text


def _robot(args: argparse.Namespace, fps: float, audio: Path | None) -> Robot:
    from singingbot.robots import make_config, make_robot

    if args.robot != "sim" and (args.record is not None or args.viewer):
        option = "--record" if args.record is not None else "--viewer"
        raise ConfigError(f"{option}: needs --robot sim (only the simulated head renders)")
    if args.viewer and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise ConfigError("--viewer: needs a display (DISPLAY/WAYLAND_DISPLAY unset); run under Xvfb or drop it")
    config = make_config(
        args.robot,
        layout_file=args.robot_config,
        fps=fps,
        port=args.port,
        baud=args.baud,
        size=args.size,
        seed=args.seed,
        realtime=not args.lockstep,
        viewer=args.viewer,
        record=args.record,
        record_audio=audio,
        physics_nice=MIRROR_PHYSICS_NICE,
        physics_realtime_priority=None,
    )
    if args.robot == "sim" and args.lockstep:
        if args.viewer:
            raise ConfigError("--viewer: not with --lockstep (the lockstep head is not in real time)")
        from singingbot.mirror.recording_sim import RecordingSim

        return RecordingSim(config)
    return make_robot(args.robot, config)


def run(args: argparse.Namespace) -> int:
    from singingbot.mapping import load_mapping
    from singingbot.sources.live.camera import CameraSource
    from singingbot.sources.live.stream import StreamSource

    _check_options(args)
    mapper = load_mapping(args.mapping)
    source: StreamSource | CameraSource
    if args.stream is not None:
        source = StreamSource(args.stream, lockstep=args.lockstep)
    else:
        source = CameraSource(args.camera)
    with source:
        audio = args.stream if isinstance(source, StreamSource) and source.has_audio else None
        if audio is None and args.audio_out not in ("device", "none"):
            raise ConfigError(f"--audio-out {args.audio_out}: the source has no audio track to play")
        clock = _audio_clock(args, audio, source.duration) if audio is not None and not args.lockstep else None
        robot = _robot(args, source.fps, audio)
        total = int(round(source.duration * source.fps)) if isinstance(source, StreamSource) else None
        result = _mirror_traced(args, source, robot, mapper, clock, total)
    if not args.quiet:
        print(f"mirror ({args.robot}): {result.format()}", file=sys.stderr)
        missed = missed_frames_note(robot, "mirror")
        if missed:
            print(missed, file=sys.stderr)
        if args.record is not None:
            print(f"mirror: recorded {args.record}", file=sys.stderr)
    return 0


def _check_options(args: argparse.Namespace) -> None:
    """Every output and option combination, before a source or the robot is opened."""
    wav_out = Path(args.audio_out) if args.audio_out not in ("device", "none") else None
    check_outputs(
        {"--record": args.record, "--rrd": args.rrd, "--audio-out": wav_out},
        inputs={"--stream": args.stream, "--mapping": args.mapping, "--robot-config": args.robot_config},
        suffixes={"--record": ".mp4", "--rrd": ".rrd", "--audio-out": ".wav"},
    )
    if args.lockstep and args.stream is None:
        raise ConfigError("--lockstep: only with --stream (a camera cannot wait)")
    if args.lockstep and args.audio_out not in ("device", "none"):
        raise ConfigError("--audio-out: not with --lockstep (a lockstep run plays no audio; --record still has it)")


def _audio_clock(args: argparse.Namespace, audio: Path, duration: float) -> Any:
    """The clock of the stream's audio: played on ``--audio-out``, or silent samples of its length (``none``)."""
    from singingbot.io.audio import audio_info, load_audio
    from singingbot.perform.clocks import make_clock

    if args.audio_out == "none":  # the audio is not played: only its length is needed, not its samples
        sr = 16000
        samples = np.zeros(int(round(duration * sr)), dtype=np.float32)
    else:
        sr = audio_info(audio).sample_rate
        samples = load_audio(audio, sample_rate=sr)
    return make_clock(args.audio_out, samples, sr, device=_device(args.audio_device))


def _mirror_traced(
    args: argparse.Namespace, source: Any, robot: Robot, mapper: Any, clock: Any, total: int | None
) -> Any:
    """Run the mirror with a progress bar and, with ``--rrd``, the rerun trace (kept only if the run completed)."""
    from tqdm import tqdm

    from singingbot.mirror.runtime import run_mirror

    trace = None
    if args.rrd is not None:
        from singingbot.mirror.trace import MirrorTrace

        trace = MirrorTrace(args.rrd)
    quiet = args.quiet or os.environ.get("SINGINGBOT_QUIET") == "1"
    bar = tqdm(total=total, desc="mirror", disable=quiet, unit="frame", leave=False, dynamic_ncols=True)

    def on_frame(index: int, t: float, rgb: np.ndarray) -> None:
        if trace is not None:
            trace.log_frame(index, t, rgb)
        bar.update(index + 1 - bar.n)

    ok = False
    try:
        priority = MIRROR_PRIORITY if args.realtime_priority else None
        result = run_mirror(source, robot, mapper, clock=clock, on_frame=on_frame, realtime_priority=priority)
        ok = True
    finally:
        bar.close()
        if trace is not None:
            if ok:
                trace.log_run(result.log)
            trace.close(keep=ok)
    return result
