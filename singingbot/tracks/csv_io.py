"""Track CSV files, exactly as DESIGN.md specifies, plus the Live Link Face layout on input.

- BlendshapeTrack: ``time,<52 ARKit names>,head_pitch,head_yaw,head_roll[,confidence]``
  (seconds, weights in [0, 1], radians).
- MotorTrack: ``time,<32 motor names>`` (seconds, commands in [0, 1]).
- Live Link Face: ``Timecode,BlendShapeCount,EyeBlinkLeft,...,TongueOut,HeadYaw,HeadPitch,HeadRoll,...``;
  the timecode is ``HH:MM:SS:FF[.fff]`` with FF counting frames at ``livelink_fps`` (60 by default,
  the iPhone capture rate); head angles are taken as radians; eye columns are ignored.

Times must increase strictly. If they are not uniform (any step off the median by more than 1 %),
the rows are linearly resampled onto a uniform grid at the median rate, and this is recorded in
``metadata["resampled_from_nonuniform"]``.
"""

import csv
from pathlib import Path

import numpy as np

from singingbot.errors import InvalidTrackError, TrackFormatError
from singingbot.io.outputs import atomic_output
from singingbot.robot import MOTOR_NAMES
from singingbot.tracks.blendshape_track import BlendshapeTrack
from singingbot.tracks.motor_track import MotorTrack
from singingbot.vocabulary import ARKIT_NAMES, HEAD_POSE_NAMES

BLENDSHAPE_COLUMNS: tuple[str, ...] = ("time",) + ARKIT_NAMES + HEAD_POSE_NAMES
MOTOR_COLUMNS: tuple[str, ...] = ("time",) + MOTOR_NAMES
CONFIDENCE_COLUMN = "confidence"
LIVELINK_HEAD = ("HeadPitch", "HeadYaw", "HeadRoll")
DEFAULT_FPS = 30.0
_UNIFORM_TOL = 0.01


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
    if len(rows) < 2:
        raise TrackFormatError(f"{path}: header only; expected at least one data row")
    return header, rows[1:]


_LAYOUTS = {"BlendshapeTrack": ("time", ARKIT_NAMES[0]), "MotorTrack": ("time", MOTOR_NAMES[0])}


def _check_header(path: Path, header: list[str], expected: tuple[str, ...], optional: tuple[str, ...] = ()) -> None:
    if tuple(header) == expected or tuple(header) == expected + optional:
        return
    wanted = next(k for k, v in _LAYOUTS.items() if v == expected[:2])
    for other, start in _LAYOUTS.items():
        if other != wanted and tuple(header[:2]) == start:
            raise TrackFormatError(
                f"{path}: this is a {other} CSV; expected a {wanted} CSV ('{','.join(expected[:2])},...')"
            )
    missing = [c for c in expected if c not in header]
    extra = [c for c in header if c not in expected and c not in optional]
    parts = []
    if missing:
        parts.append(f"missing column(s) {', '.join(missing[:5])}{' ...' if len(missing) > 5 else ''}")
    if extra:
        parts.append(f"unexpected column(s) {', '.join(extra[:5])}{' ...' if len(extra) > 5 else ''}")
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


def _uniform(path: Path, times: np.ndarray, values: np.ndarray, fps: float | None) -> tuple[np.ndarray, float, bool]:
    """Check times increase; return values on a uniform grid, the fps and whether it resampled."""
    if len(times) > 1:
        dt = np.diff(times)
        if (dt <= 0).any():
            i = int(np.argmax(dt <= 0))
            raise TrackFormatError(
                f"{path}: row {i + 3}, column 'time': time {times[i + 1]} does not increase after {times[i]}"
            )
        median = float(np.median(dt))
        # The span over the count is far more precise than one 6-decimal step.
        est_fps = (len(times) - 1) / float(times[-1] - times[0])
        if abs(est_fps - round(est_fps, 3)) < 1e-3:
            est_fps = round(est_fps, 3)
        if np.abs(dt - median).max() > _UNIFORM_TOL * median:
            fps = fps or est_fps
            grid = times[0] + np.arange(int(np.floor((times[-1] - times[0]) * fps + 1e-9)) + 1) / fps
            resampled = np.stack([np.interp(grid, times, values[:, k]) for k in range(values.shape[1])], axis=1)
            return resampled, fps, True
        return values, fps or est_fps, False
    return values, fps or DEFAULT_FPS, False


def read_blendshape_csv(path: str | Path, fps: float | None = None, livelink_fps: float = 60.0) -> BlendshapeTrack:
    """Read a BlendshapeTrack from our CSV layout or a Live Link Face CSV (detected by its header).

    Parameters
    ----------
    path : str or Path
    fps : float, optional
        Override the frame rate (default: estimated from the time column; 30 for one row).
    livelink_fps : float
        Frame rate of the ``FF`` field of Live Link Face timecodes.

    Raises
    ------
    TrackFormatError
        Missing/extra/misspelt columns, unparsable or non-finite cells, non-increasing time.
    InvalidTrackError
        Weights outside [0, 1].
    """
    path = Path(path)
    header, rows = _read_rows(path)
    if header[:2] == ["Timecode", "BlendShapeCount"]:
        return _read_livelink(path, header, rows, livelink_fps, fps)
    _check_header(path, header, BLENDSHAPE_COLUMNS, (CONFIDENCE_COLUMN,))
    data = _to_float(path, header, rows)
    values, fps, resampled = _uniform(path, data[:, 0], data[:, 1:], fps)
    meta = {"source": str(path), "resampled_from_nonuniform": resampled}
    conf = values[:, 55] if values.shape[1] == 56 else None
    return _make_track(path, values[:, :52], values[:, 52:55], fps, conf, meta)


def _make_track(
    path: Path, weights: np.ndarray, pose: np.ndarray, fps: float, conf: np.ndarray | None, meta: dict
) -> BlendshapeTrack:
    try:
        return BlendshapeTrack(weights, pose, fps, conf, meta)
    except InvalidTrackError as exc:
        raise InvalidTrackError(f"{path}: {exc}") from None


def _parse_timecode(path: Path, text: str, row: int, fps: float) -> float:
    parts = text.strip().split(":")
    try:
        if len(parts) != 4:
            raise ValueError
        h, m, s = (int(p) for p in parts[:3])
        return h * 3600 + m * 60 + s + float(parts[3]) / fps
    except ValueError:
        raise TrackFormatError(
            f"{path}: row {row}, column 'Timecode': expected HH:MM:SS:FF[.fff], got {text!r}"
        ) from None


def _read_livelink(
    path: Path, header: list[str], rows: list[list[str]], livelink_fps: float, fps: float | None
) -> BlendshapeTrack:
    names = {n[0].upper() + n[1:]: n for n in ARKIT_NAMES}
    missing = [n for n in list(names) + list(LIVELINK_HEAD) if n not in header]
    if missing:
        raise TrackFormatError(f"{path}: Live Link Face CSV is missing column(s) {', '.join(missing[:5])}")
    data = _to_float(path, header, rows, first_col=1)
    col = {name: i - 1 for i, name in enumerate(header) if i > 0}
    times = np.array([_parse_timecode(path, r[0], i + 2, livelink_fps) for i, r in enumerate(rows)])
    times -= times[0]
    weights = data[:, [col[n] for n in names]]
    pose = data[:, [col[n] for n in LIVELINK_HEAD]]
    values, fps, resampled = _uniform(path, times, np.hstack([weights, pose]), fps)
    meta = {"source": str(path), "layout": "livelink", "resampled_from_nonuniform": resampled}
    return _make_track(path, values[:, :52], values[:, 52:], fps, None, meta)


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


def read_motor_csv(path: str | Path, fps: float | None = None) -> MotorTrack:
    """Read a MotorTrack CSV (``time,<32 motors>``); errors as :func:`read_blendshape_csv`."""
    path = Path(path)
    header, rows = _read_rows(path)
    _check_header(path, header, MOTOR_COLUMNS)
    data = _to_float(path, header, rows)
    values, fps, resampled = _uniform(path, data[:, 0], data[:, 1:], fps)
    try:
        return MotorTrack(values, fps, {"source": str(path), "resampled_from_nonuniform": resampled})
    except InvalidTrackError as exc:
        raise InvalidTrackError(f"{path}: {exc}") from None


def write_motor_csv(track: MotorTrack, path: str | Path) -> None:
    """Write a MotorTrack (6 decimals)."""
    _write(Path(path), MOTOR_COLUMNS, track.times, track.values)
