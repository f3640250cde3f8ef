"""Per-clip metric values out of ``EvalResult.to_dict()`` results, and their mean +- std per method.

The columns are the registered metrics' (:func:`singingbot.metrics.registry.table_columns`).

Statistics: mean and *sample* standard deviation (``ddof=1``) over the clips where the metric is defined;
with one defined clip the std is ``None``; with none the metric is unavailable and carries the eval's reason.
"""

from collections.abc import Sequence

import numpy as np

from singingbot.metrics.metric import Column
from singingbot.metrics.registry import table_columns


def extract(result: dict, *, metrics: Sequence[Column] | None = None) -> dict[str, float | None]:
    """``{column key: value}`` of one eval dict (default: every registered metric's columns); non-finite or
    missing values are None."""
    out: dict[str, float | None] = {}
    for m in table_columns() if metrics is None else metrics:
        v = m.value(result)
        out[m.key] = float(v) if v is not None and np.isfinite(float(v)) else None
    return out


def stat(values: Sequence[float | None]) -> dict[str, float | int | None]:
    """``{"mean", "std", "n"}`` of the defined values (sample std, None for n < 2; mean None for n = 0)."""
    x = np.array([v for v in values if v is not None], dtype=np.float64)
    n = int(x.size)
    return {
        "mean": float(x.mean()) if n else None,
        "std": float(x.std(ddof=1)) if n > 1 else None,
        "n": n,
    }


def summarize_row(
    label: str,
    results: Sequence[dict],
    *,
    status: str = "",
    paper: dict[str, float] | None = None,
    metrics: Sequence[Column] | None = None,
) -> dict:
    """Aggregate one method's per-clip eval dicts.

    Parameters
    ----------
    label : str
        Row label (e.g. ``"RT"``).
    results : sequence of dict
        ``EvalResult.to_dict()`` per clip (may be empty when ``status`` says why).
    status : str
        Non-empty when the whole row could not run (e.g. ``"needs avatar videos"``).
    paper : dict, optional
        The paper's figures for this row, ``{metric key: value}``.
    metrics : sequence of Column, optional
        Columns (default: every registered metric's, :func:`singingbot.metrics.registry.table_columns`).

    Returns
    -------
    dict
        ``{"label", "status", "n_clips", "paper", "metrics": {key: {"mean", "std", "n", "reason"}}}``;
        ``reason`` is the first non-empty reason among clips where the value is missing ("" if none).
    """
    cells: dict[str, dict] = {}
    for m in table_columns() if metrics is None else metrics:
        values = [extract(r, metrics=(m,))[m.key] for r in results]
        cell = stat(values)
        reasons = [m.reason(r) for r, v in zip(results, values, strict=True) if v is None]
        cell["reason"] = next((r for r in reasons if r), "")
        cells[m.key] = cell
    return {
        "label": label,
        "status": status,
        "n_clips": len(results),
        "paper": dict(paper or {}),
        "metrics": cells,
    }


def va_centroid(results: Sequence[dict]) -> dict[str, float | int | None]:
    """Mean valence and arousal over clips of each clip's centroid of ``edr_va_points`` (all frames).

    Returns ``{"valence", "valence_std", "arousal", "arousal_std", "n"}`` (sample std; None when undefined).
    """
    cents = []
    for r in results:
        pts = np.asarray(r.get("edr_va_points") or [], dtype=np.float64).reshape(-1, 2)
        pts = pts[np.isfinite(pts).all(axis=1)]
        if len(pts):
            cents.append(pts.mean(axis=0))
    v, a = stat([c[0] for c in cents]), stat([c[1] for c in cents])
    return {"valence": v["mean"], "valence_std": v["std"], "arousal": a["mean"], "arousal_std": a["std"], "n": v["n"]}
