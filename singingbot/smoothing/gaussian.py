"""Gaussian temporal smoothing of blendshape tracks, with widths in seconds per channel group.

Widths are standard deviations in **seconds**, converted to frames with the track's fps, so a
setting means the same at 25 and 30 fps. Edges are extended by repeating the first/last frame
(``mode="nearest"``), so a held expression at the start or end of a clip is not pulled toward 0.

Defaults (``DEFAULT_SIGMAS_S``) and why:

- ``mouth`` 0.02 s: sung syllables move the lips at up to ~6-8 Hz; a 20 ms Gaussian keeps 60 % of
  an 8 Hz component (gain ``exp(-2 pi^2 sigma^2 f^2)``) while removing MediaPipe's frame-to-frame
  jitter (mostly > 10 Hz).
- ``eyelids`` 0.01 s: a blink lasts 100-150 ms; anything wider would erase it.
- ``gaze`` 0.04 s: saccades are fast, but gaze jitter makes the eyes look nervous.
- ``brows`` 0.06 s and ``cheeks_nose`` 0.05 s: these carry emotion, which changes slowly; their
  detector noise is large relative to their motion.
- ``tongue`` 0.02 s (unmapped on Hobbs, smoothed like the mouth).
- ``head_pose`` 0.10 s: head motion is slow and the pose estimate jitters; the neck motors are the
  heaviest and slowest servos.
"""

from collections.abc import Mapping

import numpy as np
from scipy.ndimage import gaussian_filter1d

from singingbot.errors import ConfigError
from singingbot.tracks.blendshape_track import BlendshapeTrack
from singingbot.vocabulary import ARKIT_INDEX, BLENDSHAPE_GROUPS

HEAD_POSE_GROUP = "head_pose"
DEFAULT_SIGMAS_S: dict[str, float] = {
    "mouth": 0.02,
    "eyelids": 0.01,
    "gaze": 0.04,
    "brows": 0.06,
    "cheeks_nose": 0.05,
    "tongue": 0.02,
    HEAD_POSE_GROUP: 0.10,
}
_GROUP_COLUMNS = {g: np.array([ARKIT_INDEX[n] for n in names]) for g, names in BLENDSHAPE_GROUPS.items()}


def gaussian_smooth(values: np.ndarray, sigma_frames: float) -> np.ndarray:
    """Smooth along axis 0 with a Gaussian of ``sigma_frames`` frames (edges: nearest).

    Parameters
    ----------
    values : np.ndarray, shape (T,) or (T, C)
    sigma_frames : float
        Standard deviation in frames; 0 returns a copy.

    Returns
    -------
    np.ndarray, same shape. A constant signal is returned unchanged (the kernel sums to 1).
    """
    values = np.asarray(values, dtype=np.float64)
    if sigma_frames < 0:
        raise ValueError(f"sigma must be >= 0, got {sigma_frames}")
    if sigma_frames == 0 or values.shape[0] < 2:
        return values.copy()
    # Filtering along a contiguous last axis is ~4x faster than along strided axis 0.
    return gaussian_filter1d(np.ascontiguousarray(values.T), sigma_frames, axis=-1, mode="nearest", truncate=4.0).T


def resolve_sigmas(sigmas: Mapping[str, float] | None) -> dict[str, float]:
    """Merge user sigmas (seconds) into the defaults; unknown groups or negative values raise."""
    merged = dict(DEFAULT_SIGMAS_S)
    for group, value in (sigmas or {}).items():
        if group not in merged:
            raise ConfigError(f"smoothing: unknown channel group '{group}'; expected one of {', '.join(merged)}")
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value >= 0:
            raise ConfigError(f"smoothing: group '{group}': expected a sigma in seconds >= 0, got {value!r}")
        merged[group] = float(value)
    return merged


def smooth_track(track: BlendshapeTrack, sigmas: Mapping[str, float] | None = None) -> BlendshapeTrack:
    """Return a smoothed copy of ``track``.

    Parameters
    ----------
    track : BlendshapeTrack
    sigmas : mapping of group name -> sigma in seconds, optional
        Overrides for :data:`DEFAULT_SIGMAS_S` (groups of :data:`~singingbot.vocabulary.BLENDSHAPE_GROUPS`
        plus ``head_pose``).
    """
    sig = resolve_sigmas(sigmas)
    channels = np.ascontiguousarray(track.weights.T)  # (52, T): one contiguous row per channel
    smoothed = np.empty_like(channels)
    for group, cols in _GROUP_COLUMNS.items():
        sigma = sig[group] * track.fps
        rows = channels[cols]
        smoothed[cols] = gaussian_filter1d(rows, sigma, axis=-1, mode="nearest", truncate=4.0) if sigma > 0 else rows
    weights = smoothed.T
    pose = gaussian_smooth(track.head_pose, sig[HEAD_POSE_GROUP] * track.fps)
    meta = dict(track.metadata, smoothing_sigmas_s=sig)
    # A Gaussian average of values in [0, 1] stays in [0, 1] up to rounding, which the track clips.
    return BlendshapeTrack(weights, pose, track.fps, track.confidence, meta)
