"""Track CSV files, exactly as docs/mapping.md specifies; blendshape tracks in any format a reader plug-in knows.

- BlendshapeTrack: ``time,<52 ARKit names>,head_pitch,head_yaw,head_roll[,confidence]``
  (seconds, weights in [0, 1], radians).
- MotorTrack: ``time,<motor names of the layout>`` (Hobbs: 32; seconds, commands in [0, 1]).
- On input, every format of :data:`BLENDSHAPE_READERS` (one file each in ``singingbot/tracks/readers/``:
  Live Link Face, ...), recognised by its header.

Errors name the column as the file spells it and the position as ``row N`` (the file's line, header = row 1).
Times must increase strictly and be seconds; our layouts keep their time offset and non-uniform rows are
resampled onto the frame grid (:mod:`singingbot.tracks.song_grid`; ``metadata["lead_frames"]``,
``metadata["resampled_from_nonuniform"]``). Readers print one stderr line saying the timecode rate used and
any offset kept (``quiet=True`` silences it).
"""

from pathlib import Path

import numpy as np

from singingbot.errors import InvalidTrackError, TrackFormatError
from singingbot.io.outputs import atomic_output
from singingbot.motor_layout import MotorLayout, default_layout
from singingbot.registry import Registry
from singingbot.tracks.blendshape_track import BlendshapeTrack
from singingbot.tracks.csv_cells import check_duplicates, check_unit_rows, read_rows, some_names, to_float
from singingbot.tracks.motor_track import MotorTrack
from singingbot.tracks.song_grid import say, song_grid
from singingbot.tracks.track_reader import BlendshapeReader, ReadOptions, TrackTable
from singingbot.vocabulary import ARKIT_NAMES, HEAD_POSE_NAMES

BLENDSHAPE_COLUMNS: tuple[str, ...] = ("time",) + ARKIT_NAMES + HEAD_POSE_NAMES
CONFIDENCE_COLUMN = "confidence"

OUR_LAYOUT = "blendshape_csv"
"""The reader of our own layout: it reads every header no other reader recognises (and says what is wrong)."""
BLENDSHAPE_READERS: Registry[BlendshapeReader] = Registry(
    "track reader", "singingbot.tracks.readers", group="singingbot.track_readers", order=(OUR_LAYOUT,)
)
"""Track file formats: one plug-in file each in ``singingbot/tracks/readers/``, or an entry point."""


def motor_columns(layout: MotorLayout | None = None) -> tuple[str, ...]:
    """A motor CSV's header: ``time`` and the layout's motors (default layout: :func:`default_layout`)."""
    return ("time",) + (layout or default_layout()).motor_names


def _layouts(motors: tuple[str, ...]) -> dict[str, tuple[str, str]]:
    """Each track kind's first two columns (``motors``: a motor CSV's header, which depends on the head)."""
    return {"BlendshapeTrack": ("time", ARKIT_NAMES[0]), "MotorTrack": motors[:2]}


def check_header(
    path: Path,
    header: list[str],
    expected: tuple[str, ...],
    *,
    optional: tuple[str, ...] = (),
    motors: tuple[str, ...] | None = None,
) -> None:
    """Refuse a header other than ``expected`` (optionally followed by ``optional``), saying what differs.

    ``motors``: a motor CSV's header for the head in use (default: :func:`motor_columns`), to name a motor file
    given where a blendshape file is expected and the other way round.
    """
    if tuple(header) == expected or tuple(header) == expected + optional:
        return
    check_duplicates(path, header)
    layouts = _layouts(motors or motor_columns())
    wanted = "BlendshapeTrack" if expected[:2] == layouts["BlendshapeTrack"] else "MotorTrack"
    for other, start in layouts.items():
        if other != wanted and tuple(header[:2]) == start:
            raise TrackFormatError(
                f"{path}: this is a {other} CSV; expected a {wanted} CSV ('{','.join(expected[:2])},...')"
            )
    missing = [c for c in expected if c not in header]
    extra = [c for c in header if c not in expected and c not in optional]
    parts = []
    if missing:
        parts.append(f"missing column(s) {some_names(missing)}")
    if extra:
        parts.append(f"unexpected column(s) {some_names(extra)}")
    if not parts:
        parts.append("columns are out of order")
    raise TrackFormatError(f"{path}: {'; '.join(parts)}; expected header 'time,{expected[1]},...,{expected[-1]}'")


def blendshape_reader_for(header: list[str]) -> BlendshapeReader:
    """The reader plug-in whose ``matches`` accepts ``header``: our layout first, then the others by name.

    A header no reader recognises gets our layout's reader, whose errors say which columns are missing.
    """
    for name in BLENDSHAPE_READERS.names():
        reader = BLENDSHAPE_READERS.load(name)
        if reader.matches(header):
            return reader
    return BLENDSHAPE_READERS.load(OUR_LAYOUT)


def read_blendshape_csv(
    path: str | Path, *, fps: float | None = None, timecode_fps: float | None = None, quiet: bool = False
) -> BlendshapeTrack:
    """Read a BlendshapeTrack from our CSV layout or any format a reader plug-in recognises by its header.

    Parameters
    ----------
    path : str or Path
    fps : float, optional
        Override the frame rate (default: estimated from the time column; 30 for one row).
    timecode_fps : float, optional
        Rate of the ``FF`` field of Live Link Face timecodes (default: inferred, see
        :mod:`singingbot.tracks.readers.livelink`).
    quiet : bool
        Do not print the line about the timecode rate or a kept time offset.

    Raises
    ------
    TrackFormatError
        Missing/extra/duplicated/misspelt columns, a non-comma delimiter, unparsable or non-finite
        cells, non-increasing time.
    InvalidTrackError
        Weights outside [0, 1].
    """
    path = Path(path)
    header, rows = read_rows(path)
    options = ReadOptions(fps=fps, timecode_fps=timecode_fps, quiet=quiet)
    return blendshape_reader_for(header).read(TrackTable(path, header, rows), options)


def _write(path: Path, header: tuple[str, ...], times: np.ndarray, values: np.ndarray) -> None:
    table = np.column_stack([times, values])
    with atomic_output(path) as tmp:
        np.savetxt(tmp, table, delimiter=",", header=",".join(header), comments="", fmt="%.6f")


def write_blendshape_csv(track: BlendshapeTrack, path: str | Path) -> None:
    """Write a BlendshapeTrack (6 decimals; the confidence column only when present)."""
    header = BLENDSHAPE_COLUMNS
    values = np.hstack([track.weights, track.head_pose])
    if track.confidence is not None:
        header = header + (CONFIDENCE_COLUMN,)
        values = np.hstack([values, track.confidence[:, None]])
    _write(Path(path), header, track.times, values)


def read_motor_csv(
    path: str | Path, *, fps: float | None = None, quiet: bool = False, layout: MotorLayout | None = None
) -> MotorTrack:
    """Read a MotorTrack CSV (``time,<layout's motors>``); time offset and errors as :func:`read_blendshape_csv`.

    ``layout``: the head whose motors the columns must be (default :func:`default_layout`, Hobbs' 32).
    """
    path = Path(path)
    layout = layout or default_layout()
    header, rows = read_rows(path)
    columns = motor_columns(layout)
    check_header(path, header, columns, motors=columns)
    data = to_float(path, header, rows)
    check_unit_rows(path, header, data, list(range(1, len(header))))
    grid = song_grid(path, data[:, 0], data[:, 1:], fps=fps)
    say(grid.note(path), quiet=quiet)
    try:
        return MotorTrack(grid.values, grid.fps, {"source": str(path), **grid.meta()}, layout=layout)
    except InvalidTrackError as exc:
        raise InvalidTrackError(f"{path}: {exc}") from None


def write_motor_csv(track: MotorTrack, path: str | Path) -> None:
    """Write a MotorTrack (6 decimals), one column per motor of its layout."""
    _write(Path(path), motor_columns(track.layout), track.times, track.values)
