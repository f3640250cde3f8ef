"""PNG of valence-arousal points and their EDR hull per method, in the style of the paper's Fig. 3."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from singingbot.io.outputs import atomic_output

if TYPE_CHECKING:
    from singingbot.metrics.edr_math import EdrResult

FIGURE_SUFFIXES: tuple[str, ...] = (".png", ".pdf", ".svg")
"""File names a figure can be written to (matplotlib picks the format from the suffix)."""

COLORS = ("#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b")


def plot_edr(results: Mapping[str, EdrResult], path: str | Path, *, backend: str, title: str = "") -> Path:
    """Write one figure with every method's kept points, outliers and hull polygon.

    Parameters
    ----------
    results : mapping method name -> EdrResult
    path : str or Path
        Output PNG.
    backend : str
        Emotion backend name, shown on the figure (EDR values are only comparable within one backend).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    fig, ax = plt.subplots(figsize=(5.2, 5.2), dpi=120)
    theta = np.linspace(0, 2 * np.pi, 200)
    ax.plot(np.cos(theta), np.sin(theta), color="0.8", lw=0.8)
    ax.axhline(0, color="0.7", lw=0.6)
    ax.axvline(0, color="0.7", lw=0.6)
    for i, (name, res) in enumerate(results.items()):
        c = COLORS[i % len(COLORS)]
        if len(res.hull):
            poly = np.vstack([res.hull, res.hull[:1]])
            ax.fill(poly[:, 0], poly[:, 1], color=c, alpha=0.25, lw=0)
            ax.plot(poly[:, 0], poly[:, 1], color=c, lw=1.5)
        ax.scatter(res.kept[:, 0], res.kept[:, 1], s=6, color=c, label=f"{name}: EDR {res.area:.3f}")
        if len(res.outliers):
            ax.scatter(res.outliers[:, 0], res.outliers[:, 1], s=14, color=c, marker="x", alpha=0.6)
    ax.set_xlim(-1.05, 1.05)
    ax.set_ylim(-1.05, 1.05)
    ax.set_aspect("equal")
    ax.set_xlabel("Valence")
    ax.set_ylabel("Arousal")
    ax.set_title(title or "Emotion Dynamic Range", fontsize=10)
    ax.text(-1.0, -1.0, f"backend: {backend}\nx = dropped 5% outliers", fontsize=6.5, va="bottom", color="0.3")
    ax.legend(loc="upper left", fontsize=7, frameon=False)
    fig.tight_layout()
    try:
        with atomic_output(path) as tmp:
            fig.savefig(tmp, format=path.suffix.lstrip(".").lower() or "png")
    finally:
        plt.close(fig)
    return path
