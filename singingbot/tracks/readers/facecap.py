"""Face Cap (Bannaflak) text export: ``info,...`` / ``bs,<52 names>`` / ``k,<ms>,<head>,<eyes>,<52 weights>`` lines.

The layout, as three independent open readers of it take it (Bannaflak publishes no specification): the
Diffeomorphic DAZ importer's ``ImportFaceCap`` (https://bitbucket.org/Diffeomorphic/import_daz, described at
https://diffeomorphic.blogspot.com/2021/02/facecap-test.html; its comment: the time is in milliseconds although
the file's own label says nanoseconds), a three.js player
(https://gist.github.com/wonglok/f19f81af34fdd1afb00c9428f62c10e2: ``bs,time,head.position.x..z,
head.rotation.x..z,eyeLeft.rotation.x,y,eyeRight.rotation.x,y,<names>``) and the Faceit Blender add-on's
``FaceCapImporter`` (rotations in degrees). Each line starts with a key:

- ``info,...``: recording information, ignored;
- ``bs,name,...``: the blendshape names, in Face Cap's spelling of the ARKit 52 (``eyeBlink_L``,
  ``mouthSmile_R``, ``browInnerUp``: ``_L`` / ``_R`` for ``Left`` / ``Right``); matched to ours by name,
  case-insensitively, so the order is the file's;
- ``k,t,hx,hy,hz,rx,ry,rz,lx,ly,rx,ry,w1,...``: one frame: ``t`` milliseconds since the recording started, the
  head position (3, ignored), the head rotation (Euler angles x, y, z in degrees: pitch, yaw, roll as ARKit
  orders them; converted to radians), the left and right eye angles (2 each, ignored), then one weight in
  [0, 1] per ``bs`` name.

The times are kept as song time (``t / 1000`` s, see :mod:`singingbot.tracks.song_grid`); times that are a
standard rate's frame times rounded to whole milliseconds are taken at that rate (30 fps, not 29.99).
"""

from pathlib import Path

import numpy as np

from singingbot.errors import InvalidTrackError, TrackFormatError
from singingbot.tracks.blendshape_track import BlendshapeTrack
from singingbot.tracks.song_grid import say, song_grid
from singingbot.tracks.track_reader import BlendshapeReader, ReadOptions, TrackTable, make_blendshape_track
from singingbot.vocabulary import ARKIT_NAMES

KEYS = ("info", "bs", "k")
FIXED = ("k", "time_ms", "head_x", "head_y", "head_z", "head_rot_x", "head_rot_y", "head_rot_z")
FIXED += ("left_eye_x", "left_eye_y", "right_eye_x", "right_eye_y")
"""The cells of a ``k`` line before its weights (names used in messages)."""
HEAD_ROTATION = slice(4, 7)
"""Where the head rotation is among a ``k`` line's cells after ``k``."""
UNIT_TOL = 1e-6
STANDARD_RATES = (24.0, 25.0, 30.0, 48.0, 50.0, 60.0, 120.0)
"""Rates a take's whole-millisecond times are matched against (:func:`_whole_ms_rate`)."""


def matches(header: list[str]) -> bool:
    """A first line starting ``info,`` or ``bs,`` (a Face Cap key)."""
    return bool(header) and header[0].lower() in ("info", "bs")


def facecap_name(name: str) -> str:
    """Our ARKit name of a Face Cap name (``eyeBlink_L`` -> ``eyeBlinkLeft``)."""
    for short, long in (("_L", "Left"), ("_R", "Right")):
        if name.endswith(short):
            return name[: -len(short)] + long
    return name


def _lines(table: TrackTable) -> list[tuple[int, list[str]]]:
    """``(file line, cells)`` of every line, the first included."""
    return [(i + 1, [c.strip() for c in cells]) for i, cells in enumerate([table.header, *table.rows])]


def _names(path: Path, lines: list[tuple[int, list[str]]]) -> tuple[int, list[str], list[int]]:
    """The ``bs`` line's row, its names as spelled, and the position of each of our 52 among them."""
    bs = [(row, cells) for row, cells in lines if cells[0].lower() == "bs"]
    if len(bs) != 1:
        what = "no 'bs' line" if not bs else f"{len(bs)} 'bs' lines (rows {', '.join(str(r) for r, _ in bs)})"
        raise TrackFormatError(f"{path}: Face Cap file has {what}; expected one naming its blendshapes")
    row, cells = bs[0]
    index = {facecap_name(n).lower(): j for j, n in enumerate(cells[1:])}
    missing = [n for n in ARKIT_NAMES if n.lower() not in index]
    if missing:
        more = " ..." if len(missing) > 5 else ""
        raise TrackFormatError(
            f"{path}: row {row}: Face Cap 'bs' line is missing blendshape(s) {', '.join(missing[:5])}{more}"
        )
    return row, cells[1:], [index[n.lower()] for n in ARKIT_NAMES]


def _frames(path: Path, lines: list[tuple[int, list[str]]], columns: list[str]) -> tuple[list[int], np.ndarray]:
    """The rows and values (float64; one row per ``k`` line, its cells after ``k``) of the ``k`` lines.

    ``columns`` names those cells (for messages).
    """
    want = len(columns) + 1
    rows, values = [], []
    for row, cells in lines:
        key = cells[0].lower()
        if key not in KEYS:
            raise TrackFormatError(f"{path}: row {row}: expected a line starting info, bs or k, got {cells[0]!r}")
        if key != "k":
            continue
        if len(cells) != want:
            raise TrackFormatError(
                f"{path}: row {row} has {len(cells)} cells, expected {want} (k, time, head position and rotation, "
                f"eye angles and the {want - len(FIXED)} weights the 'bs' line names)"
            )
        numbers = []
        for name, cell in zip(columns, cells[1:], strict=True):
            try:
                numbers.append(float(cell))
            except ValueError:
                raise TrackFormatError(f"{path}: row {row}, column '{name}': expected a number, got {cell!r}") from None
            if not np.isfinite(numbers[-1]):
                raise TrackFormatError(f"{path}: row {row}, column '{name}': value is {cell}, expected a finite number")
        rows.append(row)
        values.append(numbers)
    if not rows:
        raise TrackFormatError(f"{path}: Face Cap file has no 'k' (frame) line")
    return rows, np.array(values)


def _whole_ms_rate(times: np.ndarray) -> float | None:
    """The standard rate whose frame times, rounded to whole ms, are ``times`` (30 fps: 0, 33, 67, ...), else None.

    Whole milliseconds are not a 30 fps grid: without this the rate would be estimated as 29.99 fps.
    """
    if len(times) < 3:
        return None
    k = np.arange(len(times))
    for rate in STANDARD_RATES:
        if np.abs(times - times[0] - k / rate).max() <= 1e-3 + 1e-9:
            return rate
    return None


def read(table: TrackTable, options: ReadOptions) -> BlendshapeTrack:
    """Read a Face Cap text export; prints one line saying what was read unless ``options.quiet``."""
    path = table.path
    lines = _lines(table)
    _, spelled, order = _names(path, lines)
    columns = [*FIXED[1:], *spelled]
    rows, values = _frames(path, lines, columns)
    weights = values[:, [len(FIXED) - 1 + j for j in order]]
    bad = (weights < -UNIT_TOL) | (weights > 1 + UNIT_TOL)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise InvalidTrackError(
            f"{path}: row {rows[i]}, column '{spelled[order[j]]}': value {weights[i, j]:.6g} is outside [0, 1]"
        )
    times = values[:, 0] / 1000.0
    pose = np.radians(values[:, HEAD_ROTATION])
    rate = _whole_ms_rate(times)
    if rate is not None:
        times = times[0] + np.arange(len(times)) / rate  # the frame times the whole ms were rounded from
    fps = options.fps or rate
    grid = song_grid(path, times, np.hstack([weights, pose]), fps=fps, column="k time (ms)")
    meta = {"source": str(path), "layout": "facecap", **grid.meta()}
    track = make_blendshape_track(
        path, grid.values[:, :52], grid.values[:, 52:], fps=grid.fps, confidence=None, meta=meta
    )
    say(
        f"{path}: Face Cap export; {len(rows)} frames, {track.duration:.2f} s at {track.fps:g} fps", quiet=options.quiet
    )
    return track


PLUGIN = BlendshapeReader(matches=matches, read=read)
