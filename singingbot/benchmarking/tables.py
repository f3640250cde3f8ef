"""Markdown writers for the benchmark tables (JSON: :func:`singingbot.io.json_file.write_json`)."""

from collections.abc import Mapping, Sequence
from typing import Any

from singingbot.metrics.registry import column_index, column_key


def short_reason(reason: str) -> str:
    """The part of an eval reason before its first colon (``"no SyncNet weights given: ..."`` -> its head)."""
    return reason.split(":", 1)[0].strip() or "no value"


def fmt_mean_std(mean: float | None, std: float | None, decimals: int) -> str:
    """``"1.234 ± 0.056"``; without ``± ...`` when std is None; ``"-"`` when mean is None."""
    if mean is None:
        return "-"
    text = f"{mean:.{decimals}f}"
    return text if std is None else f"{text} ± {std:.{decimals}f}"


def fmt_cell(cell: Mapping[str, Any], decimals: int, n_clips: int) -> str:
    """A table cell from ``{"mean", "std", "n", "reason"}``: mean ± std, ``(n=k)`` when some clips lacked the
    value, ``"unavailable: <reason head>"`` when none had it."""
    if not cell.get("n"):
        return f"unavailable: {short_reason(str(cell.get('reason') or ''))}"
    text = fmt_mean_std(cell.get("mean"), cell.get("std"), decimals)
    return text if cell["n"] == n_clips else f"{text} (n={cell['n']})"


def markdown_grid(header: Sequence[str], body: Sequence[Sequence[str]]) -> str:
    """A GitHub Markdown table; ``|`` inside cells is escaped."""

    def line(cells: Sequence[str]) -> str:
        return "| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |"

    return "\n".join([line(header), "|" + "---|" * len(header), *(line(r) for r in body)])


def markdown_table(rows: Sequence[Mapping], *, columns: Sequence[str] | None = None, paper: bool = True) -> str:
    """Rows from :func:`~singingbot.benchmarking.aggregate.summarize_row` as a Markdown table.

    Parameters
    ----------
    rows : sequence of summarized rows
    columns : column keys, in order (default: every registered metric's columns)
    paper : bool
        Put a "(paper)" column after each metric the paper reports (``Column.in_paper``: LSE-D, LSE-C, EDR).
    """
    index = column_index()
    columns = list(index) if columns is None else [column_key(k) for k in columns]
    header = ["Method"]
    for key in columns:
        m = index[key]
        header.append(f"{m.label} (sim)" if paper and m.in_paper else m.label)
        if paper and m.in_paper:
            header.append(f"{m.label} (paper)")
    header.append("clips")
    body = []
    for row in rows:
        cells = [row["label"]]
        for i, key in enumerate(columns):
            m = index[key]
            if row.get("status"):
                cells.append(row["status"] if i == 0 else "-")
            else:
                cells.append(fmt_cell(row["metrics"][key], m.decimals, row["n_clips"]))
            if paper and m.in_paper:
                value = row.get("paper", {}).get(key)
                cells.append("-" if value is None else f"{value:.{m.decimals}f}")
        cells.append(str(row["n_clips"]))
        body.append(cells)
    return markdown_grid(header, body)
