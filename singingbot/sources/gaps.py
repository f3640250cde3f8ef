"""Frames without a face: find the gaps, bridge the short ones, rest the long ones.

Rule (applied on the output frame grid):

- a gap is a run of consecutive frames with no detected face;
- a gap of at most :data:`MAX_INTERPOLATED_GAP_S` seconds (0.25 s, i.e. up to 7 frames at 30 fps)
  that has faces on both sides is filled by linear interpolation between its neighbours;
  one that touches the start or end of the clip is filled by holding the nearest face;
- a longer gap is held at rest (all weights 0, head pose 0 = the clip's median pose) and reported.

Filled frames get confidence 0, so the per-frame confidence column shows which frames were seen.
"""

from dataclasses import dataclass

import numpy as np

MAX_INTERPOLATED_GAP_S = 0.25
"""Longest gap, in seconds, that is interpolated rather than held at rest."""


@dataclass(frozen=True)
class Gap:
    """A run of frames ``[start, stop)`` without a face, and how it was filled."""

    start: int
    stop: int
    fps: float
    filled: str  # "interpolated", "held" or "rest"

    @property
    def n_frames(self) -> int:
        return self.stop - self.start

    @property
    def seconds(self) -> tuple[float, float]:
        """(first missing frame time, time just after the last missing frame), seconds."""
        return (self.start / self.fps, self.stop / self.fps)

    def as_dict(self) -> dict:
        t0, t1 = self.seconds
        return {"start_s": round(t0, 4), "end_s": round(t1, 4), "frames": self.n_frames, "filled": self.filled}


def find_runs(missing: np.ndarray) -> list[tuple[int, int]]:
    """``[start, stop)`` index ranges of the True runs of a boolean array."""
    m = np.concatenate([[False], np.asarray(missing, dtype=bool), [False]])
    edges = np.flatnonzero(np.diff(m.astype(np.int8)))
    return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def fill_gaps(
    values: np.ndarray, missing: np.ndarray, fps: float, rest: np.ndarray, *, max_gap_s: float = MAX_INTERPOLATED_GAP_S
) -> tuple[np.ndarray, list[Gap]]:
    """Fill the missing rows of ``values`` by the module's rule.

    Parameters
    ----------
    values : np.ndarray, shape (T, C)
        Per-frame values; rows where ``missing`` is True are ignored.
    missing : np.ndarray of bool, shape (T,)
    fps : float
    rest : np.ndarray, shape (C,)
        Row used for long gaps.
    max_gap_s : float
        Longest interpolated gap in seconds.

    Returns
    -------
    filled : np.ndarray, shape (T, C)
    gaps : list of Gap
    """
    out = np.array(values, dtype=np.float64, copy=True)
    n = out.shape[0]
    max_frames = int(np.floor(max_gap_s * fps + 1e-9))
    gaps = []
    for a, b in find_runs(missing):
        if b - a > max_frames or (a == 0 and b == n):
            out[a:b] = rest
            kind = "rest"
        elif a == 0:
            out[a:b] = out[b]
            kind = "held"
        elif b == n:
            out[a:b] = out[a - 1]
            kind = "held"
        else:
            w = (np.arange(a, b) - (a - 1)) / (b - (a - 1))
            out[a:b] = (1 - w)[:, None] * out[a - 1] + w[:, None] * out[b]
            kind = "interpolated"
        gaps.append(Gap(a, b, fps, kind))
    return out, gaps
