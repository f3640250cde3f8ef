"""Closed-loop retargeting fidelity: blendshapes perceived on the robot video vs the driving track.

The driving :class:`~singingbot.tracks.BlendshapeTrack` is resampled to the video's frame rate; for each
channel in :data:`FIDELITY_CHANNELS` the Pearson r of ``perceived[t]`` with ``driving[t - lag]`` is computed
for ``lag = -15 .. +15`` frames and the best r is reported with its lag (a positive lag means the robot
follows the command that many frames late: its latency). A channel whose driving or perceived series has no
variance has an undefined r (None, with the reason), never 0; the mean is over defined channels only.
Frames where no face was found are skipped pairwise.
"""

from dataclasses import dataclass, field

import numpy as np

from singingbot.metrics.envelope_sync_math import lagged_correlations
from singingbot.tracks import BlendshapeTrack
from singingbot.vocabulary import ARKIT_INDEX

FIDELITY_CHANNELS: tuple[str, ...] = (
    "jawOpen",
    "mouthFunnel",
    "mouthPucker",
    "mouthSmileLeft",
    "mouthSmileRight",
    "mouthStretchLeft",
    "mouthStretchRight",
    "eyeBlinkLeft",
    "eyeBlinkRight",
    "browInnerUp",
    "browOuterUpLeft",
    "browOuterUpRight",
    "browDownLeft",
    "browDownRight",
)
MAX_LAG = 15
MIN_STD = 1e-4
"""A series with a standard deviation below this (blendshape weight units) counts as constant."""


@dataclass(frozen=True)
class ChannelFidelity:
    """One channel: best r (None if undefined), its lag in video frames, and why it is undefined."""

    r: float | None
    lag: int | None
    reason: str = ""


@dataclass(frozen=True)
class Fidelity:
    """Per-channel fidelity and the mean over defined channels.

    Attributes
    ----------
    channels : dict[str, ChannelFidelity]
    mean_r : float or None
    fps : float
        Frame rate of the comparison (the video's).
    n_frames : int
        Frames compared (the shorter of the two series).
    """

    channels: dict[str, ChannelFidelity] = field(default_factory=dict)
    mean_r: float | None = None
    fps: float = 0.0
    n_frames: int = 0


def channel_fidelity(perceived: np.ndarray, driving: np.ndarray, max_lag: int = MAX_LAG) -> ChannelFidelity:
    """Best-lag Pearson r of one perceived series (NaN = no face) against its driving series."""
    n = min(len(perceived), len(driving))
    perceived, driving = np.asarray(perceived[:n], dtype=np.float64), np.asarray(driving[:n], dtype=np.float64)
    if n < 3 or np.isfinite(perceived).sum() < 3:
        return ChannelFidelity(None, None, "fewer than 3 frames with a face")
    if np.std(driving) < MIN_STD:
        return ChannelFidelity(None, None, "the driving track does not move this channel")
    if np.nanstd(perceived) < MIN_STD:
        return ChannelFidelity(None, None, "the channel never changes on the video")
    corr = lagged_correlations(perceived, driving, max_lag)
    if not np.isfinite(corr).any():
        return ChannelFidelity(None, None, "no lag leaves a series with variance")
    best = int(np.nanargmax(corr))
    return ChannelFidelity(float(corr[best]), best - max_lag)


def retargeting_fidelity(
    perceived: np.ndarray, video_fps: float, driving: BlendshapeTrack, channels: tuple[str, ...] = FIDELITY_CHANNELS
) -> Fidelity:
    """Fidelity of every channel.

    Parameters
    ----------
    perceived : np.ndarray, shape (T, 52)
        Extractor weights per video frame (ARKit order), NaN rows where no face was found.
    video_fps : float
    driving : BlendshapeTrack
        The track that drove the robot; resampled to ``video_fps``.
    """
    drive = driving.resampled(video_fps).weights
    n = min(len(perceived), len(drive))
    out = {name: channel_fidelity(perceived[:n, ARKIT_INDEX[name]], drive[:n, ARKIT_INDEX[name]]) for name in channels}
    defined = [c.r for c in out.values() if c.r is not None]
    return Fidelity(out, float(np.mean(defined)) if defined else None, float(video_fps), n)
