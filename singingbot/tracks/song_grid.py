"""Track rows placed on the song's frame grid: frame k is song time k / fps.

Times must increase strictly and be seconds: a time column whose steps are those of milliseconds at a video
rate (8-100 per row, a track of more than 10 minutes) is refused with a message saying to divide by 1000.
The row at time t is song time t (frame ``round(t * fps)``); frames before the first row hold the first row
(no jump at its start; ``lead_frames``), rows before time 0 are dropped. If times are not uniform (any step
off the median by more than 1 %) or do not fall on the frame grid, the rows are linearly resampled onto it.
"""

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from singingbot.errors import TrackFormatError

DEFAULT_TRACK_FPS = 30.0
MAX_START_S = 3600.0
"""A time column starting later than this is not song time (e.g. a Unix time stamp)."""
MS_STEP_RANGE = (8.0, 100.0)
"""Median steps in this range, over a track longer than :data:`MS_MIN_SPAN_S`, are milliseconds at 10-120 fps."""
MS_MIN_SPAN_S = 600.0
_UNIFORM_TOL = 0.01
_GRID_TOL = 0.01  # of a frame: a start time this close to a frame is on the grid


def refuse_milliseconds(path: Path, times: np.ndarray, column: str) -> None:
    """Refuse a time column whose steps and span say it counts milliseconds."""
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
class SongGrid:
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


def _check_times(path: Path, times: np.ndarray, column: str) -> tuple[float, bool]:
    """Refuse times that do not increase; ``(fps estimated from the times, steps uniform)``."""
    if len(times) < 2:
        return DEFAULT_TRACK_FPS, True
    dt = np.diff(times)
    if (dt <= 0).any():
        i = int(np.argmax(dt <= 0))
        raise TrackFormatError(
            f"{path}: row {i + 3}, column '{column}': time {times[i + 1]} does not increase after {times[i]}"
        )
    if column == "time":
        refuse_milliseconds(path, times, column)
    median = float(np.median(dt))
    # The span over the count is far more precise than one 6-decimal step.
    est_fps = (len(times) - 1) / float(times[-1] - times[0])
    if abs(est_fps - round(est_fps, 3)) < 1e-3:
        est_fps = round(est_fps, 3)
    return est_fps, bool(np.abs(dt - median).max() <= _UNIFORM_TOL * median)


def song_grid(
    path: Path, times: np.ndarray, values: np.ndarray, *, fps: float | None, column: str = "time"
) -> SongGrid:
    """Check times increase; return the rows at song times k / fps, k = 0, 1, ..., with the fps used.

    ``column`` is the time column's name as the file spells it (for messages).
    """
    est_fps, uniform = _check_times(path, times, column)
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
        return SongGrid(values, fps, False, start, max(k0, 0), max(-k0, 0))
    grid = np.arange(int(np.floor(times[-1] * fps + 1e-6)) + 1) / fps
    # np.interp holds the first row before it
    resampled = np.stack([np.interp(grid, times, values[:, k]) for k in range(values.shape[1])], axis=1)
    lead = int(np.count_nonzero(grid < start - 1e-9))
    return SongGrid(resampled, fps, True, start, lead, int(np.count_nonzero(times < 0)))


def say(line: str | None, *, quiet: bool) -> None:
    """Print ``line`` to stderr unless it is None or ``quiet``."""
    if line and not quiet:
        print(line, file=sys.stderr)
