"""What a track reader plug-in provides: how it recognises a file's header, and how it reads the file.

A track reader is one file in ``singingbot/tracks/readers/`` (or an entry point in group
``singingbot.track_readers``) whose module attribute ``PLUGIN`` is a :class:`BlendshapeReader`.
:func:`singingbot.tracks.read_blendshape_csv` reads a file's rows once, asks each reader in turn whether the
header is its format, and hands the rows to the first that says yes; a header no reader recognises goes to
our own layout's reader, whose message says what is missing.
"""

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from singingbot.errors import InvalidTrackError
from singingbot.tracks.blendshape_track import BlendshapeTrack


class ReadRows(Protocol):
    def __call__(
        self,
        path: Path,
        header: list[str],
        rows: list[list[str]],
        *,
        fps: float | None,
        timecode_fps: float | None,
        quiet: bool,
    ) -> BlendshapeTrack: ...


@dataclass(frozen=True)
class BlendshapeReader:
    """One track file format.

    Attributes
    ----------
    matches : callable
        ``matches(header) -> bool``: is this header (cells stripped, as the file spells them) this format?
    read : callable
        ``read(path, header, rows, *, fps, timecode_fps, quiet) -> BlendshapeTrack``; ``rows`` are the data
        rows (file line ``i + 2``); raises :class:`~singingbot.errors.TrackFormatError` /
        :class:`~singingbot.errors.InvalidTrackError` with messages naming the file, column and row.
    """

    matches: Callable[[list[str]], bool]
    read: ReadRows


def make_blendshape_track(
    path: Path, weights: np.ndarray, pose: np.ndarray, *, fps: float, confidence: np.ndarray | None, meta: dict
) -> BlendshapeTrack:
    """A :class:`BlendshapeTrack` whose validation errors name ``path``."""
    try:
        return BlendshapeTrack(weights, pose, fps, confidence, meta)
    except InvalidTrackError as exc:
        raise InvalidTrackError(f"{path}: {exc}") from None
