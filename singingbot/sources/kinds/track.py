"""a BlendshapeTrack CSV (ours or Live Link Face)"""

import argparse

from singingbot.cli_types import frame_rate
from singingbot.sources.source_kind import SourceKind, SourceRequest
from singingbot.tracks import BlendshapeTrack, read_blendshape_csv


def read(request: SourceRequest) -> BlendshapeTrack:
    """The CSV's track; a Live Link Face file's timecode is read at ``--timecode-fps`` (default: inferred)."""
    return read_blendshape_csv(request.path, timecode_fps=request.option("timecode_fps"), quiet=request.quiet)


def add_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--timecode-fps",
        type=frame_rate,
        default=None,
        help="Live Link Face timecode rate of --track (default: inferred)",
    )


PLUGIN = SourceKind(flag="--track", help=__doc__, read=read, add_options=add_options, option_names=("timecode_fps",))
