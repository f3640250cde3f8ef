"""Temporal smoothing of blendshape tracks: the paper's centred Gaussian (offline) and a causal kernel (live)."""

from singingbot.smoothing.causal import (
    DEFAULT_TIME_CONSTANTS_S,
    CausalSmoother,
    causal_smooth_track,
    delay_s,
)
from singingbot.smoothing.gaussian import DEFAULT_SIGMAS_S, gaussian_smooth, smooth_track

__all__ = [
    "DEFAULT_SIGMAS_S",
    "DEFAULT_TIME_CONSTANTS_S",
    "CausalSmoother",
    "causal_smooth_track",
    "delay_s",
    "gaussian_smooth",
    "smooth_track",
]
