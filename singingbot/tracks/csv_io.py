"""Track CSV files, exactly as docs/mapping.md specifies, plus the Live Link Face layout on input.

- BlendshapeTrack: ``time,<52 ARKit names>,head_pitch,head_yaw,head_roll[,confidence]``
  (seconds, weights in [0, 1], radians).
- MotorTrack: ``time,<motor names of the layout>`` (Hobbs: 32; seconds, commands in [0, 1]).
- Live Link Face: ``Timecode,BlendShapeCount,EyeBlinkLeft,...,TongueOut,HeadYaw,HeadPitch,HeadRoll,...``
  (names matched case-insensitively: app versions write ``BlendshapeCount`` too; the eye-rotation columns
  ``LeftEyeYaw,...,RightEyeRoll`` may be there or not);
  the timecode is ``HH:MM:SS:FF[.fff]`` with FF counting frames at the timecode rate and ``.fff`` the
  fraction of a frame. The CSV does not store that rate: it is ``timecode_fps`` when given, else
  inferred from the frame field (the smallest standard rate above its largest value, once the take
  crosses a second boundary), else assumed 60. Head angles are taken as radians; eye columns are ignored.
  The timecode is a time of day, so the first row is song time 0.

Times must increase strictly and be seconds: a time column whose steps are those of milliseconds at a video
rate (8-100 per row, a track of more than 10 minutes) is refused with a message saying to divide by 1000.
Errors name the column as the file spells it and the position as ``row N`` (the file's line, header = row 1).
Times must increase strictly. Our layouts keep their time offset: the row at time t is song time t
(frame ``round(t * fps)``); frames before the first row hold the first row (no jump at its start;
``metadata["lead_frames"]``), rows before time 0 are dropped. If times are not uniform (any step off
the median by more than 1 %) or do not fall on the frame grid, the rows are linearly resampled onto
it (``metadata["resampled_from_nonuniform"]``). Readers print one stderr line saying the timecode
rate used and any offset kept (``quiet=True`` silences it).
"""

import csv
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from singingbot.errors import InvalidTrackError, TrackFormatError
from singingbot.io.outputs import atomic_output
from singingbot.motor_layout import MotorLayout, default_layout
from singingbot.tracks.blendshape_track import BlendshapeTrack
from singingbot.tracks.motor_track import MotorTrack
from singingbot.vocabulary import ARKIT_NAMES, HEAD_POSE_NAMES

BLENDSHAPE_COLUMNS: tuple[str, ...] = ("time",) + ARKIT_NAMES + HEAD_POSE_NAMES
CONFIDENCE_COLUMN = "confidence"
LIVELINK_HEAD = ("HeadPitch", "HeadYaw", "HeadRoll")
DEFAULT_FPS = 30.0
TIMECODE_RATES: tuple[float, ...] = (24.0, 25.0, 30.0, 48.0, 50.0, 60.0, 100.0, 120.0)
"""Standard timecode rates a Live Link Face frame field is matched against."""
ASSUMED_TIMECODE_FPS = 60.0
MAX_START_S = 3600.0
"""A time column starting later than this is not song time (e.g. a Unix time stamp)."""
_UNIFORM_TOL = 0.01
_GRID_TOL = 0.01  # of a frame: a start time this close to a frame is on the grid
_NAME_CHARS = 40


def _read_rows(path: Path) -> tuple[list[str], list[list[str]]]:
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:
            rows = [r for r in csv.reader(f) if r and any(c.strip() for c in r)]
    except FileNotFoundError:
        raise TrackFormatError(f"{path}: file not found") from None
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise TrackFormatError(f"{path}: cannot read as CSV: {exc}") from None
    if not rows:
        raise TrackFormatError(f"{path}: empty file; expected a header row and at least one data row")
    header = [c.strip() for c in rows[0]]
    if len(header) == 1:
        for delimiter, name in ((";", "semicolon"), ("\t", "tab"), ("|", "pipe")):
            if header[0].count(delimiter) >= 2:
                raise TrackFormatError(
                    f"{path}: the header is one column of {name}-separated names; this reader needs "
                    f"comma-separated values (save the file with ',' as the delimiter)"
                )
    if len(rows) < 2:
        raise TrackFormatError(f"{path}: header only; expected at least one data row")
    return header, rows[1:]


def motor_columns(layout: MotorLayout | None = None) -> tuple[str, ...]:
    """A motor CSV's header: ``time`` and the layout's motors (default layout: :func:`default_layout`)."""
    return ("time",) + (layout or default_layout()).motor_names


def _layouts(motors: tuple[str, ...]) -> dict[str, tuple[str, str]]:
    """Each track kind's first two columns (``motors``: a motor CSV's header, which depends on the head)."""
    return {"BlendshapeTrack": ("time", ARKIT_NAMES[0]), "MotorTrack": motors[:2]}


def _short(name: str) -> str:
    return name if len(name) <= _NAME_CHARS else name[: _NAME_CHARS - 3] + "..."


def _names(names: list[str]) -> str:
    return ", ".join(_short(n) for n in names[:5]) + (" ..." if len(names) > 5 else "")


def _check_duplicates(path: Path, header: list[str]) -> None:
    seen: dict[str, int] = {}
    for j, name in enumerate(header):
        if name in seen:
            raise TrackFormatError(
                f"{path}: duplicated column '{_short(name)}' (columns {seen[name] + 1} and {j + 1}); "
                "each column may appear once"
            )
        seen[name] = j


def _check_header(
    path: Path,
    header: list[str],
    expected: tuple[str, ...],
    optional: tuple[str, ...] = (),
    motors: tuple[str, ...] | None = None,
) -> None:
    if tuple(header) == expected or tuple(header) == expected + optional:
        return
    _check_duplicates(path, header)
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
        parts.append(f"missing column(s) {_names(missing)}")
    if extra:
        parts.append(f"unexpected column(s) {_names(extra)}")
    if not parts:
        parts.append("columns are out of order")
    raise TrackFormatError(f"{path}: {'; '.join(parts)}; expected header 'time,{expected[1]},...,{expected[-1]}'")


def _to_float(path: Path, header: list[str], rows: list[list[str]], first_col: int = 0) -> np.ndarray:
    n = len(header)
    out = np.empty((len(rows), n - first_col))
    for i, row in enumerate(rows):
        if len(row) != n:
            raise TrackFormatError(f"{path}: row {i + 2} has {len(row)} cells, expected {n}")
        for j in range(first_col, n):
            try:
                out[i, j - first_col] = float(row[j])
            except ValueError:
                raise TrackFormatError(
                    f"{path}: row {i + 2}, column '{header[j]}': expected a number, got {row[j]!r}"
                ) from None
    bad = ~np.isfinite(out)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise TrackFormatError(
            f"{path}: row {i + 2}, column '{header[j + first_col]}': value is {out[i, j]}, expected a finite number"
        )
    return out


def _check_unit_rows(path: Path, header: list[str], data: np.ndarray, cols: list[int], tol: float = 1e-6) -> None:
    """Values of ``cols`` outside [0, 1]: refused naming the file's row and column (before any resampling)."""
    block = data[:, cols]
    bad = (block < -tol) | (block > 1 + tol)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise InvalidTrackError(
            f"{path}: row {i + 2}, column '{header[cols[j]]}': value {block[i, j]:.6g} is outside [0, 1]"
        )


MS_STEP_RANGE = (8.0, 100.0)
"""Median steps in this range, over a track longer than :data:`MS_MIN_SPAN_S`, are milliseconds at 10-120 fps."""
MS_MIN_SPAN_S = 600.0


def _refuse_milliseconds(path: Path, times: np.ndarray, column: str) -> None:
    if len(times) < 3:
        return
    step = float(np.median(np.diff(times)))
    span = float(times[-1] - times[0])
    if MS_STEP_RANGE[0] <= step <= MS_STEP_RANGE[1] and span > MS_MIN_SPAN_S:
        raise TrackFormatError(
            f"{path}: column '{column}': times look like milliseconds (a step of {step:g} per row, "
            f"{span:g} in all, would be a {span / 60:.0f}-minute track at {1 / step:.2f} fps); this column is "
            f"seconds: divide it by 1000"
        )


@dataclass(frozen=True)
class _SongGrid:
    """Rows placed on the song's frame grid: frame k is song time k / fps."""

    values: np.ndarray
    fps: float
    resampled: bool
    start_time: float
    lead_frames: int  # frames before the first row, holding it
    dropped_rows: int  # rows before song time 0

    def meta(self) -> dict:
        return {
            "resampled_from_nonuniform": self.resampled,
            "start_time": self.start_time,
            "lead_frames": self.lead_frames,
            "dropped_rows": self.dropped_rows,
        }

    def note(self, path: Path) -> str | None:
        """One line about a kept offset, or None when the track starts at 0."""
        if self.lead_frames > 0:
            return (
                f"{path}: time starts at {self.start_time:.3f} s; kept as song time "
                f"(frames 0-{self.lead_frames - 1} hold the first row)"
            )
        if self.dropped_rows > 0:
            return (
                f"{path}: time starts at {self.start_time:.3f} s; {self.dropped_rows} row(s) before song time 0 dropped"
            )
        return None


def _song_grid(path: Path, times: np.ndarray, values: np.ndarray, fps: float | None, column: str = "time") -> _SongGrid:
    """Check times increase; return the rows at song times k / fps, k = 0, 1, ..., with the fps used.

    ``column`` is the time column's name as the file spells it (for messages).
    """
    uniform = True
    est_fps = DEFAULT_FPS
    if len(times) > 1:
        dt = np.diff(times)
        if (dt <= 0).any():
            i = int(np.argmax(dt <= 0))
            raise TrackFormatError(
                f"{path}: row {i + 3}, column '{column}': time {times[i + 1]} does not increase after {times[i]}"
            )
        if column == "time":
            _refuse_milliseconds(path, times, column)
        median = float(np.median(dt))
        # The span over the count is far more precise than one 6-decimal step.
        est_fps = (len(times) - 1) / float(times[-1] - times[0])
        if abs(est_fps - round(est_fps, 3)) < 1e-3:
            est_fps = round(est_fps, 3)
        uniform = bool(np.abs(dt - median).max() <= _UNIFORM_TOL * median)
    fps = fps or est_fps
    start = float(times[0])
    if start > MAX_START_S:
        raise TrackFormatError(
            f"{path}: row 2, column '{column}': the track starts at {start:g} s, more than {MAX_START_S:g} s into "
            "the song; the time column is song time in seconds (shift it to start near 0)"
        )
    if times[-1] < 0:
        raise TrackFormatError(
            f"{path}: column '{column}': every row is before song time 0 (last time {times[-1]:g} s)"
        )
    first = start * fps
    if uniform and abs(first - round(first)) < _GRID_TOL:
        k0 = int(round(first))
        if k0 >= 0:
            values = np.concatenate([np.repeat(values[:1], k0, axis=0), values])
        else:
            values = values[-k0:]
        return _SongGrid(values, fps, False, start, max(k0, 0), max(-k0, 0))
    grid = np.arange(int(np.floor(times[-1] * fps + 1e-6)) + 1) / fps
    # np.interp holds the first row before it
    resampled = np.stack([np.interp(grid, times, values[:, k]) for k in range(values.shape[1])], axis=1)
    lead = int(np.count_nonzero(grid < start - 1e-9))
    return _SongGrid(resampled, fps, True, start, lead, int(np.count_nonzero(times < 0)))


def _say(line: str | None, quiet: bool) -> None:
    if line and not quiet:
        print(line, file=sys.stderr)


def read_blendshape_csv(
    path: str | Path, fps: float | None = None, timecode_fps: float | None = None, *, quiet: bool = False
) -> BlendshapeTrack:
    """Read a BlendshapeTrack from our CSV layout or a Live Link Face CSV (detected by its header).

    Parameters
    ----------
    path : str or Path
    fps : float, optional
        Override the frame rate (default: estimated from the time column; 30 for one row).
    timecode_fps : float, optional
        Rate of the ``FF`` field of Live Link Face timecodes (default: inferred, see the module doc).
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
    header, rows = _read_rows(path)
    if [h.lower() for h in header[:2]] == ["timecode", "blendshapecount"]:
        return _read_livelink(path, header, rows, timecode_fps, fps, quiet)
    _check_header(path, header, BLENDSHAPE_COLUMNS, (CONFIDENCE_COLUMN,))
    data = _to_float(path, header, rows)
    unit = list(range(1, 53)) + ([56] if len(header) == 57 else [])
    _check_unit_rows(path, header, data, unit)
    grid = _song_grid(path, data[:, 0], data[:, 1:], fps)
    _say(grid.note(path), quiet)
    values = grid.values
    meta = {"source": str(path), **grid.meta()}
    conf = values[:, 55] if values.shape[1] == 56 else None
    return _make_track(path, values[:, :52], values[:, 52:55], grid.fps, conf, meta)


def _make_track(
    path: Path, weights: np.ndarray, pose: np.ndarray, fps: float, conf: np.ndarray | None, meta: dict
) -> BlendshapeTrack:
    try:
        return BlendshapeTrack(weights, pose, fps, conf, meta)
    except InvalidTrackError as exc:
        raise InvalidTrackError(f"{path}: {exc}") from None


def _parse_timecodes(path: Path, rows: list[list[str]], column: str = "Timecode") -> tuple[np.ndarray, np.ndarray]:
    """Whole seconds of the day and frame numbers (with their fraction) of ``HH:MM:SS:FF[.fff]`` cells."""
    seconds = np.empty(len(rows))
    frames = np.empty(len(rows))
    for i, row in enumerate(rows):
        parts = row[0].strip().split(":")
        try:
            if len(parts) != 4:
                raise ValueError
            h, m, sec = (int(p) for p in parts[:3])
            seconds[i], frames[i] = h * 3600 + m * 60 + sec, float(parts[3])
            if not 0 <= frames[i] < 1000:
                raise ValueError
        except ValueError:
            raise TrackFormatError(
                f"{path}: row {i + 2}, column '{column}': expected HH:MM:SS:FF[.fff], got {row[0]!r}"
            ) from None
    seconds += 86400 * np.cumsum(np.diff(seconds, prepend=seconds[0]) < -43200)  # a take across midnight
    return seconds, frames


def _timecode_rate(
    path: Path, seconds: np.ndarray, frames: np.ndarray, given: float | None, column: str = "Timecode"
) -> tuple[float, str]:
    """The timecode rate and how it was found (given / inferred / assumed)."""
    top = int(np.floor(frames.max()))
    if given:
        if top >= given:
            raise TrackFormatError(
                f"{path}: column '{column}': frame number {top} does not exist at the given timecode rate "
                f"{given:g} fps (frames run 0-{given - 1:g})"
            )
        return float(given), "given"
    if top >= TIMECODE_RATES[-1]:
        raise TrackFormatError(
            f"{path}: column '{column}': frame number {top} is above every timecode rate up to "
            f"{TIMECODE_RATES[-1]:g} fps"
        )
    if (np.diff(seconds) > 0).any():
        rate = next(r for r in TIMECODE_RATES if r > top)
        return rate, f"inferred: frame numbers run to {top} within a second"
    rate = ASSUMED_TIMECODE_FPS if top < ASSUMED_TIMECODE_FPS else next(r for r in TIMECODE_RATES if r > top)
    return rate, "assumed: the take does not cross a second boundary, pass --timecode-fps to set it"


def _read_livelink(
    path: Path,
    header: list[str],
    rows: list[list[str]],
    timecode_fps: float | None,
    fps: float | None,
    quiet: bool,
) -> BlendshapeTrack:
    _check_duplicates(path, header)
    spelled = {name.lower(): name for name in header}  # the file's spelling of each column
    names = {n[0].upper() + n[1:]: n for n in ARKIT_NAMES}
    missing = [n for n in list(names) + list(LIVELINK_HEAD) if n.lower() not in spelled]
    if missing:
        raise TrackFormatError(f"{path}: Live Link Face CSV is missing column(s) {', '.join(missing[:5])}")
    data = _to_float(path, header, rows, first_col=1)
    col = {name.lower(): i - 1 for i, name in enumerate(header) if i > 0}
    unit = [col[n.lower()] + 1 for n in names]
    _check_unit_rows(path, header, np.hstack([np.zeros((len(data), 1)), data]), unit)
    seconds, frames = _parse_timecodes(path, rows, header[0])
    rate, how = _timecode_rate(path, seconds, frames, timecode_fps, header[0])
    times = seconds + frames / rate
    times -= times[0]  # a time of day: the take starts the song
    weights = data[:, [col[n.lower()] for n in names]]
    pose = data[:, [col[n.lower()] for n in LIVELINK_HEAD]]
    grid = _song_grid(path, times, np.hstack([weights, pose]), fps, header[0])
    values = grid.values
    meta = {"source": str(path), "layout": "livelink", "timecode_fps": rate, "timecode_fps_from": how.split(":")[0]}
    meta.update(grid.meta())
    track = _make_track(path, values[:, :52], values[:, 52:], grid.fps, None, meta)
    _say(
        f"{path}: Live Link Face timecode at {rate:g} fps ({how}); {len(rows)} rows, "
        f"{track.duration:.2f} s at {track.fps:g} fps",
        quiet,
    )
    return track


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
    path: str | Path, fps: float | None = None, *, quiet: bool = False, layout: MotorLayout | None = None
) -> MotorTrack:
    """Read a MotorTrack CSV (``time,<layout's motors>``); time offset and errors as :func:`read_blendshape_csv`.

    ``layout``: the head whose motors the columns must be (default :func:`default_layout`, Hobbs' 32).
    """
    path = Path(path)
    layout = layout or default_layout()
    header, rows = _read_rows(path)
    columns = motor_columns(layout)
    _check_header(path, header, columns, motors=columns)
    data = _to_float(path, header, rows)
    _check_unit_rows(path, header, data, list(range(1, len(header))))
    grid = _song_grid(path, data[:, 0], data[:, 1:], fps)
    _say(grid.note(path), quiet)
    try:
        return MotorTrack(grid.values, grid.fps, {"source": str(path), **grid.meta()}, layout=layout)
    except InvalidTrackError as exc:
        raise InvalidTrackError(f"{path}: {exc}") from None


def write_motor_csv(track: MotorTrack, path: str | Path) -> None:
    """Write a MotorTrack (6 decimals), one column per motor of its layout."""
    _write(Path(path), motor_columns(track.layout), track.times, track.values)
