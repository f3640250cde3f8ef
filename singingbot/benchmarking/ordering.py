"""The paper's ordering claims, checked per metric on aggregated rows (:func:`summarize_row` output).

Claims: (1) Ours beats every baseline on each sync metric and on EDR; (2) RT is the worst of all rows on
each sync metric. Comparisons use the means, strictly ("better" in the metric's direction); a claim is
``None`` (not checked) when a needed mean is unavailable. Nothing here explains a failure: that analysis is
written by a person from the traces.
"""

from collections.abc import Mapping, Sequence

from singingbot.benchmarking.tables import short_reason
from singingbot.metrics.metric import Column
from singingbot.metrics.registry import table_columns


def _mean(row: Mapping, key: str) -> float | None:
    return row["metrics"].get(key, {}).get("mean") if not row.get("status") else None


def _better(a: float, b: float, higher: bool) -> bool:
    return a > b if higher else a < b


def check_ordering(
    rows: Mapping[str, Mapping],
    ours: str,
    baselines: Sequence[str],
    *,
    worst: str = "rt",
    metrics: Sequence[Column] | None = None,
) -> list[dict]:
    """Check both claims per ranked metric.

    Parameters
    ----------
    rows : mapping row key -> summarized row
    ours : str
        Key of the row that should be best.
    baselines : sequence of str
        Keys of the baseline rows (``worst`` among them).
    worst : str
        Key of the row that should be worst on sync.
    metrics : sequence of Column, optional
        Default: every registered metric's columns.

    Returns
    -------
    list of dict
        One entry per (metric, claim): ``{"metric", "label", "claim", "holds" (bool or None), "detail"}``.
    """
    out: list[dict] = []
    for m in table_columns() if metrics is None else metrics:
        if m.higher_is_better is None:
            continue
        hib = m.higher_is_better
        claims = [("best", ours)] + ([("worst", worst)] if m.sync else [])
        for claim, subject in claims:
            others = list(baselines) if claim == "best" else [k for k in (ours, *baselines) if k != worst]
            if claim == "best" and not m.claim_best:
                continue  # the paper claims nothing about other metrics
            name = rows[subject]["label"] if subject in rows else subject
            entry = {"metric": m.key, "label": m.label, "claim": claim, "subject": subject, "subject_label": name}
            entry["holds"] = None
            mine = _mean(rows[subject], m.key) if subject in rows else None
            theirs = {k: _mean(rows[k], m.key) for k in others if k in rows}
            missing = [k for k, v in theirs.items() if v is None]
            if mine is None or missing or not theirs:
                reason = rows[subject]["metrics"].get(m.key, {}).get("reason", "") if subject in rows else ""
                entry["detail"] = f"not checked: {name} or a compared row has no value" + (
                    f" ({short_reason(reason)})" if reason else ""
                )
                out.append(entry)
                continue
            if claim == "best":
                rival = max(theirs, key=lambda k: theirs[k]) if hib else min(theirs, key=lambda k: theirs[k])
                entry["holds"] = _better(mine, theirs[rival], hib)
                entry["detail"] = (
                    f"{mine:.{m.decimals}f} vs best baseline {rows[rival]['label']} {theirs[rival]:.{m.decimals}f}"
                )
            else:
                rival = min(theirs, key=lambda k: theirs[k]) if hib else max(theirs, key=lambda k: theirs[k])
                entry["holds"] = _better(theirs[rival], mine, hib)
                entry["detail"] = (
                    f"{mine:.{m.decimals}f} vs next-worst {rows[rival]['label']} {theirs[rival]:.{m.decimals}f}"
                )
            out.append(entry)
    return out


def format_ordering(checks: Sequence[Mapping]) -> list[str]:
    """One line per check, e.g. ``EDR: Ours (audio-driven) best among baselines: HOLDS (...)``."""
    lines = []
    for c in checks:
        verdict = {True: "HOLDS", False: "FAILS", None: "NOT CHECKED"}[c["holds"]]
        what = "best vs every baseline" if c["claim"] == "best" else "worst of all rows"
        lines.append(f"- {c['label']}: {c['subject_label']} {what}: {verdict} ({c['detail']})")
    return lines
