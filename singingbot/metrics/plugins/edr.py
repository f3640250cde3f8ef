"""Emotion Dynamic Range: hull area of per-frame valence-arousal from an emotion-recognition backend"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from singingbot.metrics.edr_plot import FIGURE_SUFFIXES
from singingbot.metrics.emotion_recognition.recognizer import EmotionFrame, EmotionRecognizer
from singingbot.metrics.emotion_recognition.registry import (
    BACKEND_ENV,
    DEFAULT_BACKEND,
    EMOTION_BACKENDS,
    MODEL_BACKEND,
    backend_name,
    backend_names,
    open_backend,
)
from singingbot.metrics.metric import Column, EvalInputs, Metric, MetricOption, Unavailable, json_path, json_reason
from singingbot.metrics.resources import HSEMOTION_ENV

if TYPE_CHECKING:
    from singingbot.metrics.edr_math import EdrResult

MIN_FACES = 3
"""Fewer valence-arousal points than this span no area: EDR is unavailable, not 0."""


@dataclass(frozen=True)
class EdrScore:
    """EDR of one video, with the backend that produced the points.

    Attributes
    ----------
    backend : str
        Emotion-recognition backend name (EDR values compare only within one backend).
    paper_comparable : bool
    hull : EdrResult
        Kept points, outliers, hull and its area (:attr:`area`).
    va : np.ndarray, shape (n, 2)
        Valence, arousal per frame with a face.
    labels : dict[str, int]
        Frames per most-probable category, most frequent first.
    n_frames : int
        Frames seen (with and without a face); ``len(va)`` of them had one.
    """

    backend: str
    paper_comparable: bool
    hull: EdrResult
    va: np.ndarray
    labels: dict[str, int] = field(default_factory=dict)
    n_frames: int = 0

    @property
    def area(self) -> float:
        """EDR, valence x arousal units in [0, 4]."""
        return self.hull.area


def open_recognizer(model: str | Path | None, *, backend: str | None = None) -> EmotionRecognizer | Unavailable:
    """The recognizer of ``backend`` (:mod:`~singingbot.metrics.emotion_recognition.registry`; default: HSEmotion when
    ``model`` / ``$SINGINGBOT_HSEMOTION_MODEL`` names a model, else the offline ``facs`` backend)."""
    opened = open_backend(backend, model=model)
    return Unavailable(opened) if isinstance(opened, str) else opened


def _backend_help() -> str:
    return (
        f"EDR's emotion recognition ({EMOTION_BACKENDS.help_text()}; default ${BACKEND_ENV}, "
        f"else {MODEL_BACKEND} with a model, else {DEFAULT_BACKEND})"
    )


class Edr(Metric):
    """Area of the convex hull of per-frame (valence, arousal), top 5 % outliers dropped (:mod:`~singingbot.metrics.edr_math`).

    Options: ``plot`` (a figure of the points and hull), ``emotion_model`` (an HSEmotion ONNX file),
    ``emotion_backend`` (a name of :mod:`~singingbot.metrics.emotion_recognition.registry`).
    """

    name = "edr"
    label = "EDR"
    higher_is_better = True
    decimals = 4
    json_when_unavailable = {
        "edr": None,
        "edr_backend": None,
        "edr_paper_comparable": False,
        "edr_points": None,
        "edr_outliers_removed": None,
        "edr_hull": None,
        "edr_va_points": None,
        "edr_labels": {},
        "edr_frames": None,
    }
    options = (
        MetricOption(
            "plot",
            "write the EDR valence-arousal plot (PNG) here",
            file="output",
            suffixes=FIGURE_SUFFIXES,
        ),
        MetricOption(
            "emotion_model", f"HSEmotion *_va_mtl.onnx (default ${HSEMOTION_ENV})", env=HSEMOTION_ENV, file="input"
        ),
        MetricOption("emotion_backend", _backend_help, type=str, env=BACKEND_ENV, choices=backend_names),
    )

    def __init__(self, inputs: EvalInputs, recognizer: EmotionRecognizer) -> None:
        super().__init__(inputs)
        self.recognizer = recognizer
        self.va: list[tuple[float, float]] = []
        self.labels: Counter[str] = Counter()
        self.n_frames = 0
        self._weights: list[np.ndarray] = []  # blendshape backends score the clip at the end
        self._times: list[float] = []

    @classmethod
    def check_options(cls, options: Mapping[str, Any]) -> None:
        backend_name(options.get("emotion_backend"), model=options.get("emotion_model"))  # an unknown name fails first

    @classmethod
    def open(cls, inputs: EvalInputs) -> Edr | Unavailable:
        options = inputs.options
        recognizer = open_recognizer(options.get("emotion_model"), backend=options.get("emotion_backend"))
        return recognizer if isinstance(recognizer, Unavailable) else cls(inputs, recognizer)

    def on_frame(self, t: float, rgb: np.ndarray, observation: Any) -> None:
        self.n_frames += 1
        if observation is None:
            return
        if getattr(self.recognizer, "reads_blendshapes", False):
            self._weights.append(np.asarray(observation.weights, dtype=np.float32))
            self._times.append(float(t))
        else:
            self._add(self.recognizer.predict(rgb, observation.landmarks))

    def _add(self, frame: EmotionFrame) -> None:
        self.va.append((frame.valence, frame.arousal))
        self.labels[frame.label] += 1

    def finish(self, audio: np.ndarray) -> EdrScore | Unavailable:
        if self._weights:
            weights, times = np.array(self._weights), np.array(self._times)
            self._weights, self._times = [], []
            frames = getattr(self.recognizer, "iter_clip", self.recognizer.predict_clip)
            for frame in frames(weights, times):
                self._add(frame)
        if not self.va:
            return Unavailable(f"no face found in the video ({self.n_frames} frames)")
        if len(self.va) < MIN_FACES:
            n = len(self.va)
            return Unavailable(
                f"a face in only {n} frame{'' if n == 1 else 's'} of {self.n_frames}; EDR needs {MIN_FACES} to span an area"
            )
        from singingbot.metrics.edr_math import emotion_dynamic_range

        va = np.array(self.va)
        hull = emotion_dynamic_range(va)
        b = self.recognizer
        score = EdrScore(b.name, b.paper_comparable, hull, va, dict(self.labels.most_common()), self.n_frames)
        plot = self.inputs.options.get("plot")
        if plot is not None:
            from singingbot.metrics.edr_plot import plot_edr

            plot_edr({self.inputs.video.stem: hull}, plot, backend=b.name)
        return score

    @classmethod
    def result_json(cls, outcome: EdrScore) -> dict[str, Any]:
        hull = outcome.hull
        return {
            "edr": outcome.area,
            "edr_backend": outcome.backend,
            "edr_paper_comparable": outcome.paper_comparable,
            "edr_points": int(len(hull.kept) + len(hull.outliers)),
            "edr_outliers_removed": int(len(hull.outliers)),
            "edr_hull": hull.hull.round(5).tolist(),
            "edr_va_points": outcome.va.tolist(),  # full precision: eval-plot recomputes the same EDR
            "edr_labels": outcome.labels,
            "edr_frames": int(outcome.n_frames),
        }

    @classmethod
    def result_rows(cls, outcome: EdrScore) -> list[tuple[str, str]]:
        top = ", ".join(f"{k} {v}" for k, v in list(outcome.labels.items())[:3])
        note = "" if outcome.paper_comparable else " (not comparable with the paper)"
        n_face = len(outcome.va)
        missing = outcome.n_frames - n_face
        faces = f"; on the {n_face} of {outcome.n_frames} frames with a face" if missing > 0 else ""
        return [("EDR", f"{outcome.area:.4f} [{outcome.backend}]{note}; labels: {top}{faces}")]

    @classmethod
    def columns(cls) -> tuple[Column, ...]:
        return (
            Column("edr", "EDR", json_path("edr"), json_reason("edr_reason"), True, 4, claim_best=True, in_paper=True),
        )


PLUGIN = Edr
