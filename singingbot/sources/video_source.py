"""Face video -> BlendshapeTrack: MediaPipe on streamed frames, resampled to the track rate, gaps filled.

Steps:

1. Frames come from :func:`singingbot.io.frames.read_frames` (the reader ``eval`` uses too): decoded
   ahead in a background thread, a display rotation (portrait phone video) undone so faces are upright,
   times strictly increasing from the first frame. Memory stays bounded: only a few floats per frame are
   kept, never the frames.
2. Only source frames nearest to an output frame time go through the detector (a 60 fps video at
   30 fps output runs MediaPipe on every other frame); slower sources are linearly interpolated up.
3. Head pose is made relative to the clip's median pose (see :mod:`singingbot.head_pose`).
4. Frames without a face are filled by the rule in :mod:`singingbot.sources.gaps`; long gaps are listed
   in ``track.metadata["long_gaps"]`` and on stderr. No face in any frame raises :class:`NoFaceError`.

Output frame k is at ``k / fps`` seconds after the first decoded frame; the per-frame confidence is the
detector's (0 for filled frames). A video's own audio track is ignored here.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from singingbot.errors import NoFaceError
from singingbot.head_pose import relative_to_median
from singingbot.io.frames import display_rotation, read_frames
from singingbot.io.video import video_info
from singingbot.progress import progress
from singingbot.sources.gaps import MAX_INTERPOLATED_GAP_S, fill_gaps
from singingbot.tracks import BlendshapeTrack
from singingbot.vocabulary import ARKIT_NAMES

DEFAULT_FPS = 30.0
_N = len(ARKIT_NAMES)


def _needed(t: float, half: float, fps: float) -> bool:
    """Does an output frame time k/fps fall in [t - half, t + half)?"""
    return np.ceil((t - half) * fps - 1e-9) < (t + half) * fps - 1e-9


def _to_grid(
    times: np.ndarray, values: np.ndarray, valid: np.ndarray, grid: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Interpolate processed samples onto the output grid; a grid frame is missing if its nearest sample is."""
    n = len(times)
    j = np.clip(np.searchsorted(times, grid), 1, max(n - 1, 1)) if n > 1 else np.zeros(len(grid), int)
    if n == 1:
        return np.repeat(values[:1], len(grid), axis=0), np.repeat(~valid[:1], len(grid))
    lo, hi = j - 1, j
    t_lo, t_hi = times[lo], times[hi]
    nearest = np.where(np.abs(grid - t_lo) <= np.abs(grid - t_hi), lo, hi)
    missing = ~valid[nearest]
    w = np.clip((grid - t_lo) / np.maximum(t_hi - t_lo, 1e-12), 0.0, 1.0)
    both = valid[lo] & valid[hi]
    interp = (1 - w)[:, None] * values[lo] + w[:, None] * values[hi]
    out = np.where(both[:, None], interp, values[nearest])
    return out, missing


def _detect_faces(
    frames: Iterable, extractor_factory: object, half: float, fps: float
) -> tuple[list[float], list[np.ndarray], list[bool], float]:
    """Detect the face in every frame the ``fps`` grid needs: times, rows (52 weights, 3 pose, confidence; NaN
    without a face), whether a face was found, and the last frame's time (s)."""
    times: list[float] = []
    rows: list[np.ndarray] = []
    valid: list[bool] = []
    t_last = 0.0
    with extractor_factory() as extractor:  # type: ignore[operator]
        for frame in frames:
            t = t_last = frame.t
            if not _needed(t, half, fps):
                continue
            obs = extractor.detect(frame.rgb, frame.timestamp_ms)
            times.append(t)
            if obs is None:
                rows.append(np.full(_N + 4, np.nan, dtype=np.float32))
                valid.append(False)
            else:
                row = np.concatenate([obs.weights, obs.head_pose, [obs.confidence]]).astype(np.float32)
                rows.append(row)
                valid.append(True)
    return times, rows, valid, t_last


def extract_video(
    path: str | Path, *, fps: float | None = None, quiet: bool = False, extractor_factory: object = None
) -> BlendshapeTrack:
    """Run the face extractor over a video and return a uniformly sampled BlendshapeTrack.

    Parameters
    ----------
    path : str or Path
        Any video PyAV can decode (any fps, resolution, rotation; audio ignored).
    fps : float, optional
        Output frame rate (default 30).
    quiet : bool
        No progress bar and no gap report on stderr.
    extractor_factory : callable, optional
        Returns a context manager with ``detect(rgb, timestamp_ms)`` (default
        :class:`~singingbot.sources.face_extractor.FaceExtractor`); for tests.

    Returns
    -------
    BlendshapeTrack
        Weights (T, 52), head pose (T, 3) radians relative to the clip's median pose, confidence (T,).
        ``metadata`` holds ``source``, ``source_fps``, ``rotation_deg``, ``head_pose_reference`` (the
        median pose, radians), ``gap_rule``, ``gaps`` and ``long_gaps`` (lists of dicts with
        ``start_s``, ``end_s``, ``frames``, ``filled``), ``frames_detected``, ``frames_without_face``.

    Raises
    ------
    VideoInputError
        Missing, empty, corrupt or frame-less video.
    NoFaceError
        No face in any examined frame.
    """
    path = Path(path)
    fps = DEFAULT_FPS if fps is None else float(fps)
    info = video_info(path)
    rotation = display_rotation(path)
    half = 0.5 / info.fps
    if extractor_factory is None:
        from singingbot.sources.face_extractor import FaceExtractor

        extractor_factory = FaceExtractor

    frames = progress(
        read_frames(path, rotation_deg=rotation), total=info.n_frames or None, desc="extract", quiet=quiet
    )
    times, rows, valid, t_last = _detect_faces(frames, extractor_factory, half, fps)
    ok = np.array(valid, dtype=bool)
    if not ok.any():
        raise NoFaceError(f"{path}: no face detected in any of the {len(times)} frames examined")
    ts = np.array(times)
    data = np.vstack(rows).astype(np.float64)
    data[:, _N : _N + 3], reference = relative_to_median(data[:, _N : _N + 3], ok)

    n_out = max(1, int(round((t_last + 2 * half) * fps)))
    grid = np.arange(n_out) / fps
    on_grid, missing = _to_grid(ts, np.nan_to_num(data), ok, grid)
    rest = np.zeros(_N + 4)
    filled, gaps = fill_gaps(on_grid, missing, fps, rest)
    filled[missing, _N + 3] = 0.0
    long_gaps = [g.as_dict() for g in gaps if g.filled == "rest"]
    meta = {
        "source": str(path),
        "source_kind": "video",
        "source_fps": info.fps,
        "rotation_deg": rotation,
        "head_pose_reference": [float(v) for v in reference],
        "gap_rule": f"gaps <= {MAX_INTERPOLATED_GAP_S} s interpolated (held at clip ends); longer gaps held at rest",
        "gaps": [g.as_dict() for g in gaps],
        "long_gaps": long_gaps,
        "frames_detected": int(ok.sum()),
        "frames_without_face": int((~ok).sum()),
    }
    if long_gaps and not quiet:
        ranges = ", ".join(f"{g['start_s']:.2f}-{g['end_s']:.2f} s" for g in long_gaps)
        print(f"{path}: {len(long_gaps)} long gap(s) without a face, held at rest: {ranges}", file=sys.stderr)
    return BlendshapeTrack(
        np.clip(filled[:, :_N], 0.0, 1.0), filled[:, _N : _N + 3], fps, np.clip(filled[:, _N + 3], 0.0, 1.0), meta
    )
