"""Valence-arousal coordinates of the 7 ``fer`` emotion categories, from a published table.

Source: J. A. Russell and A. Mehrabian (1977), "Evidence for a three-factor theory of emotions",
*Journal of Research in Personality* 11(3):273-294: mean pleasure-arousal-dominance (PAD) ratings of
emotion terms on [-1, 1] scales. Pleasure is taken as valence, arousal as arousal, dominance is dropped.
The values are those of the terms *happy* (0.81, 0.51), *sad* (-0.63, -0.27), *angry* (-0.51, 0.59),
*surprised* (0.40, 0.67), *disgusted* (-0.60, 0.35) and *afraid/fearful* (-0.64, 0.60), as reproduced in
the affective-computing literature that maps Ekman categories to PAD space (e.g. Hoffmann et al. 2012,
"Mapping discrete emotions into the dimensional space: an empirical approach", IEEE SMC). They were
transcribed from such secondary reproductions, not checked against the 1977 paper itself. *Neutral* is
not in the table; it is placed at the origin by definition.

A frame's point is the probability-weighted mean of the category coordinates, so it always lies inside
the convex polygon of the 7 categories. This is a stand-in for a model that regresses valence and arousal
directly (HSEmotion), and EDR values from it are not comparable with the paper's.
"""

import numpy as np

FER_CLASSES: tuple[str, ...] = ("angry", "disgust", "fear", "happy", "sad", "surprise", "neutral")
"""Output order of ``fer``'s ``emotion_model_quantized.tflite``."""

VA_COORDINATES: dict[str, tuple[float, float]] = {
    "angry": (-0.51, 0.59),
    "disgust": (-0.60, 0.35),
    "fear": (-0.64, 0.60),
    "happy": (0.81, 0.51),
    "sad": (-0.63, -0.27),
    "surprise": (0.40, 0.67),
    "neutral": (0.00, 0.00),
}
VA_TABLE_SOURCE = "Russell & Mehrabian 1977 PAD ratings (pleasure->valence, arousal); neutral at the origin"
VA_MATRIX = np.array([VA_COORDINATES[c] for c in FER_CLASSES])
"""Shape (7, 2): rows in :data:`FER_CLASSES` order, columns valence, arousal."""


def probabilities_to_va(probs: np.ndarray) -> np.ndarray:
    """Map class probabilities (..., 7) in :data:`FER_CLASSES` order to (..., 2) valence, arousal.

    Probabilities are renormalized to sum to 1 (a zero row maps to the origin).
    """
    probs = np.asarray(probs, dtype=np.float64)
    total = probs.sum(axis=-1, keepdims=True)
    weights = np.divide(probs, total, out=np.zeros_like(probs), where=total > 0)
    return weights @ VA_MATRIX
