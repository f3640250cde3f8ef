"""Closed-loop retargeting fidelity: blendshapes re-read from the video vs the driving track (--track)"""

from __future__ import annotations

from typing import Any

import numpy as np

from singingbot.metrics.fidelity_math import Fidelity, retargeting_fidelity
from singingbot.metrics.metric import Column, EvalInputs, Metric, Unavailable, json_path, json_reason


class RetargetingFidelity(Metric):
    """Per-channel best-lag Pearson r of perceived vs driving weights (needs the driving track, ``--track``)."""

    name = "fidelity"
    higher_is_better = True

    def __init__(self, inputs: EvalInputs) -> None:
        super().__init__(inputs)
        self.perceived: list[np.ndarray] = []

    @classmethod
    def open(cls, inputs: EvalInputs) -> RetargetingFidelity | Unavailable:
        return Unavailable("no driving track given (--track)") if inputs.track is None else cls(inputs)

    def on_frame(self, t: float, rgb: np.ndarray, observation: Any) -> None:
        self.perceived.append(np.full(52, np.nan) if observation is None else observation.weights)

    def finish(self, audio: np.ndarray) -> Fidelity | Unavailable:
        track = self.inputs.track
        if track is None:  # open() refuses this; kept for a metric constructed directly
            return Unavailable("no driving track given (--track)")
        return retargeting_fidelity(np.array(self.perceived), self.inputs.fps, track)

    @classmethod
    def result_json(cls, outcome: Fidelity) -> dict[str, Any]:
        channels = {k: {"r": c.r, "lag_frames": c.lag, "reason": c.reason or None} for k, c in outcome.channels.items()}
        return {
            "fidelity": {
                "channels": channels,
                "mean_r": outcome.mean_r,
                "fps": outcome.fps,
                "n_frames": outcome.n_frames,
            }
        }

    @classmethod
    def result_rows(cls, outcome: Fidelity) -> list[tuple[str, str]]:
        rows = [
            (f"fidelity {name}", f"r {c.r:.3f}, lag {c.lag:+d}" if c.r is not None else f"undefined: {c.reason}")
            for name, c in outcome.channels.items()
        ]
        return [*rows, ("fidelity mean r", "n/a" if outcome.mean_r is None else f"{outcome.mean_r:.3f}")]

    @classmethod
    def columns(cls) -> tuple[Column, ...]:
        return (
            Column(
                "fidelity", "fidelity mean r", json_path("fidelity", "mean_r"), json_reason("fidelity_reason"), True, 3
            ),
        )


PLUGIN = RetargetingFidelity
