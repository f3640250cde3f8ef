"""``singingbot mirror (--camera N | --stream VIDEO) --robot sim|MODULE:CLASS [--record OUT.mp4] ...``."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from singingbot.errors import ConfigError


def _camera(text: str) -> int | str:
    """A camera index (0, 1, ...) or a device path / URL for OpenCV."""
    try:
        value = int(text)
    except ValueError:
        return text
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected a camera index >= 0 or a device path, got {value}")
    return value


def _size(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an even number of pixels, got {text!r}") from None
    if value < 16 or value > 1024 or value % 2:
        raise argparse.ArgumentTypeError(f"expected an even number of pixels in [16, 1024], got {value}")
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
    p.add_argument("--robot", default="sim", help="sim (default) or MODULE:CLASS")
    p.add_argument(
        "--record", type=Path, metavar="OUT.mp4", help="render what the audience sees (sim), with the stream's audio"
    )
    p.add_argument("--mapping", type=Path, default=None, help="BS2Action YAML (default configs/bs2action.yaml)")
    p.add_argument(
        "--viewer", action="store_true", help="open MuJoCo's viewer window on the simulated head (needs a display)"
    )
    p.add_argument(
        "--rrd", type=Path, metavar="TRACE.rrd", help="rerun recording: frames, blendshapes, commands, latency"
    )
    p.add_argument(
        "--audio-out",
        default="none",
        metavar="none|FILE.wav",
        help="the stream's audio: none (default; software clock) or a WAV file of the samples played",
    )
    p.add_argument(
        "--lockstep",
        action="store_true",
        help="--stream only: process every frame, on a clock that follows the frames instead of real time "
        "(nothing dropped, deterministic; for tests and machines too slow for real time)",
    )
    p.add_argument("--size", type=_size, default=256, help="rendered frame size of the sim head (default 256)")
    p.add_argument("--seed", type=int, default=0, help="sim seed (default 0)")
    p.set_defaults(func=run)


def _check_output(path: Path | None, option: str, suffix: str, inputs: list[Path]) -> None:
    if path is None:
        return
    if path.suffix.lower() != suffix:
        raise ConfigError(f"{path}: {option}: expected a {suffix} file name")
    if not path.parent.is_dir():
        raise ConfigError(f"{path}: {option}: folder {path.parent} does not exist")
    for src in inputs:
        if src.exists() and path.resolve() == src.resolve():
            raise ConfigError(f"{path}: {option}: would overwrite the input {src}")


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from singingbot.mapping import load_mapping
    from singingbot.mirror.audio_out import AudioOut
    from singingbot.mirror.robot_factory import make_robot
    from singingbot.mirror.runtime import run_mirror
    from singingbot.sources.live.camera import CameraSource
    from singingbot.sources.live.stream import StreamSource

    inputs = [p for p in (args.stream, args.mapping) if p is not None]
    _check_output(args.record, "--record", ".mp4", inputs)
    _check_output(args.rrd, "--rrd", ".rrd", inputs)
    audio_file = None if args.audio_out == "none" else Path(args.audio_out)
    _check_output(audio_file, "--audio-out", ".wav", inputs)
    if args.camera is not None and audio_file is not None:
        raise ConfigError("--audio-out: a camera has no audio; use it with --stream")
    if args.lockstep and args.stream is None:
        raise ConfigError("--lockstep: only with --stream (a camera cannot wait)")
    mapper = load_mapping(args.mapping)
    if args.stream is not None:
        source = StreamSource(args.stream, lockstep=args.lockstep)
    else:
        source = CameraSource(args.camera)
    with source:
        audio = args.stream if args.stream is not None and source.has_audio else None  # type: ignore[attr-defined]
        robot = make_robot(args.robot, fps=source.fps, record=args.record, audio=audio, size=args.size,
                           seed=args.seed, viewer=args.viewer)  # fmt: skip
        audio_out = AudioOut(audio, audio_file)
        trace = None
        if args.rrd is not None:
            from singingbot.mirror.trace import MirrorTrace

            trace = MirrorTrace(args.rrd)
        total = int(round(source.duration * source.fps)) if args.stream is not None else None  # type: ignore[attr-defined]
        quiet = args.quiet or os.environ.get("SINGINGBOT_QUIET") == "1"
        bar = tqdm(total=total, desc="mirror", disable=quiet, unit="frame", leave=False, dynamic_ncols=True)

        def on_frame(index: int, t: float, rgb: object) -> None:
            if trace is not None:
                trace.log_frame(index, t, rgb)  # type: ignore[arg-type]
            bar.update(index + 1 - bar.n)

        ok = False
        try:
            result = run_mirror(source, robot, mapper, on_frame=on_frame, clock_started=audio_out.start)
            ok = True
        finally:
            bar.close()
            audio_out.close(keep=ok)
            if trace is not None:
                if ok:
                    trace.log_run(result.log)
                trace.close(keep=ok)
    if not args.quiet:
        print(result.format(), file=sys.stderr)
        if args.record is not None:
            print(f"recorded {args.record}", file=sys.stderr)
    return 0
