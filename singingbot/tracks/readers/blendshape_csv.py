"""Our layout: time, the 52 ARKit names, head_pitch, head_yaw, head_roll[, confidence] (seconds, [0, 1], radians)."""

from singingbot.tracks.blendshape_track import BlendshapeTrack
from singingbot.tracks.csv_cells import check_unit_rows, to_float
from singingbot.tracks.csv_io import BLENDSHAPE_COLUMNS, CONFIDENCE_COLUMN, check_header
from singingbot.tracks.song_grid import say, song_grid
from singingbot.tracks.track_reader import BlendshapeReader, ReadOptions, TrackTable, make_blendshape_track


def matches(header: list[str]) -> bool:
    """A header starting ``time,<first ARKit name>``."""
    return tuple(header[:2]) == BLENDSHAPE_COLUMNS[:2]


def read(table: TrackTable, options: ReadOptions) -> BlendshapeTrack:
    """Read our layout; the time offset is kept (see :mod:`singingbot.tracks.song_grid`)."""
    path, header, rows = table.path, table.header, table.rows
    check_header(path, header, BLENDSHAPE_COLUMNS, optional=(CONFIDENCE_COLUMN,))
    data = to_float(path, header, rows)
    unit = list(range(1, 53)) + ([56] if len(header) == 57 else [])
    check_unit_rows(path, header, data, unit)
    grid = song_grid(path, data[:, 0], data[:, 1:], fps=options.fps)
    say(grid.note(path), quiet=options.quiet)
    values = grid.values
    meta = {"source": str(path), **grid.meta()}
    conf = values[:, 55] if values.shape[1] == 56 else None
    return make_blendshape_track(path, values[:, :52], values[:, 52:55], fps=grid.fps, confidence=conf, meta=meta)


PLUGIN = BlendshapeReader(matches=matches, read=read)
