"""The choice of a face source for ``play`` and ``perform``: one option per source kind, the song's driver by default.

Every kind is a file of ``singingbot/sources/kinds/`` (:data:`SOURCES`); its flag joins one mutually
exclusive group (``--video`` / ``--track`` / ``--motors``), and the kind with no flag (``audio``) is used
when none is given. :func:`source_tracks` turns the chosen source into motor commands.
"""

import argparse
from pathlib import Path

from singingbot.registry import Registry, load_all
from singingbot.sources.source_kind import SourceKind, SourceRequest
from singingbot.tracks import BlendshapeTrack, MotorTrack

SOURCES: Registry[SourceKind] = Registry("source", "singingbot.sources.kinds", order=("video", "track", "motors"))
"""The source kinds; an outside package adds one with an entry point in group ``singingbot.sources``."""


def add_source_arguments(parser: argparse.ArgumentParser, *, helps: dict[str, str] | None = None) -> None:
    """Add one option per source kind (mutually exclusive) and the kinds' own options.

    ``helps`` replaces the help of some kinds, by name (``{"motors": "a MotorTrack CSV to play directly"}``).
    """
    helps = helps or {}
    kinds = load_all(SOURCES)
    group = parser.add_mutually_exclusive_group()
    for name, kind in kinds.items():
        if kind.flag is not None:
            group.add_argument(kind.flag, type=Path, help=helps.get(name, kind.help))
    for kind in kinds.values():
        if kind.add_options is not None:
            kind.add_options(parser)


def chosen_source(args: argparse.Namespace) -> str:
    """The name of the source kind ``args`` picks: the one whose option is set, else the one without an option."""
    default = None
    for name in SOURCES:
        kind = SOURCES.load(name)
        if kind.dest is None:
            default = default or name
        elif getattr(args, kind.dest, None) is not None:
            return name
    if default is None:
        raise ValueError("no source kind without an option is installed; give one of the source options")
    return default


def read_source(args: argparse.Namespace, *, fps: float) -> BlendshapeTrack | MotorTrack:
    """The face track (or the motor track) of the source ``args`` picks, for the song ``args.song``."""
    kind = SOURCES.load(chosen_source(args))
    request = SourceRequest(
        song=getattr(args, "song", None),
        path=getattr(args, kind.dest, None) if kind.dest else None,
        fps=fps,
        seed=getattr(args, "seed", 0),
        quiet=getattr(args, "quiet", False),
        options={name: getattr(args, name, None) for name in kind.option_names},
    )
    return kind.read(request)


def source_tracks(args: argparse.Namespace) -> tuple[MotorTrack, BlendshapeTrack | None]:
    """The command track (and the blendshape track behind it, if any) of the source ``args`` picks.

    A MotorTrack source is returned as it is. A BlendshapeTrack is resampled to ``args.fps`` and retargeted
    with ``args.mapping`` (BS2Action YAML, None: the bundled one), sent earlier by the robot's measured
    latency unless ``args.no_latency_compensation``.
    """
    source = read_source(args, fps=getattr(args, "fps", 30.0))
    if isinstance(source, MotorTrack):
        return source, None
    from singingbot.mapping import retarget

    track = source.resampled(args.fps)
    return retarget(track, config=args.mapping, compensate_latency=not args.no_latency_compensation), track
