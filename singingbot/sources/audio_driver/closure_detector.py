"""Which level dips are lip closures (p, b, m) and which are other stops or nasals (t, d, k, g, n ...).

A **candidate** is a local minimum of the level (3-frame mean) at least :data:`CANDIDATE_DIP_DB` (4 dB) below the
louder-side peaks within 200 ms on both sides, with singing on both sides and a release (spectral flux >= 2 dB
within 40 ms after it) and a change of spectral shape (the band levels' change over 30 ms spreads by >= 5 dB);
a 100-cent vibrato ripples the level by 4 dB but moves all bands alike; and no frication within 50 ms (share of
power above 4 kHz < 0.5: the edge of an s is not a closure). Its **descriptor** is the 16
band levels (:attr:`Features.bands`) 30 ms before, at, 20 ms after and 40 ms after the minimum, each minus the
surrounding peak level (64 numbers): the approach, the closure murmur and the release. Bilabials differ from
alveolars and velars there by a low, diffuse release and falling formants on the approach (Stevens &
Blumstein 1978, "Invariant cues for place of articulation in stop consonants", JASA 64:1358).

The **score** is a shrinkage linear discriminant (Fisher's LDA on standardized descriptors, covariance + 0.1 x
identity) fitted by ``benchmarks/fit_closure_detector.py`` on a training set of the lip-sync benchmark's
module that is not scored (16 sentences said by three Festival voices, 18 sung songs); no dev or held-out
clip, and not ARCTIC, was used. The weights live in the generated
module :mod:`.closure_model` beside this file. Score > 0 means "sounds bilabial".
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.ndimage import maximum_filter1d, uniform_filter1d

from singingbot.sources.audio_driver.features import FRAME_RATE, Features

CANDIDATE_DIP_DB = 4.0
MIN_RELEASE_FLUX = 2.0
MIN_SHAPE_CHANGE_DB = 5.0
MAX_CLOSURE_HF = 0.5
"""Most share of power above 4 kHz within 50 ms of a closure (s, sh reach 0.9; bilabial releases stay under 0.1)."""
"""Least spread over bands of the level change 30 ms into or out of a dip (dB)."""
"""Least spectral flux (dB, mean over bands) within 40 ms after a dip: a vibrato's 4 dB level ripple has ~0.5."""
OFFSETS = (-3, 0, 2, 4)
"""Descriptor frames relative to the dip minimum (10 ms frames)."""


def candidate_dips(feat: Features, act: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Dip candidates: (frame indices, depth dB, surrounding peak level dB, activity around), each (K,)."""
    level = uniform_filter1d(feat.level_db, size=3, mode="nearest")
    n = len(level)
    if n < 3:
        empty = np.zeros(0)
        return empty.astype(int), empty, empty, empty
    half = int(0.2 * FRAME_RATE)
    left = maximum_filter1d(level, size=half + 1, origin=half // 2, mode="nearest")
    right = maximum_filter1d(level, size=half + 1, origin=-(half // 2), mode="nearest")
    peak = np.minimum(left, right)
    depth = peak - level
    is_min = np.zeros(n, dtype=bool)
    is_min[1:-1] = (level[1:-1] <= level[:-2]) & (level[1:-1] < level[2:])
    around = np.minimum(
        maximum_filter1d(act, size=half + 1, origin=half // 2, mode="nearest"),
        maximum_filter1d(act, size=half + 1, origin=-(half // 2), mode="nearest"),
    )
    # a consonant is released: the spectrum changes within 40 ms after the dip (a vibrato's level ripple does not)
    release = maximum_filter1d(feat.flux, size=4, origin=-2, mode="nearest")
    idx = np.flatnonzero(is_min & (depth >= CANDIDATE_DIP_DB) & (around > 0.2) & (release >= MIN_RELEASE_FLUX))
    # ... and the spectral shape changes (a vibrato lowers all bands alike: band-change spread ~4 dB, consonants >= 6.5)
    bands = feat.bands.astype(np.float64)
    before = bands[idx] - bands[np.clip(idx - 3, 0, n - 1)]
    after = bands[idx] - bands[np.clip(idx + 3, 0, n - 1)]
    idx = idx[np.maximum(before.std(axis=1), after.std(axis=1)) >= MIN_SHAPE_CHANGE_DB]
    # ... and no hiss around it: a dip between a vowel and an s, sh or f is the fricative's edge, not a closure
    hiss = maximum_filter1d(np.nan_to_num(feat.hf_ratio), size=11, mode="nearest")
    idx = idx[hiss[idx] < MAX_CLOSURE_HF]
    return idx, depth[idx], peak[idx], around[idx]


def descriptors(feat: Features, idx: np.ndarray, peak_db: np.ndarray) -> np.ndarray:
    """(K, 64) band levels around each dip, relative to its surrounding peak level (dB)."""
    n = feat.n_frames
    if len(idx) == 0:
        return np.zeros((0, len(OFFSETS) * feat.bands.shape[1]))
    parts = [feat.bands[np.clip(idx + o, 0, n - 1)].astype(np.float64) - peak_db[:, None] for o in OFFSETS]
    return np.concatenate(parts, axis=1)


@lru_cache(maxsize=1)
def load_closure_model() -> dict[str, np.ndarray]:
    """The fitted discriminant: ``mean``, ``scale``, ``weights`` (64,) and ``bias``."""
    import singingbot.sources.audio_driver.closure_model as raw

    return {k: np.asarray(getattr(raw, k.upper()), dtype=np.float64) for k in ("mean", "scale", "weights", "bias")}


def bilabial_scores(x: np.ndarray) -> np.ndarray:
    """Discriminant score per descriptor row (> 0: bilabial-like)."""
    m = load_closure_model()
    return ((x - m["mean"]) / m["scale"]) @ m["weights"] + float(m["bias"])


def fit_discriminant(x: np.ndarray, is_bilabial: np.ndarray, *, shrinkage: float = 0.1) -> dict[str, list]:
    """Shrinkage LDA on standardized descriptors; returns lists ``mean``, ``scale``, ``weights`` and ``bias``."""
    y = np.asarray(is_bilabial, bool)
    mean, scale = x.mean(axis=0), x.std(axis=0) + 1e-6
    z = (x - mean) / scale
    m1, m0 = z[y].mean(axis=0), z[~y].mean(axis=0)
    cov = np.cov(z.T) + shrinkage * np.eye(z.shape[1])
    w = np.linalg.solve(cov, m1 - m0)
    b = -0.5 * float((m1 + m0) @ w)
    return {"mean": mean.tolist(), "scale": scale.tolist(), "weights": w.tolist(), "bias": b}
