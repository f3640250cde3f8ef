"""the song alone: the audio-only driver (when no other source is given)"""

from singingbot.sources.source_kind import SourceKind, SourceRequest
from singingbot.tracks import BlendshapeTrack


def read(request: SourceRequest) -> BlendshapeTrack:
    """A singing face made from the song's audio at ``request.fps``, seeded by ``request.seed``."""
    from singingbot.sources.audio_driver import drive_audio

    return drive_audio(request.song, fps=request.fps, seed=request.seed, quiet=request.quiet)


PLUGIN = SourceKind(flag=None, help=__doc__, read=read)
