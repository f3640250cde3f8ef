"""Box + violin plot of the per-participant method means, one panel per criterion, paper means marked."""

from pathlib import Path

import numpy as np

from singingbot.io.outputs import atomic_output
from singingbot.study.paper import METHOD_LABELS, PAPER_ROW, PAPER_TABLE2
from singingbot.study.ratings import Ratings
from singingbot.study.stats import CRITERIA, CRITERION_TITLES, participant_means


def plot_table2(ratings: Ratings, path: str | Path) -> None:
    """Write the PNG: violins (distribution) with boxes (quartiles) of each participant's mean rating per method."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    methods = list(ratings.methods)
    fig, axes = plt.subplots(1, len(CRITERIA), figsize=(4.2 * len(CRITERIA), 4.0), sharey=True)
    positions = np.arange(1, len(methods) + 1)
    for ax, c in zip(axes, CRITERIA, strict=True):
        means = participant_means(ratings, c)
        data = [col[np.isfinite(col)] for col in means.T]
        if all(len(d) > 1 and np.ptp(d) > 0 for d in data):
            ax.violinplot(data, positions, showextrema=False)
        ax.boxplot(data, positions=positions, widths=0.25)
        paper = [(k + 1, PAPER_TABLE2[PAPER_ROW[m]][c]) for k, m in enumerate(methods) if m in PAPER_ROW]
        if paper:
            ax.plot(*zip(*paper, strict=True), "rx", markersize=9, label="paper mean")
            ax.legend(loc="upper left", fontsize=8)
        ax.set_xticks(positions, [METHOD_LABELS.get(m, m) for m in methods], rotation=20)
        ax.set_title(f"{CRITERION_TITLES[c]} (n = {len(ratings.participants)} participants)")
        ax.set_ylim(0.8, 5.2)
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("mean rating per participant (1-5)")
    fig.tight_layout()
    with atomic_output(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
