"""a face video (avatar) to extract blendshapes from"""

from singingbot.sources.source_kind import SourceKind, SourceRequest
from singingbot.tracks import BlendshapeTrack


def read(request: SourceRequest) -> BlendshapeTrack:
    """Blendshapes and head pose of the video's face (MediaPipe)."""
    from singingbot.sources.video_source import extract_video

    return extract_video(request.path, quiet=request.quiet)


PLUGIN = SourceKind(flag="--video", help=__doc__, read=read)
