"""Driving sources: everything that turns an input into a :class:`~singingbot.tracks.BlendshapeTrack`.

- :func:`extract_video`: a face video (avatar, recording, sim render) -> blendshapes + head pose (MediaPipe).
- :func:`drive_audio`: a song -> a singing face, from the audio alone (CPU, no network).
- ARKit CSV (our layout or Live Link Face): :func:`singingbot.tracks.read_blendshape_csv`.
- :mod:`singingbot.sources.hallo3`: runs a local Hallo3 checkout to make an avatar video from a song.

Importing this package is cheap: MediaPipe and the driver's modules load on first use.
"""

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from singingbot.sources.audio_driver import drive_audio
    from singingbot.sources.video_source import extract_video

__all__ = ["drive_audio", "extract_video"]

_HOMES = {
    "drive_audio": "singingbot.sources.audio_driver",
    "extract_video": "singingbot.sources.video_source",
}


def __getattr__(name: str) -> Any:
    """Load :func:`drive_audio` and :func:`extract_video` from their modules on first use."""
    if name in _HOMES:
        import importlib

        return getattr(importlib.import_module(_HOMES[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
