"""What every emotion-recognition backend returns per frame, the interface the EDR metric uses, and how a backend
file says how to open it (:class:`EmotionBackend`)."""

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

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
    """A face emotion model that reads pixels: ``name`` says which model (and mapping) produced the numbers.

    A backend that reads MediaPipe's blendshapes instead sets ``reads_blendshapes = True`` and provides
    ``predict_clip(weights (T, 52), times (T,)) -> list[EmotionFrame]`` (the EDR metric then scores the clip at
    its end, :mod:`~singingbot.metrics.emotion_recognition.backends.facs`).
    """

    name: str
    paper_comparable: bool

    def predict(self, rgb: np.ndarray, landmarks: np.ndarray) -> EmotionFrame:
        """Estimate emotion of the face given by ``landmarks`` (478, 3, normalized) in ``rgb`` (H, W, 3) uint8."""
        ...


@dataclass(frozen=True)
class EmotionBackend:
    """What one backend file of :mod:`singingbot.metrics.emotion_recognition.backends` provides as ``PLUGIN``.

    Attributes
    ----------
    open : callable
        Model file (a Path, or None for a backend that needs none) -> a recognizer (:class:`EmotionRecognizer`, or one
        with ``reads_blendshapes = True`` and ``predict_clip(weights, times)``). Raises
        :class:`~singingbot.errors.MissingResourceError` when a package or the model is missing.
    model_env : str or None
        The environment variable naming the model file when ``--emotion-model`` is not given; None: the backend
        needs no model file.
    model_source : str
        Where that model file comes from (said when it is missing).
    """

    open: Callable[[Path | None], Any]
    model_env: str | None = None
    model_source: str = ""
