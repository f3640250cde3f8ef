"""``singingbot extract``, ``singingbot drive`` and ``singingbot avatar``: the driving-source subcommands."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from singingbot.avatar3d.scene import MSAA_SAMPLES
from singingbot.cli_options import add_fps_option, add_output_option, add_seed_option
from singingbot.io.outputs import check_outputs
from singingbot.tracks import write_blendshape_csv
from singingbot.vocabulary import EXPRESSION_STYLES

STYLE_CHOICES = EXPRESSION_STYLES


class _DeprecatedAlias(argparse.Action):
    """An old flag that still works, with a one-line note on stderr naming the new one."""

    def __init__(self, option_strings: list[str], dest: str, new: str = "", **kwargs: object) -> None:
        self.new = new
        super().__init__(option_strings, dest, **kwargs)  # type: ignore[arg-type]

    def __call__(
        self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: object, option: str | None = None
    ) -> None:
        print(f"{parser.prog}: note: {option} is deprecated; use {self.new}", file=sys.stderr)
        setattr(namespace, self.dest, values)


def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    """Add the ``extract``, ``drive`` and ``avatar`` subcommands."""
    _register_extract(subparsers, common)
    _register_drive(subparsers, common)
    _register_avatar(subparsers, common)


def _register_extract(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    p = subparsers.add_parser(
        "extract",
        parents=[common],
        help="face video -> blendshape track CSV (MediaPipe)",
        description="Read a face video (any fps, size, rotation) and write a blendshape track CSV with "
        "head pose relative to the clip's median pose and a per-frame confidence column.",
    )
    p.add_argument("video", type=Path, help="input video (mp4, mov, mkv, ...)")
    add_output_option(p, help="output track CSV")
    add_fps_option(p)
    p.set_defaults(func=_run_extract)


def _register_drive(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    d = subparsers.add_parser(
        "drive",
        parents=[common],
        help="song -> singing blendshape track CSV from the audio alone (CPU)",
        description="Audio-only singing driver: jaw from voicing and loudness, lip shapes from vowel "
        "quality, lip closures at consonant onsets, brows and eyes from prosody, blinks and head motion. "
        "Silent audio gives a resting face.",
    )
    d.add_argument("song", type=Path, help="input audio (wav, flac, mp3, m4a, ...)")
    add_output_option(d, help="output track CSV")
    add_fps_option(d)
    add_seed_option(d, help="seed for blinks and head motion (default 0)")
    d.add_argument(
        "--style",
        default="neutral",
        help=f"expression style: {', '.join(STYLE_CHOICES)} (default neutral); a bias on the song's emotional arc",
    )
    d.add_argument(
        "--no-arc",
        dest="arc",
        action="store_false",
        help="one fixed --style for the whole song instead of following its emotional arc",
    )
    d.add_argument("--emotion", dest="style", action=_DeprecatedAlias, new="--style", help=argparse.SUPPRESS)
    words = d.add_mutually_exclusive_group()
    words.add_argument("--lyrics", default=None, help="lyrics text, or a path to a text file, for forced alignment")
    words.add_argument("--lyrics-file", type=Path, default=None, help="a text file of the lyrics, for forced alignment")
    d.set_defaults(func=_run_drive)


def _register_avatar(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    a = subparsers.add_parser(
        "avatar",
        parents=[common],
        help="song -> singing avatar video: a local Hallo3 checkout (GPU) or the 3D ICT-FaceKit avatar (CPU)",
        description="--renderer hallo3 (default): run a local Hallo3 checkout's inference script on a 16 kHz copy "
        "of the song, a portrait and a prompt. --renderer ict: animate the ICT-FaceKit 3D face with the song's "
        "audio-only driver track (or --track) and render it with the song. Prints the output video path.",
    )
    a.add_argument("song", type=Path, help="input audio (the vocal)")
    add_output_option(a, help="output mp4")
    a.add_argument("--renderer", choices=("hallo3", "ict"), default="hallo3", help="avatar generator (default hallo3)")
    h = a.add_argument_group("--renderer hallo3 (video diffusion, GPU)")
    h.add_argument("--portrait", type=Path, default=None, help="reference portrait image (required for hallo3)")
    h.add_argument("--prompt", default=None, help="text prompt describing the singer (required for hallo3)")
    h.add_argument("--hallo3-dir", type=Path, default=None, help="Hallo3 checkout (default: $SINGINGBOT_HALLO3_DIR)")
    from singingbot.sources.avatar_ict import add_ict_options

    add_ict_options(a)
    a.set_defaults(func=_run_avatar)


def _run_extract(args: argparse.Namespace) -> int:
    from singingbot.sources.video_source import extract_video

    check_outputs({"-o/--output": args.output}, inputs={"VIDEO": args.video})
    track = extract_video(args.video, fps=args.fps, quiet=args.quiet)
    write_blendshape_csv(track, args.output)
    if not args.quiet:
        m = track.metadata
        print(
            f"{args.output}: {track.n_frames} frames at {track.fps:g} fps, face in {m['frames_detected']} of "
            f"{m['frames_detected'] + m['frames_without_face']} frames examined, {len(m['long_gaps'])} long gap(s)",
            file=sys.stderr,
        )
    return 0


def _run_drive(args: argparse.Namespace) -> int:
    from singingbot.sources.audio_driver import drive_audio

    lyrics = args.lyrics
    if args.lyrics_file is not None:
        from singingbot.sources.lyrics_alignment import read_lyrics_file

        read_lyrics_file(args.lyrics_file)  # a missing, empty or unreadable file fails before the analysis
        lyrics = str(args.lyrics_file)
    check_outputs({"-o/--output": args.output}, inputs={"SONG": args.song, "--lyrics-file": args.lyrics_file})
    track = drive_audio(
        args.song, fps=args.fps, seed=args.seed, style=args.style, lyrics=lyrics, arc=args.arc, quiet=args.quiet
    )
    write_blendshape_csv(track, args.output)
    if not args.quiet:
        print(f"{args.output}: {track.n_frames} frames at {track.fps:g} fps ({track.duration:.1f} s)", file=sys.stderr)
    return 0


HALLO3_ONLY = ("portrait", "prompt", "hallo3_dir")
ICT_ONLY = {"track": None, "face_model": None, "identity": 0, "size": 256, "fps": 30.0, "seed": 0, "msaa": MSAA_SAMPLES}


def _flag(dest: str) -> str:
    return "--" + dest.replace("_", "-")


def _run_avatar(args: argparse.Namespace) -> int:
    from singingbot.errors import ConfigError

    if args.renderer == "ict":
        given = [_flag(d) for d in HALLO3_ONLY if getattr(args, d) is not None]
        if given:
            raise ConfigError(f"{', '.join(given)}: only used by --renderer hallo3")
        from singingbot.sources.avatar_ict import run_ict

        check_outputs(
            {"-o/--output": args.output},
            inputs={"SONG": args.song, "--track": args.track, "--face-model": args.face_model},
            suffixes={"-o/--output": ".mp4"},
        )
        return run_ict(args)
    given = [_flag(d) for d, default in ICT_ONLY.items() if getattr(args, d) != default]
    if given:
        raise ConfigError(f"{', '.join(given)}: only used by --renderer ict")
    missing = [_flag(d) for d in ("portrait", "prompt") if getattr(args, d) is None]
    if missing:
        raise ConfigError(f"--renderer hallo3 needs {' and '.join(missing)}")
    from singingbot.sources.hallo3 import run_hallo3

    check_outputs({"-o/--output": args.output}, inputs={"SONG": args.song, "--portrait": args.portrait})
    out = run_hallo3(args.song, args.portrait, args.prompt, args.output, hallo3_dir=args.hallo3_dir, quiet=args.quiet)
    print(out)
    return 0
