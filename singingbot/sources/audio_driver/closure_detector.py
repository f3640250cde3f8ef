"""Which moments of a song are lip closures (p, b, m), and which are other consonants (t, d, k, g, n, l ...).

**Candidates** (:func:`candidate_dips`) come from two curves, because a closure shows in either:

- the *level* (3-frame mean): a local minimum at least :data:`CANDIDATE_DIP_DB` (4 dB) below the louder-side
  peaks within 200 ms on both sides (the stop gap of p and b), if the spectral shape changes into or out of
  it (the band levels' change over 30 ms spreads by >= :data:`MIN_SHAPE_CHANGE_DB`): a 100-cent vibrato
  ripples the level by 4 dB but moves all bands alike;
- the *oral contrast*: the level of the 515-4600 Hz bands minus that of the 100-390 Hz bands, a minimum at
  least :data:`CONTRAST_DIP_DB` (6 dB) under its peaks on both sides. With the lips (or tongue) shut, sound
  leaves only through the nose or the throat walls: the nasal murmur of m and the voice bar of b keep the
  low band while the formant region drops (Stevens 1998, *Acoustic Phonetics*, MIT Press, ch. 6 and 9;
  Fujimura 1962, "Analysis of nasal consonants", JASA 34:1865). In sung vowels an m often dips the level by
  only 1-3 dB, too little for the level curve, while its contrast drops by 10 dB or more.

Either kind needs singing on both sides (activity > 0.2 within 200 ms) and no frication within 50 ms (share
of power above 4 kHz < :data:`MAX_CLOSURE_HF`: the edge of an s is not a closure); candidates closer than
40 ms are one (the first kept).

The **descriptor** (:func:`descriptors`, :data:`N_DESCRIPTOR` numbers) describes the approach, the closure and
the release: the 16 band levels (:attr:`Features.bands`) 30 ms before, at, 20 ms and 40 ms after the minimum,
minus the surrounding peak level (64); the oral contrast at -60, -30, 0, +30, +60 ms minus its surrounding
peak (5); the level and contrast depths (2); the F2 transitions (4): F2 at the edges of the closure (the
nearest voiced frame within 80 ms before and after) and their change from the vowels further out (80-150 ms),
in kHz, since F2 falls into and rises out of a labial closure and points to ~1.8 kHz for an alveolar
(Delattre, Liberman & Cooper 1955, "Acoustic loci and transitional cues for consonants", JASA 27:769;
Stevens & Blumstein 1978, JASA 64:1358, on the diffuse-falling release spectra of labials); periodicity at
the minimum (a voiced murmur) and the strongest share of power above 4 kHz within 50 ms (a burst) (2).

The **score** is a shrinkage linear discriminant (Fisher's LDA on standardized descriptors, covariance + 0.1 x
identity) fitted by ``benchmarks/fit_closure_detector.py`` on the lip-sync benchmark's training clips; the
weights live in the generated module :mod:`.closure_model` beside this file. Score > 0 means "sounds bilabial".
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.ndimage import maximum_filter1d, uniform_filter1d

from singingbot.sources.audio_driver.features import FRAME_RATE, Features

CANDIDATE_DIP_DB = 4.0
"""Least depth of a level dip under the peaks on both sides (dB)."""
CONTRAST_DIP_DB = 6.0
"""Least depth of an oral-contrast dip under its peaks on both sides (dB)."""
MIN_SHAPE_CHANGE_DB = 5.0
"""Least spread over bands of the level change 30 ms into or out of a level dip (dB)."""
MAX_CLOSURE_HF = 0.5
"""Most share of power above 4 kHz within 50 ms of a closure (s, sh reach 0.9; bilabial releases stay under 0.1)."""
LOW_BANDS = slice(0, 5)
"""Bands 100-390 Hz: voicing and nasal murmur."""
ORAL_BANDS = slice(6, 14)
"""Bands 515-4590 Hz: the formants radiated from the open mouth."""
OFFSETS = (-3, 0, 2, 4)
"""Band-profile frames relative to the dip minimum (10 ms frames)."""
CONTRAST_OFFSETS = (-6, -3, 0, 3, 6)
"""Oral-contrast frames relative to the dip minimum."""
N_BANDS = 16
N_DESCRIPTOR = len(OFFSETS) * N_BANDS + len(CONTRAST_OFFSETS) + 2 + 4 + 2
MAX_SPAN_FRAMES = 8
SPAN_FRACTION = 0.2
"""A closure span reaches at most 80 ms either side of its minimum."""
_HALF = int(0.2 * FRAME_RATE)
_MERGE = 4


def _band_level(bands: np.ndarray, sl: slice) -> np.ndarray:
    """Power sum of a slice of band levels, in dB (T,)."""
    b = bands[:, sl].astype(np.float64)
    top = b.max(axis=1, keepdims=True)
    return top[:, 0] + 10 * np.log10(np.sum(10 ** ((b - top) / 10), axis=1))


def oral_contrast(feat: Features) -> np.ndarray:
    """Level of the formant bands minus that of the low bands (dB, (T,)); it drops when the mouth shuts."""
    if feat.n_frames == 0:
        return np.zeros(0)
    return _band_level(feat.bands, ORAL_BANDS) - _band_level(feat.bands, LOW_BANDS)


@dataclass(frozen=True)
class Dips:
    """A curve's 3-frame mean (``smooth``), its local minima (``is_min``), and per frame the lower of the two
    side peaks within 200 ms (``peak``) and the depth under it (``depth``); each (T,)."""

    smooth: np.ndarray
    is_min: np.ndarray
    depth: np.ndarray
    peak: np.ndarray


def lower_side_peak(curve: np.ndarray) -> np.ndarray:
    """Per frame of ``curve`` (T,), the lower of its maxima over the 200 ms up to and the 200 ms from the frame:
    high only where the curve is high on both sides (between two syllables, under a dip's shoulders)."""
    left = maximum_filter1d(curve, size=_HALF + 1, origin=_HALF // 2, mode="nearest")
    right = maximum_filter1d(curve, size=_HALF + 1, origin=-(_HALF // 2), mode="nearest")
    return np.minimum(left, right)


def _dips(curve: np.ndarray) -> Dips:
    smooth = uniform_filter1d(curve, size=3, mode="nearest")
    n = len(smooth)
    peak = lower_side_peak(smooth)
    is_min = np.zeros(n, dtype=bool)
    is_min[1:-1] = (smooth[1:-1] <= smooth[:-2]) & (smooth[1:-1] < smooth[2:])
    return Dips(smooth, is_min, peak - smooth, peak)


@dataclass(frozen=True)
class ClosureCurves:
    """What candidates, spans and descriptors read of a song, computed once (:func:`closure_curves`).

    ``level`` and ``contrast``: the :class:`Dips` of the level and of the oral contrast; ``hiss``: the strongest
    share of power above 4 kHz within 50 ms, (T,).
    """

    level: Dips
    contrast: Dips
    hiss: np.ndarray


def closure_curves(feat: Features) -> ClosureCurves:
    """The level's and the oral contrast's dips and the hiss around each frame of ``feat`` (at least 3 frames)."""
    hiss = maximum_filter1d(np.nan_to_num(feat.hf_ratio), size=11, mode="nearest")
    return ClosureCurves(_dips(feat.level_db), _dips(oral_contrast(feat)), hiss)


def candidate_dips(
    feat: Features, act: np.ndarray, *, curves: ClosureCurves | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Closure candidates: (frame indices, level depth dB, surrounding peak level dB, activity around), each (K,).

    ``curves``: :func:`closure_curves` of ``feat`` when the caller has them (computed here otherwise).
    """
    n = feat.n_frames
    if n < 3:
        empty = np.zeros(0)
        return empty.astype(int), empty, empty, empty
    curves = curves or closure_curves(feat)
    level, contrast = curves.level, curves.contrast
    bands = feat.bands.astype(np.float64)
    before = bands - bands[np.clip(np.arange(n) - 3, 0, n - 1)]
    after = bands - bands[np.clip(np.arange(n) + 3, 0, n - 1)]
    shaped = np.maximum(before.std(axis=1), after.std(axis=1)) >= MIN_SHAPE_CHANGE_DB
    level_dip = level.is_min & (level.depth >= CANDIDATE_DIP_DB) & shaped
    contrast_dip = contrast.is_min & (contrast.depth >= CONTRAST_DIP_DB)
    around = lower_side_peak(act)
    idx = np.flatnonzero((level_dip | contrast_dip) & (around > 0.2) & (curves.hiss < MAX_CLOSURE_HF))
    if len(idx):
        idx = idx[np.concatenate([[True], np.diff(idx) > _MERGE])]
    return idx, level.depth[idx], level.peak[idx], around[idx]


def closure_spans(
    feat: Features, idx: np.ndarray, *, curves: ClosureCurves | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """(first, last) frame of each candidate's closure, (K,) each: the frames around the minimum that stay in
    the lowest :data:`SPAN_FRACTION` of its dip (of the oral contrast or of the level, whichever dips deeper for its threshold),
    at most :data:`MAX_SPAN_FRAMES` on each side. A sung m can hold for 200 ms; the lips stay shut all along.
    ``curves`` as for :func:`candidate_dips`."""
    n = feat.n_frames
    if len(idx) == 0:
        return idx.copy(), idx.copy()
    curves = curves or closure_curves(feat)
    contrast, level = curves.contrast, curves.level
    contrast_deeper = contrast.depth[idx] / CONTRAST_DIP_DB >= level.depth[idx] / CANDIDATE_DIP_DB
    first, last = idx.copy(), idx.copy()
    for k, p in enumerate(idx.tolist()):
        dips = contrast if contrast_deeper[k] else level
        smooth = dips.smooth
        limit = smooth[p] + SPAN_FRACTION * dips.depth[p]
        lo, hi = p, p
        while lo > 0 and p - lo < MAX_SPAN_FRAMES and smooth[lo - 1] < limit:
            lo -= 1
        while hi < n - 1 and hi - p < MAX_SPAN_FRAMES and smooth[hi + 1] < limit:
            hi += 1
        first[k], last[k] = lo, hi
    return first, last


def _nearest_mean(f2: np.ndarray, idx: np.ndarray, lo: int, hi: int) -> np.ndarray:
    """Mean of the finite F2 values in frames ``idx + [lo, hi)`` (NaN if none)."""
    n = len(f2)
    cols = np.clip(idx[:, None] + np.arange(lo, hi)[None, :], 0, n - 1)
    vals = f2[cols]
    ok = np.isfinite(vals)
    with np.errstate(invalid="ignore"):
        return np.where(ok.any(axis=1), np.nansum(vals, axis=1) / np.maximum(ok.sum(axis=1), 1), np.nan)


def descriptors(
    feat: Features, idx: np.ndarray, peak_db: np.ndarray, *, curves: ClosureCurves | None = None
) -> np.ndarray:
    """(K, :data:`N_DESCRIPTOR`) description of each candidate (module docstring), dB, kHz and shares.

    ``curves`` as for :func:`candidate_dips`.
    """
    n = feat.n_frames
    if len(idx) == 0:
        return np.zeros((0, N_DESCRIPTOR))
    curves = curves or closure_curves(feat)
    contrast = curves.contrast
    at = lambda o: np.clip(idx + o, 0, n - 1)  # noqa: E731
    profile = [feat.bands[at(o)].astype(np.float64) - peak_db[:, None] for o in OFFSETS]
    shape = np.stack([contrast.smooth[at(o)] - contrast.peak[idx] for o in CONTRAST_OFFSETS], axis=1)
    f2 = feat.f2 / 1000.0
    edge_in, edge_out = _nearest_mean(f2, idx, -8, -1), _nearest_mean(f2, idx, 2, 9)
    vowel_in, vowel_out = _nearest_mean(f2, idx, -15, -8), _nearest_mean(f2, idx, 9, 16)
    default = 1.5  # kHz: a neutral vowel's F2, where none was measured
    edge_in, edge_out = np.nan_to_num(edge_in, nan=default), np.nan_to_num(edge_out, nan=default)
    trans = np.stack(
        [
            edge_in,
            edge_out,
            edge_in - np.where(np.isfinite(vowel_in), vowel_in, edge_in),
            edge_out - np.where(np.isfinite(vowel_out), vowel_out, edge_out),
        ],
        axis=1,
    )
    voice = np.stack([feat.periodicity[idx], curves.hiss[idx]], axis=1)
    depths = np.stack([curves.level.depth[idx], contrast.depth[idx]], axis=1)
    return np.concatenate([*profile, shape, depths, trans, voice], axis=1)


@lru_cache(maxsize=1)
def load_closure_model() -> dict[str, np.ndarray]:
    """The fitted discriminant: ``mean``, ``scale``, ``weights`` (:data:`N_DESCRIPTOR`,) and ``bias``."""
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
