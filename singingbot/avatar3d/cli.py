"""``singingbot avatar SONG --renderer ict``: the song (audio-only driver) or a track -> the ICT avatar singing."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from singingbot.avatar3d.identity import MAX_IDENTITY
from singingbot.avatar3d.scene import MSAA_SAMPLES


def add_ict_options(parser: argparse.ArgumentParser) -> None:
    """The ICT renderer's options of ``singingbot avatar``."""
    from singingbot.avatar3d.face_model import ENV_VAR
    from singingbot.cli_types import frame_rate

    g = parser.add_argument_group("--renderer ict (3D ICT-FaceKit avatar, CPU)")
    g.add_argument("--track", type=Path, default=None, help="BlendshapeTrack CSV to play (default: drive the song)")
    g.add_argument(
        "--face-model",
        type=Path,
        default=None,
        help=f"ICT face model: our npz or an ICT-FaceKit clone folder (default ${ENV_VAR}, else "
        "../shared/data/ict-facekit/ict_face_model.npz beside the checkout)",
    )
    g.add_argument("--identity", type=int, default=0, help=f"face identity 0..{MAX_IDENTITY} (0 = generic)")
    g.add_argument("--size", type=_size, default=256, help="frame size in pixels (even, default 256)")
    g.add_argument("--fps", type=frame_rate, default=30.0, help="frame rate (default 30)")
    g.add_argument(
        "--msaa",
        type=int,
        choices=(0, 2, 4, 8),
        default=MSAA_SAMPLES,
        help=f"anti-aliasing samples per pixel (default {MSAA_SAMPLES}; 4 = smoother edges, ~2x slower on a CPU)",
    )
    g.add_argument("--seed", type=int, default=0, help="audio-only driver seed (default 0)")


def _size(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an even number of pixels, got {text!r}") from None
    if value < 16 or value > 2048 or value % 2:
        raise argparse.ArgumentTypeError(f"expected an even number of pixels in [16, 2048], got {value}")
    return value


def run_ict(args: argparse.Namespace) -> int:
    """Check every input, then drive (or read) the track and render it with the song."""
    from singingbot.avatar3d.face_model import load_face_model
    from singingbot.avatar3d.identity import identity_coefficients
    from singingbot.avatar3d.video import check_video_output, render_avatar_video
    from singingbot.io.audio import audio_info
    from singingbot.tracks import read_blendshape_csv

    identity_coefficients(args.identity, 1)  # range check, one line
    inputs = [args.song] + ([args.track] if args.track is not None else [])
    check_video_output(args.output, inputs)
    audio_info(args.song)
    track = read_blendshape_csv(args.track) if args.track is not None else None
    face = load_face_model(args.face_model)
    if track is None:
        from singingbot.sources import drive_audio

        track = drive_audio(args.song, fps=args.fps, seed=args.seed, quiet=args.quiet)
    result = render_avatar_video(
        track, args.output, song=args.song, face=face, identity=args.identity, size=args.size, fps=args.fps,
        msaa=args.msaa, quiet=args.quiet,
    )  # fmt: skip
    if not args.quiet:
        s = result.seconds
        print(
            f"avatar: {result.n_frames} frames ({result.duration:.2f} s at {args.fps:g} fps, {args.size} px, identity "
            f"{args.identity}, msaa {args.msaa}) in {s['total']:.1f} s ({result.realtime_factor:.2f}x real time; busy: blend "
            f"{s['blend']:.1f} s, render {s['render']:.1f} s, encode {s['encode']:.1f} s) -> {args.output}",
            file=sys.stderr,
        )
    print(args.output)
    return 0
