"""Per-clip metric values out of ``EvalResult.to_dict()`` results, and their mean +- std per method.

Statistics: mean and *sample* standard deviation (``ddof=1``) over the clips where the metric is defined;
with one defined clip the std is ``None``; with none the metric is unavailable and carries the eval's reason.
"""

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np


def _get(*keys: str) -> Callable[[dict], Any]:
    def read(d: dict) -> Any:
        for k in keys:
            if not isinstance(d, dict):
                return None
            d = d.get(k)
        return d

    return read


def _sync_reason(d: dict) -> str:
    sync = d.get("envelope_sync") or {}
    return str(sync.get("reason") or d.get("envelope_sync_reason") or "")


@dataclass(frozen=True)
class Metric:
    """One column of the tables.

    Attributes
    ----------
    key : str
        Name in the JSON output.
    label : str
        Column header.
    value : callable
        eval dict -> float or None.
    reason : callable
        eval dict -> why the value is None ("" when unknown).
    higher_is_better : bool or None
        Direction for the ordering check; None: not ranked (e.g. an offset).
    decimals : int
        Digits printed.
    sync : bool
        A lip-sync metric (the paper's claim "RT worst on sync" is checked on these).
    """

    key: str
    label: str
    value: Callable[[dict], Any]
    reason: Callable[[dict], str]
    higher_is_better: bool | None
    decimals: int
    sync: bool = False


METRICS: tuple[Metric, ...] = (
    Metric("lse_d", "LSE-D", _get("lse_d"), lambda d: str(d.get("lse_reason") or ""), False, 3, True),
    Metric("lse_c", "LSE-C", _get("lse_c"), lambda d: str(d.get("lse_reason") or ""), True, 3, True),
    Metric("sync_r0", "env-sync r@0", _get("envelope_sync", "correlation_at_zero"), _sync_reason, True, 3, True),
    Metric("sync_best", "env-sync best r", _get("envelope_sync", "correlation"), _sync_reason, True, 3, True),
    Metric("sync_offset", "best offset (frames)", _get("envelope_sync", "offset_frames"), _sync_reason, None, 1),
    Metric("edr", "EDR", _get("edr"), lambda d: str(d.get("edr_reason") or ""), True, 4),
    Metric(
        "fidelity",
        "fidelity mean r",
        _get("fidelity", "mean_r"),
        lambda d: str(d.get("fidelity_reason") or ""),
        True,
        3,
    ),
)
METRIC_INDEX: dict[str, Metric] = {m.key: m for m in METRICS}


def extract(result: dict, metrics: Sequence[Metric] = METRICS) -> dict[str, float | None]:
    """``{metric key: value}`` of one eval dict; non-finite or missing values are None."""
    out: dict[str, float | None] = {}
    for m in metrics:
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
    status: str = "",
    paper: dict[str, float] | None = None,
    metrics: Sequence[Metric] = METRICS,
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

    Returns
    -------
    dict
        ``{"label", "status", "n_clips", "paper", "metrics": {key: {"mean", "std", "n", "reason"}}}``;
        ``reason`` is the first non-empty reason among clips where the value is missing ("" if none).
    """
    cells: dict[str, dict] = {}
    for m in metrics:
        values = [extract(r, (m,))[m.key] for r in results]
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
