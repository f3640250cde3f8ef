"""a MotorTrack CSV, played as is"""

from singingbot.sources.source_kind import SourceKind, SourceRequest
from singingbot.tracks import MotorTrack, read_motor_csv


def read(request: SourceRequest) -> MotorTrack:
    """The CSV's motor commands (no mapping, no latency compensation)."""
    return read_motor_csv(request.path, quiet=request.quiet)


PLUGIN = SourceKind(flag="--motors", help=__doc__, read=read)
