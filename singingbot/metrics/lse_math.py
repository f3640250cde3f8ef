"""LSE-D, LSE-C and the AV offset from SyncNet embeddings: the arithmetic of syncnet_python's ``evaluate``.

Given per-window video and audio embeddings (window i = video frames i..i+4 and the MFCC frames of the same
0.2 s), the distance table is ``dists[i, j] = || v_i - a_(i + j - vshift) + eps ||_2`` for ``j = 0..2*vshift``
with the audio embeddings zero-padded by ``vshift`` rows on both ends and ``eps = 1e-6`` (PyTorch's
``pairwise_distance``). Then, with ``mdist[j]`` the mean of column ``j`` over windows:

- LSE-D = ``min(mdist)`` (lower is better);
- LSE-C = ``median(mdist) - min(mdist)`` (higher is better; the lower median, as ``torch.median``);
- AV offset = ``vshift - argmin(mdist)`` video frames.

Sign of the offset: video window i matches audio window ``i - av_offset``; delaying the audio by k frames
(audio events come k frames later) gives ``av_offset = -k``.
This module needs only NumPy; the network lives in :mod:`singingbot.metrics.syncnet_model`.
"""

from dataclasses import dataclass

import numpy as np

VSHIFT = 15
"""Offsets searched: -15..+15 video frames (the standard evaluation's ``--vshift 15``)."""
PAIRWISE_EPS = 1e-6
"""Added to the difference before the norm, as ``torch.nn.functional.pairwise_distance`` does."""


@dataclass(frozen=True)
class LseScores:
    """Lip-sync error scores of one clip.

    Attributes
    ----------
    lse_d : float
        Minimum over offsets of the mean embedding distance.
    lse_c : float
        Median minus minimum of the mean distances over offsets.
    av_offset : int
        Offset (video frames at 25 fps) at the minimum; see the module docstring for its sign.
    mean_distances : np.ndarray, shape (2 * vshift + 1,)
        Mean distance per offset index ``j`` (offset ``vshift - j``).
    n_windows : int
        Number of 5-frame windows averaged.
    """

    lse_d: float
    lse_c: float
    av_offset: int
    mean_distances: np.ndarray
    n_windows: int


def offset_distances(video_emb: np.ndarray, audio_emb: np.ndarray, *, vshift: int = VSHIFT) -> np.ndarray:
    """The distance table of syncnet_python's ``calc_pdist``.

    Parameters
    ----------
    video_emb, audio_emb : np.ndarray, shape (N, D)
        Embeddings of the same N windows.
    vshift : int
        Largest offset searched, in video frames.

    Returns
    -------
    np.ndarray, shape (N, 2 * vshift + 1), float64
    """
    video_emb = np.asarray(video_emb, dtype=np.float64)
    audio_emb = np.asarray(audio_emb, dtype=np.float64)
    if video_emb.ndim != 2 or video_emb.shape != audio_emb.shape:
        raise ValueError(f"embeddings must both be (N, D), got {video_emb.shape} and {audio_emb.shape}")
    n, d = video_emb.shape
    padded = np.zeros((n + 2 * vshift, d))
    padded[vshift : vshift + n] = audio_emb
    win = 2 * vshift + 1
    out = np.empty((n, win))
    for j in range(win):
        out[:, j] = np.linalg.norm(video_emb - padded[j : j + n] + PAIRWISE_EPS, axis=1)
    return out


def lse_from_distances(dists: np.ndarray, *, vshift: int = VSHIFT) -> LseScores:
    """LSE-D, LSE-C and AV offset from a ``(N, 2 * vshift + 1)`` distance table (see module docstring)."""
    dists = np.asarray(dists, dtype=np.float64)
    if dists.ndim != 2 or dists.shape[1] != 2 * vshift + 1 or dists.shape[0] == 0:
        raise ValueError(f"distance table must be (N >= 1, {2 * vshift + 1}), got {dists.shape}")
    mdist = dists.mean(axis=0)
    idx = int(np.argmin(mdist))
    minval = float(mdist[idx])
    median = float(np.sort(mdist)[(mdist.size - 1) // 2])
    return LseScores(minval, median - minval, vshift - idx, mdist, dists.shape[0])


def lse_scores(video_emb: np.ndarray, audio_emb: np.ndarray, *, vshift: int = VSHIFT) -> LseScores:
    """:func:`offset_distances` then :func:`lse_from_distances`."""
    return lse_from_distances(offset_distances(video_emb, audio_emb, vshift=vshift), vshift=vshift)
