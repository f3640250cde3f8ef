"""Table II and its tests: mean ± std per method and criterion, Friedman per criterion, Wilcoxon + Holm pairs.

The tests treat participants as blocks: each participant's mean rating per method (over that method's
questions) is one observation, so Friedman compares k related samples and Wilcoxon signed-rank compares
two methods within participants. Holm's step-down correction is applied to each criterion's pairs.
"""

import itertools
import math
import warnings

import numpy as np
from scipy import stats as sps

from singingbot.study.ratings import Ratings

CRITERIA: tuple[str, ...] = ("realism", "resonance", "lipsync")
CRITERION_TITLES: dict[str, str] = {"realism": "Realism", "resonance": "Resonance", "lipsync": "Lip-sync"}
"""Each criterion's name in tables and plot titles."""


def _finite_or_none(x: float) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


def table2(ratings: Ratings) -> dict[str, dict[str, dict[str, float | int | None]]]:
    """``{method: {criterion: {"mean", "std", "n"}}}`` over every rating (std with ddof=1; None when n < 2)."""
    out: dict[str, dict[str, dict]] = {}
    for method in ratings.methods:
        rows = [r for r in ratings.rows if r.method == method]
        out[method] = {}
        for c in CRITERIA:
            values = np.array([getattr(r, c) for r in rows], dtype=float)
            std = float(np.std(values, ddof=1)) if len(values) > 1 else None
            out[method][c] = {"mean": float(values.mean()), "std": std, "n": int(len(values))}
    return out


def participant_means(ratings: Ratings, criterion: str) -> np.ndarray:
    """(participants, methods) mean rating of each participant for each method; NaN where a method is absent."""
    index_p = {p: i for i, p in enumerate(ratings.participants)}
    index_m = {m: j for j, m in enumerate(ratings.methods)}
    total = np.zeros((len(index_p), len(index_m)))
    count = np.zeros_like(total)
    for r in ratings.rows:
        i, j = index_p[r.participant], index_m[r.method]
        total[i, j] += getattr(r, criterion)
        count[i, j] += 1
    with np.errstate(invalid="ignore", divide="ignore"):
        return total / count


def holm(pvalues: list[float]) -> list[float]:
    """Holm-Bonferroni adjusted p-values (same order as given): step-down ``max_{j<=i} (m - j) p_(j)``, capped at 1."""
    m = len(pvalues)
    order = sorted(range(m), key=lambda i: pvalues[i])
    adjusted = [0.0] * m
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * pvalues[i]))
        adjusted[i] = running
    return adjusted


def criterion_tests(ratings: Ratings) -> dict[str, dict]:
    """Per criterion: ``{"friedman": {"statistic", "p"}, "pairs": [{"a", "b", "statistic", "p", "p_holm", "n"}]}``.

    Friedman needs at least 3 methods and 2 complete participants (else statistic and p are None with a
    ``"reason"``); participants lacking a method are left out of the tests that need it.
    """
    out = {}
    for c in CRITERIA:
        means = participant_means(ratings, c)
        full = means[np.isfinite(means).all(axis=1)]
        if len(ratings.methods) < 3 or len(full) < 2:
            friedman = {"statistic": None, "p": None, "reason": "needs at least 3 methods and 2 participants"}
        else:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                res = sps.friedmanchisquare(*full.T)
            friedman = {"statistic": _finite_or_none(res.statistic), "p": _finite_or_none(res.pvalue)}
            if friedman["statistic"] is None:
                friedman["reason"] = "every participant gave all methods the same rating"
        pairs = []
        for (ia, a), (ib, b) in itertools.combinations(enumerate(ratings.methods), 2):
            both = np.isfinite(means[:, ia]) & np.isfinite(means[:, ib])
            x, y = means[both, ia], means[both, ib]
            pair = {"a": a, "b": b, "statistic": None, "p": None, "p_holm": None, "n": int(both.sum())}
            if len(x) and np.any(x != y):
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", RuntimeWarning)
                    res = sps.wilcoxon(x, y)
                pair["statistic"], pair["p"] = _finite_or_none(res.statistic), _finite_or_none(res.pvalue)
            pairs.append(pair)
        tested = [i for i, p in enumerate(pairs) if p["p"] is not None]
        for i, adj in zip(tested, holm([pairs[i]["p"] for i in tested]), strict=True):
            pairs[i]["p_holm"] = adj
        out[c] = {"friedman": friedman, "pairs": pairs}
    return out
