"""Driving sources: everything that turns an input into a :class:`~singingbot.tracks.BlendshapeTrack`.

- :func:`extract_video`: a face video (avatar, recording, sim render) -> blendshapes + head pose (MediaPipe).
- :func:`drive_audio`: a song -> a singing face, from the audio alone (CPU, no network).
- ARKit CSV (our layout or Live Link Face): :func:`singingbot.tracks.read_blendshape_csv`.
- :mod:`singingbot.sources.hallo3`: runs a local Hallo3 checkout to make an avatar video from a song.

Importing this package is cheap: MediaPipe and the driver's modules load on first use.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from singingbot.tracks import BlendshapeTrack

__all__ = ["drive_audio", "extract_video"]


def extract_video(path: str | Path, *, fps: float | None = None, quiet: bool = False) -> BlendshapeTrack:
    """Face video -> BlendshapeTrack; see :func:`singingbot.sources.video_source.extract_video`."""
    from singingbot.sources.video_source import extract_video as _extract

    return _extract(path, fps=fps, quiet=quiet)


def drive_audio(
    song: str | Path,
    *,
    fps: float = 30.0,
    seed: int = 0,
    style: str = "neutral",
    lyrics: str | None = None,
    quiet: bool = False,
) -> BlendshapeTrack:
    """Song -> singing BlendshapeTrack; see :func:`singingbot.sources.audio_driver.drive_audio`."""
    from singingbot.sources.audio_driver import drive_audio as _drive

    return _drive(song, fps=fps, seed=seed, style=style, lyrics=lyrics, quiet=quiet)
