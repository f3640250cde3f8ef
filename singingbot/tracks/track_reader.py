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

import numpy as np

from singingbot.errors import InvalidTrackError
from singingbot.tracks.blendshape_track import BlendshapeTrack


@dataclass(frozen=True)
class TrackTable:
    """A track file's cells: its header (cells stripped, as the file spells them) and its data rows.

    Data row ``i`` is the file's line ``i + 2`` (the header is row 1), for messages.
    """

    path: Path
    header: list[str]
    rows: list[list[str]]


@dataclass(frozen=True)
class ReadOptions:
    """What the caller asks of every reader.

    Attributes
    ----------
    fps : float or None
        Frame rate to place the rows on (None: estimated from the times).
    timecode_fps : float or None
        Rate of a timecode's frame field, for formats that have one (None: inferred).
    quiet : bool
        Print no stderr line about the rate used or a kept offset.
    """

    fps: float | None = None
    timecode_fps: float | None = None
    quiet: bool = False


@dataclass(frozen=True)
class BlendshapeReader:
    """One track file format.

    Attributes
    ----------
    matches : callable
        ``matches(header) -> bool``: is this header (cells stripped, as the file spells them) this format?
    read : callable
        ``read(table: TrackTable, options: ReadOptions) -> BlendshapeTrack``; raises
        :class:`~singingbot.errors.TrackFormatError` / :class:`~singingbot.errors.InvalidTrackError` with
        messages naming the file, column and row.
    """

    matches: Callable[[list[str]], bool]
    read: Callable[[TrackTable, ReadOptions], BlendshapeTrack]


def make_blendshape_track(
    path: Path, weights: np.ndarray, pose: np.ndarray, *, fps: float, confidence: np.ndarray | None, meta: dict
) -> BlendshapeTrack:
    """A :class:`BlendshapeTrack` whose validation errors name ``path``."""
    try:
        return BlendshapeTrack(weights, pose, fps, confidence, meta)
    except InvalidTrackError as exc:
        raise InvalidTrackError(f"{path}: {exc}") from None
