"""ARKit-52 names (ours) -> ICT-FaceKit's 53 expression shapes.

ICT names are ARKit names with ``Left``/``Right`` written ``_L``/``_R`` (``eyeBlinkLeft`` ->
``eyeBlink_L``, but ``jawLeft`` / ``mouthLeft`` keep their names: there Left is a direction; ``_L`` is the subject's left, +x in ICT's frame, as ARKit's ``Left``). ICT splits
``browInnerUp`` and ``cheekPuff`` into halves, so those two ARKit channels drive both halves with the
same weight. ICT has no tongue shape: ``tongueOut`` moves nothing (:data:`UNSUPPORTED`).
"""

from __future__ import annotations

import numpy as np

from singingbot.vocabulary import ARKIT_NAMES

SPLIT_IN_HALVES = ("browInnerUp", "cheekPuff")
DIRECTIONAL = ("jaw", "mouth")
"""``jawLeft``, ``mouthRight``, ...: Left/Right is a direction of motion, not a side; ICT keeps these names."""
UNSUPPORTED: dict[str, str] = {"tongueOut": "ICT-FaceKit has no tongue shape; the tongue stays in the mouth"}


def ict_names_for(arkit_name: str) -> tuple[str, ...]:
    """The ICT shapes one ARKit channel drives (empty for :data:`UNSUPPORTED`)."""
    if arkit_name in UNSUPPORTED:
        return ()
    if arkit_name in SPLIT_IN_HALVES:
        return (f"{arkit_name}_L", f"{arkit_name}_R")
    for side, suffix in (("Left", "_L"), ("Right", "_R")):
        if arkit_name.endswith(side) and arkit_name[: -len(side)] not in DIRECTIONAL:
            return (arkit_name[: -len(side)] + suffix,)
    return (arkit_name,)


ICT_EXPRESSION_NAMES: tuple[str, ...] = tuple(sorted(n for a in ARKIT_NAMES for n in ict_names_for(a)))
"""The 53 ICT expression names (sorted, as in ICT's ``vertex_indices.json``)."""


def arkit_to_ict_matrix(expression_names: tuple[str, ...] | list[str]) -> np.ndarray:
    """Matrix ``M`` with ``ict_weights = arkit_weights @ M``.

    Parameters
    ----------
    expression_names : the model's ICT expression names, one per column of the result

    Returns
    -------
    np.ndarray, shape (52, len(expression_names)), float32, entries 0 or 1
    """
    column = {n: j for j, n in enumerate(expression_names)}
    m = np.zeros((len(ARKIT_NAMES), len(expression_names)), dtype=np.float32)
    for i, arkit in enumerate(ARKIT_NAMES):
        for ict in ict_names_for(arkit):
            m[i, column[ict]] = 1.0
    return m
