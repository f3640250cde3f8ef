"""Table II as Markdown (measured beside the paper's) and as JSON (``{"table2": ..., "tests": ...}``)."""

from singingbot.study.paper import METHOD_LABELS, PAPER_N_SUBMISSIONS, PAPER_ROW, PAPER_TABLE2
from singingbot.study.ratings import Ratings
from singingbot.study.stats import CRITERIA, CRITERION_TITLES


def report_json(table: dict, tests: dict) -> dict:
    """The JSON document: ``{"table2": {METHOD: {CRITERION: {mean, std, n}}}, "tests": {CRITERION: {...}}}``."""
    return {"table2": table, "tests": tests}


def _grid(header: list[str], rows: list[list[str]]) -> list[str]:
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header), *("| " + " | ".join(r) + " |" for r in rows)]


def _num(x: float | None, fmt: str) -> str:
    return "-" if x is None else format(x, fmt)


def _p(x: float | None) -> str:
    return "-" if x is None else (f"{x:.2e}" if x < 1e-3 else f"{x:.4f}")


def markdown_report(ratings: Ratings, table: dict, tests: dict) -> str:
    """Table II (mean ± std (n), measured) with the paper's means beside it, then the tests."""
    lines = [
        f"# Table II: user study ({len(ratings.participants)} complete submissions of {ratings.n_questions} questions; "
        f"paper: {PAPER_N_SUBMISSIONS})",
        "",
        f"Source: {ratings.source}"
        + (f"; {ratings.dropped} incomplete submission(s) left out" if ratings.dropped else "")
        + ". Ratings 1-5, mean ± std (ddof 1) over all ratings (n = ratings).",
        "",
    ]
    header = ["Method", *(CRITERION_TITLES[c] for c in CRITERIA), *(f"{CRITERION_TITLES[c]} (paper)" for c in CRITERIA)]
    rows = []
    for m in ratings.methods:
        cells = [METHOD_LABELS.get(m, m)]
        for c in CRITERIA:
            cell = table[m][c]
            std = "" if cell["std"] is None else f" ± {cell['std']:.2f}"
            cells.append(f"{cell['mean']:.2f}{std} (n={cell['n']})")
        paper = PAPER_TABLE2.get(PAPER_ROW.get(m, ""), {})
        cells += [_num(paper.get(c), ".2f") for c in CRITERIA]
        rows.append(cells)
    lines += _grid(header, rows)
    if "ours" in ratings.methods:
        lines += ["", "The paper's Ours is avatar-driven; `ours` from benchmarks/table1.py is the audio-driven row."]
    lines += [
        "",
        "## Friedman test per criterion (blocks: participants; values: each participant's mean per method)",
        "",
    ]
    lines += _grid(
        ["Criterion", "chi²", "p", "k methods", "participants"],
        [
            [
                CRITERION_TITLES[c],
                _num(tests[c]["friedman"]["statistic"], ".3f"),
                _p(tests[c]["friedman"]["p"]),
                str(len(ratings.methods)),
                str(len(ratings.participants)),
            ]
            for c in CRITERIA
        ],
    )
    lines += ["", "## Wilcoxon signed-rank post-hoc pairs (two-sided), Holm-corrected per criterion", ""]
    body = []
    for c in CRITERIA:
        for pair in tests[c]["pairs"]:
            label = f"{METHOD_LABELS.get(pair['a'], pair['a'])} vs {METHOD_LABELS.get(pair['b'], pair['b'])}"
            body.append(
                [
                    CRITERION_TITLES[c],
                    label,
                    _num(pair["statistic"], ".1f"),
                    _p(pair["p"]),
                    _p(pair["p_holm"]),
                    str(pair["n"]),
                ]
            )
    lines += _grid(["Criterion", "Pair", "W", "p", "p (Holm)", "n"], body)
    return "\n".join(lines) + "\n"
