"""Emotion Dynamic Range (EDR): area of the convex hull of per-frame (valence, arousal) points.

Rule (the paper removes "the top 5% of outliers" without saying how; this is the rule used here):
the ``floor(0.05 * n)`` points farthest (Euclidean) from the coordinate-wise median (median valence,
median arousal) are dropped (ties: the later frame goes first), then the area of the convex hull of the
rest is computed with ``scipy.spatial.ConvexHull`` (its ``volume`` in 2-D). Fewer than 3 remaining points,
or points that are all collinear or equal, span no area: EDR = 0.
Valence and arousal are in [-1, 1], so EDR is in [0, 4].
"""

from dataclasses import dataclass

import numpy as np
from scipy.spatial import ConvexHull, QhullError

OUTLIER_FRACTION = 0.05


@dataclass(frozen=True)
class EdrResult:
    """EDR of one point set.

    Attributes
    ----------
    area : float
        Hull area of the kept points (valence x arousal units).
    kept : np.ndarray, shape (m, 2)
    outliers : np.ndarray, shape (k, 2)
    hull : np.ndarray, shape (h, 2)
        Hull vertices in counter-clockwise order (empty when the area is 0).
    """

    area: float
    kept: np.ndarray
    outliers: np.ndarray
    hull: np.ndarray


def split_outliers(points: np.ndarray, *, fraction: float = OUTLIER_FRACTION) -> tuple[np.ndarray, np.ndarray]:
    """``(kept, outliers)``: the ``floor(fraction * n)`` points farthest from the median are outliers."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    points = points[np.isfinite(points).all(axis=1)]
    k = int(np.floor(fraction * len(points) + 1e-9))
    if k == 0:
        return points, points[:0]
    dist = np.linalg.norm(points - np.median(points, axis=0), axis=1)
    order = np.lexsort((-np.arange(len(points)), -dist))  # farthest first; ties: later index first
    out = np.zeros(len(points), dtype=bool)
    out[order[:k]] = True
    return points[~out], points[out]


def hull_area(points: np.ndarray) -> tuple[float, np.ndarray]:
    """``(area, hull_vertices)`` of a 2-D point set; ``(0.0, empty)`` for < 3 points or a degenerate set."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(points) < 3 or np.linalg.matrix_rank(points - points.mean(axis=0), tol=1e-12) < 2:
        return 0.0, points[:0]
    try:
        hull = ConvexHull(points)
    except QhullError:
        return 0.0, points[:0]
    return float(hull.volume), points[hull.vertices]


def emotion_dynamic_range(points: np.ndarray, *, fraction: float = OUTLIER_FRACTION) -> EdrResult:
    """EDR of per-frame (valence, arousal) points, shape (n, 2); non-finite rows are ignored."""
    kept, outliers = split_outliers(points, fraction=fraction)
    area, hull = hull_area(kept)
    return EdrResult(area, kept, outliers, hull)
