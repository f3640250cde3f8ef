"""Emotion Dynamic Range as an eval metric: per-frame valence-arousal from an emotion-recognition backend."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from singingbot.errors import MissingResourceError
from singingbot.metrics.edr import EdrResult, emotion_dynamic_range
from singingbot.metrics.emotion_recognition.recognizer import EmotionRecognizer
from singingbot.metrics.metric import Column, EvalInputs, Metric, Unavailable, json_path, json_reason
from singingbot.metrics.resources import HSEMOTION_ENV, resolve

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
    """

    backend: str
    paper_comparable: bool
    hull: EdrResult
    va: np.ndarray
    labels: dict[str, int] = field(default_factory=dict)

    @property
    def area(self) -> float:
        """EDR, valence x arousal units in [0, 4]."""
        return self.hull.area


def open_recognizer(option: str | Path | None) -> EmotionRecognizer | Unavailable:
    """The HSEmotion VA model named by ``option`` / ``$SINGINGBOT_HSEMOTION_MODEL``, else the offline fer model."""
    path = resolve(option, HSEMOTION_ENV)
    if path is not None:
        from singingbot.metrics.emotion_recognition.hsemotion import HSEmotionVA

        return HSEmotionVA(path)
    from singingbot.metrics.emotion_recognition.fer import FerEmotion

    try:
        return FerEmotion()
    except MissingResourceError as exc:
        return Unavailable(f"no emotion model: {exc}")


class Edr(Metric):
    """Area of the convex hull of per-frame (valence, arousal), top 5 % outliers dropped (:mod:`~singingbot.metrics.edr`)."""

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
    }

    def __init__(self, inputs: EvalInputs, recognizer: EmotionRecognizer) -> None:
        super().__init__(inputs)
        self.recognizer = recognizer
        self.va: list[tuple[float, float]] = []
        self.labels: Counter[str] = Counter()

    @classmethod
    def open(cls, inputs: EvalInputs) -> Edr | Unavailable:
        recognizer = open_recognizer(inputs.options.get("emotion_model"))
        return recognizer if isinstance(recognizer, Unavailable) else cls(inputs, recognizer)

    def on_frame(self, t: float, rgb: np.ndarray, observation: Any) -> None:
        if observation is not None:
            frame = self.recognizer.predict(rgb, observation.landmarks)
            self.va.append((frame.valence, frame.arousal))
            self.labels[frame.label] += 1

    def finish(self, audio: np.ndarray) -> EdrScore | Unavailable:
        if not self.va:
            return Unavailable("no face found in the video")
        if len(self.va) < MIN_FACES:
            n = len(self.va)
            return Unavailable(
                f"a face in only {n} frame{'' if n == 1 else 's'}; EDR needs {MIN_FACES} to span an area"
            )
        va = np.array(self.va)
        hull = emotion_dynamic_range(va)
        b = self.recognizer
        score = EdrScore(b.name, b.paper_comparable, hull, va, dict(self.labels.most_common()))
        plot = self.inputs.options.get("plot")
        if plot is not None:
            from singingbot.metrics.edr_plot import plot_edr

            plot_edr({self.inputs.video.stem: hull}, plot, b.name)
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
        }

    @classmethod
    def result_rows(cls, outcome: EdrScore) -> list[tuple[str, str]]:
        top = ", ".join(f"{k} {v}" for k, v in list(outcome.labels.items())[:3])
        note = "" if outcome.paper_comparable else " (not comparable with the paper)"
        return [("EDR", f"{outcome.area:.4f} [{outcome.backend}]{note}; labels: {top}")]

    @classmethod
    def columns(cls) -> tuple[Column, ...]:
        return (
            Column("edr", "EDR", json_path("edr"), json_reason("edr_reason"), True, 4, claim_best=True, in_paper=True),
        )
