"""The paper's Table II (user study, 40 valid submissions, ratings 1-5), for the column beside the measured one."""

PAPER_TABLE2: dict[str, dict[str, float]] = {
    "rt": {"realism": 1.21, "resonance": 1.32, "lipsync": 1.33},
    "nnr": {"realism": 1.50, "resonance": 1.57, "lipsync": 1.87},
    "zhu": {"realism": 1.94, "resonance": 1.73, "lipsync": 2.21},
    "ours": {"realism": 3.02, "resonance": 3.05, "lipsync": 3.57},
}
PAPER_N_SUBMISSIONS = 40

# benchmarks/table1.py's run names -> the paper's row names; the paper's "Ours" is avatar-driven, so its
# figures also stand beside our avatar-driven row.
METHOD_LABELS: dict[str, str] = {
    "rt": "RT",
    "nnr": "NNR",
    "zhu": "Zhu et al.",
    "ours": "Ours",
    "ours_avatar": "Ours (avatar-driven)",
}
PAPER_ROW: dict[str, str] = {"rt": "rt", "nnr": "nnr", "zhu": "zhu", "ours": "ours", "ours_avatar": "ours"}


def method_order(methods: list[str] | tuple[str, ...]) -> list[str]:
    """The paper's rows first (RT, NNR, Zhu, Ours, Ours avatar-driven), then any other method alphabetically."""
    known = list(METHOD_LABELS)
    return sorted(set(methods), key=lambda m: (known.index(m) if m in known else len(known), m))
