"""Causal smoothing of blendshape frames for live sources: a one-sided exponential kernel per channel group.

A live source cannot wait for future frames, so the centred Gaussian of :mod:`singingbot.smoothing.gaussian`
does not apply. Each channel is instead filtered by the one-sided (causal) exponential kernel

    ``h[k] = (1 - a) * a**k`` for ``k >= 0`` (0 for ``k < 0``),  ``a = exp(-1 / (tau * fps))``,

i.e. the recursion ``y[t] = a * y[t - 1] + (1 - a) * x[t]``, started at ``y[0] = x[0]`` (a held expression
at the start is not pulled toward 0). ``tau`` is the **time constant in seconds** per channel group, so a
setting means the same at 25 and 30 fps. The kernel sums to 1 (a constant passes unchanged) and is
non-negative (weights in [0, 1] stay in [0, 1]); no output depends on a later input.

Delay. The kernel's centroid ``sum k h[k] = a / (1 - a)`` frames is its group delay at low frequency: a
ramp ``x[t] = t`` comes out as ``y[t] = t - a / (1 - a)`` once the start has decayed, and slow motion is
late by the same amount. In seconds (:func:`delay_s`)::

    delay = a / ((1 - a) * fps)  ~=  tau - 1 / (2 * fps)    (for tau * fps >> 1)

Default time constants (``DEFAULT_TIME_CONSTANTS_S``) and their delays at 30 fps:

======== ======= ============ ===========================================================
group    tau (s) delay (ms)   why
======== ======= ============ ===========================================================
mouth    0.02    7.8          sung syllables at 6-8 Hz; 8 Hz keeps 78 % of its amplitude
eyelids  0.01    1.2          a blink lasts 100-150 ms and must survive
gaze     0.04    26           saccades are fast, but gaze jitter looks nervous
brows    0.06    45           emotion changes slowly; detector noise is large
cheeks   0.05    35           as brows
tongue   0.02    7.8          as the mouth (unmapped on Hobbs)
head     0.10    84           head motion is slow, the pose estimate jitters, neck servos are slowest
======== ======= ============ ===========================================================

(``cheeks`` is the ``cheeks_nose`` group, ``head`` the ``head_pose`` group.) The gain at frequency ``f`` is
``(1 - a) / |1 - a exp(-2 pi i f / fps)|``. :class:`CausalSmoother` filters one frame at a time (a live
loop); :func:`causal_smooth_track` filters a whole track; both give the same numbers.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from singingbot.errors import ConfigError
from singingbot.smoothing.gaussian import DEFAULT_SIGMAS_S, HEAD_POSE_GROUP
from singingbot.tracks.blendshape_track import BlendshapeTrack
from singingbot.vocabulary import ARKIT_INDEX, ARKIT_NAMES, BLENDSHAPE_GROUPS

DEFAULT_TIME_CONSTANTS_S: dict[str, float] = dict(DEFAULT_SIGMAS_S)
"""Time constant ``tau`` in seconds of each channel group's exponential kernel (see the module docstring): the
same per-group time scale as the offline Gaussian's sigma."""

_N_WEIGHTS = len(ARKIT_NAMES)


def resolve_time_constants(time_constants: Mapping[str, float] | None) -> dict[str, float]:
    """Merge user time constants (seconds) into the defaults; unknown groups or negative values raise ConfigError."""
    merged = dict(DEFAULT_TIME_CONSTANTS_S)
    for group, value in (time_constants or {}).items():
        if group not in merged:
            raise ConfigError(f"causal smoothing: unknown channel group '{group}'; expected one of {', '.join(merged)}")
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value >= 0:
            raise ConfigError(
                f"causal smoothing: group '{group}': expected a time constant in seconds >= 0, got {value!r}"
            )
        merged[group] = float(value)
    return merged


def decay_factor(tau_s: float, fps: float) -> float:
    """The kernel's ratio ``a = exp(-1 / (tau * fps))`` in [0, 1); 0 (no smoothing) for ``tau = 0``."""
    if not fps > 0:
        raise ValueError(f"fps must be positive, got {fps}")
    return 0.0 if tau_s <= 0 else float(np.exp(-1.0 / (tau_s * fps)))


def delay_s(tau_s: float, fps: float) -> float:
    """Group delay in seconds of the kernel with time constant ``tau_s`` at ``fps``: ``a / ((1 - a) fps)``."""
    a = decay_factor(tau_s, fps)
    return a / ((1.0 - a) * fps)


def _column_taus(taus: Mapping[str, float]) -> np.ndarray:
    """Per-column time constants (s) for the 52 weights followed by the 3 head-pose angles, shape (55,)."""
    out = np.empty(_N_WEIGHTS + 3)
    for group, names in BLENDSHAPE_GROUPS.items():
        out[[ARKIT_INDEX[n] for n in names]] = taus[group]
    out[_N_WEIGHTS:] = taus[HEAD_POSE_GROUP]
    return out


def _column_factors(taus: Mapping[str, float], fps: float) -> np.ndarray:
    """Per-column decay factors for the 52 weights followed by the 3 head-pose angles, shape (55,)."""
    return np.array([decay_factor(float(tau), fps) for tau in _column_taus(taus)])


class CausalSmoother:
    """Streaming causal smoother: feed one frame at a time, get the smoothed frame back.

    Parameters
    ----------
    fps : float
        Frame rate the frames arrive at (frame ``t`` is ``t / fps`` seconds after the first).
    time_constants : mapping of group name -> tau in seconds, optional
        Overrides for :data:`DEFAULT_TIME_CONSTANTS_S`.
    """

    def __init__(self, fps: float, *, time_constants: Mapping[str, float] | None = None):
        self.fps = float(fps)
        self.time_constants = resolve_time_constants(time_constants)
        self._taus = _column_taus(self.time_constants)
        self._a = _column_factors(self.time_constants, self.fps)
        self._state: np.ndarray | None = None

    @property
    def delays_s(self) -> dict[str, float]:
        """Group delay in seconds of each channel group (see :func:`delay_s`)."""
        return {g: delay_s(tau, self.fps) for g, tau in self.time_constants.items()}

    def _ratio(self, dt_s: float) -> np.ndarray:
        if not dt_s > 0:
            raise ValueError(f"dt_s must be positive, got {dt_s}")
        with np.errstate(divide="ignore"):
            return np.where(self._taus > 0, np.exp(-dt_s / np.where(self._taus > 0, self._taus, 1.0)), 0.0)

    def reset(self) -> None:
        """Forget the past: the next frame is passed through unchanged."""
        self._state = None

    def step(
        self, weights: np.ndarray, head_pose: np.ndarray, *, dt_s: float | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Smooth one frame.

        Parameters
        ----------
        weights : np.ndarray, shape (52,), in [0, 1]
        head_pose : np.ndarray, shape (3,), radians
        dt_s : float, optional
            Seconds since the previous frame, when frames are not evenly spaced (a live loop that
            dropped frames): the kernel's ratio becomes ``exp(-dt / tau)``, the same continuous-time
            filter. Default ``1 / fps``.

        Returns
        -------
        (weights (52,), head_pose (3,)): the smoothed frame; new arrays.
        """
        x = np.concatenate([np.asarray(weights, dtype=np.float64), np.asarray(head_pose, dtype=np.float64)])
        if x.shape != (_N_WEIGHTS + 3,):
            raise ValueError(f"expected 52 weights and 3 head-pose angles, got {x.shape[0]} values")
        if self._state is None:
            self._state = x
        else:
            a = self._a if dt_s is None else self._ratio(dt_s)
            self._state = a * self._state + (1.0 - a) * x
        return np.clip(self._state[:_N_WEIGHTS], 0.0, 1.0), self._state[_N_WEIGHTS:].copy()


def causal_smooth(values: np.ndarray, a: float) -> np.ndarray:
    """Exponential causal filter along axis 0 with ratio ``a`` in [0, 1), started at the first row.

    Parameters
    ----------
    values : np.ndarray, shape (T,) or (T, C)
    a : float
        :func:`decay_factor`; 0 returns a copy.

    Returns
    -------
    np.ndarray, same shape: ``y[0] = x[0]``, ``y[t] = a y[t-1] + (1 - a) x[t]``.
    """
    values = np.asarray(values, dtype=np.float64)
    if not 0 <= a < 1:
        raise ValueError(f"decay factor must be in [0, 1), got {a}")
    if a == 0 or values.shape[0] < 2:
        return values.copy()
    # zi = a * x[0] makes y[0] = (1 - a) x[0] + a x[0] = x[0], the streaming form's start.
    from scipy.signal import lfilter  # imported here: scipy.signal costs ~1-4 s of start-up

    zi = a * values[:1]
    out, _ = lfilter([1.0 - a], [1.0, -a], values, axis=0, zi=zi)
    return out


def causal_smooth_track(track: BlendshapeTrack, time_constants: Mapping[str, float] | None = None) -> BlendshapeTrack:
    """Return a causally smoothed copy of ``track`` (equal to feeding it frame by frame to :class:`CausalSmoother`)."""
    taus = resolve_time_constants(time_constants)
    a = _column_factors(taus, track.fps)
    data = np.hstack([track.weights, track.head_pose])
    out = np.empty_like(data)
    for value in np.unique(a):
        cols = np.flatnonzero(a == value)
        out[:, cols] = causal_smooth(data[:, cols], float(value))
    meta = dict(track.metadata, causal_time_constants_s=taus)
    return BlendshapeTrack(
        np.clip(out[:, :_N_WEIGHTS], 0.0, 1.0), out[:, _N_WEIGHTS:], track.fps, track.confidence, meta
    )
