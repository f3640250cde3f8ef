"""Temporal smoothing of blendshape tracks (the paper's Gaussian post-processing)."""

from singingbot.smoothing.gaussian import DEFAULT_SIGMAS_S, gaussian_smooth, smooth_track

__all__ = ["DEFAULT_SIGMAS_S", "gaussian_smooth", "smooth_track"]
