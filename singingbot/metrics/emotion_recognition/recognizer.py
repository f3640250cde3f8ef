"""What every emotion-recognition backend returns per frame, and the interface the EDR metric uses."""

from dataclasses import dataclass
from typing import Protocol

import numpy as np


@dataclass(frozen=True)
class EmotionFrame:
    """One face's emotion estimate.

    Attributes
    ----------
    valence, arousal : float
        Nominally in [-1, 1].
    label : str
        Most probable category.
    probabilities : dict[str, float]
        Category probabilities (sum 1).
    """

    valence: float
    arousal: float
    label: str
    probabilities: dict[str, float]


class EmotionRecognizer(Protocol):
    """A face emotion model: ``name`` says which model (and mapping) produced the numbers."""

    name: str
    paper_comparable: bool

    def predict(self, rgb: np.ndarray, landmarks: np.ndarray) -> EmotionFrame:
        """Estimate emotion of the face given by ``landmarks`` (478, 3, normalized) in ``rgb`` (H, W, 3) uint8."""
        ...
