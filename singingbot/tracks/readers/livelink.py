"""Live Link Face: ``Timecode,BlendShapeCount,EyeBlinkLeft,...,TongueOut,HeadYaw,HeadPitch,HeadRoll,...``.

Names are matched case-insensitively (app versions write ``BlendshapeCount`` too; the eye-rotation columns
``LeftEyeYaw,...,RightEyeRoll`` may be there or not). The timecode is ``HH:MM:SS:FF[.fff]`` with FF counting
frames at the timecode rate and ``.fff`` the fraction of a frame. The CSV does not store that rate: it is
``timecode_fps`` when given, else inferred from the frame field (the smallest standard rate above its largest
value, once the take crosses a second boundary), else assumed 60. Head angles are taken as radians; eye
columns are ignored. The timecode is a time of day, so the first row is song time 0.
"""

from pathlib import Path

import numpy as np

from singingbot.errors import TrackFormatError
from singingbot.tracks.blendshape_track import BlendshapeTrack
from singingbot.tracks.csv_cells import check_duplicates, check_unit_rows, to_float
from singingbot.tracks.song_grid import say, song_grid
from singingbot.tracks.track_reader import BlendshapeReader, ReadOptions, TrackTable, make_blendshape_track
from singingbot.vocabulary import ARKIT_NAMES

LIVELINK_HEAD = ("HeadPitch", "HeadYaw", "HeadRoll")
TIMECODE_RATES: tuple[float, ...] = (24.0, 25.0, 30.0, 48.0, 50.0, 60.0, 100.0, 120.0)
"""Standard timecode rates a Live Link Face frame field is matched against."""
ASSUMED_TIMECODE_FPS = 60.0


def matches(header: list[str]) -> bool:
    """A header starting ``Timecode,BlendShapeCount`` in any letter case."""
    return [h.lower() for h in header[:2]] == ["timecode", "blendshapecount"]


def parse_timecodes(path: Path, rows: list[list[str]], *, column: str = "Timecode") -> tuple[np.ndarray, np.ndarray]:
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


def timecode_rate(
    path: Path, seconds: np.ndarray, frames: np.ndarray, *, given: float | None, column: str = "Timecode"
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


def read(table: TrackTable, options: ReadOptions) -> BlendshapeTrack:
    """Read a Live Link Face CSV; prints one line saying the timecode rate used unless ``options.quiet``."""
    path, header, rows = table.path, table.header, table.rows
    check_duplicates(path, header)
    spelled = {name.lower(): name for name in header}  # the file's spelling of each column
    names = {n[0].upper() + n[1:]: n for n in ARKIT_NAMES}
    missing = [n for n in list(names) + list(LIVELINK_HEAD) if n.lower() not in spelled]
    if missing:
        raise TrackFormatError(f"{path}: Live Link Face CSV is missing column(s) {', '.join(missing[:5])}")
    data = to_float(path, header, rows, first_col=1)
    col = {name.lower(): i - 1 for i, name in enumerate(header) if i > 0}
    unit = [col[n.lower()] + 1 for n in names]
    check_unit_rows(path, header, np.hstack([np.zeros((len(data), 1)), data]), unit)
    seconds, frames = parse_timecodes(path, rows, column=header[0])
    rate, how = timecode_rate(path, seconds, frames, given=options.timecode_fps, column=header[0])
    times = seconds + frames / rate
    times -= times[0]  # a time of day: the take starts the song
    weights = data[:, [col[n.lower()] for n in names]]
    pose = data[:, [col[n.lower()] for n in LIVELINK_HEAD]]
    grid = song_grid(path, times, np.hstack([weights, pose]), fps=options.fps, column=header[0])
    values = grid.values
    meta = {"source": str(path), "layout": "livelink", "timecode_fps": rate, "timecode_fps_from": how.split(":")[0]}
    meta.update(grid.meta())
    track = make_blendshape_track(path, values[:, :52], values[:, 52:], fps=grid.fps, confidence=None, meta=meta)
    say(
        f"{path}: Live Link Face timecode at {rate:g} fps ({how}); {len(rows)} rows, "
        f"{track.duration:.2f} s at {track.fps:g} fps",
        quiet=options.quiet,
    )
    return track


PLUGIN = BlendshapeReader(matches=matches, read=read)
