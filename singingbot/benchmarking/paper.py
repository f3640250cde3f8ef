"""The paper's own figures (copied from SingingBot.tex, Table I and Table III), for adjacent columns only.

The paper's "Ours" in Table I is the avatar-driven pipeline; its Table III row "w/o Avatar-driven" (EmoTalk
blendshapes from audio into the same piecewise mapping) is the counterpart of our audio-driven row.
"""

PAPER_TABLE1: dict[str, dict[str, float]] = {
    "rt": {"lse_d": 14.892, "lse_c": 0.196, "edr": 0.0044},
    "nnr": {"lse_d": 12.834, "lse_c": 1.481, "edr": 0.0030},
    "zhu": {"lse_d": 12.428, "lse_c": 1.504, "edr": 0.0021},
    "ours_avatar": {"lse_d": 11.095, "lse_c": 2.313, "edr": 0.0389},
}

PAPER_TABLE3: dict[str, dict[str, float]] = {
    "w/o Avatar-driven": {"lse_d": 13.069, "lse_c": 1.023, "edr": 0.0038},
    "w/o Diffusion Prior": {"lse_d": 14.387, "lse_c": 1.048, "edr": 0.0035},
    "Ours": {"lse_d": 11.095, "lse_c": 2.313, "edr": 0.0389},
}

# Which paper figures sit next to our audio-driven row: Table III "w/o Avatar-driven".
PAPER_AUDIO_DRIVEN: dict[str, float] = PAPER_TABLE3["w/o Avatar-driven"]
