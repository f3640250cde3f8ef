"""LSE-D / LSE-C: SyncNet lip-sync error of 25 fps face crops against the song (user-supplied weights)"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from singingbot.errors import MissingResourceError
from singingbot.metrics.metric import Column, EvalInputs, Metric, MetricOption, Unavailable, json_path, json_reason
from singingbot.metrics.resources import SYNCNET_ENV, SYNCNET_SOURCE, resolve
from singingbot.metrics.song_audio import SongAudio


@dataclass(frozen=True)
class LseResult:
    """LSE-D (lower is better), LSE-C (higher is better), the best AV offset (25 fps frames), windows scored."""

    lse_d: float
    lse_c: float
    av_offset: int
    windows: int


class Lse(Metric):
    """LSE-D / LSE-C with user-supplied SyncNet weights (option ``syncnet_weights`` or ``$SINGINGBOT_SYNCNET_WEIGHTS``)."""

    name = "lse"
    reads_mfcc = True  # evaluate streams SyncNet's MFCCs of the song (SongAudio.mfcc)
    label = "LSE-D / LSE-C"
    frame_rate = 25.0
    json_when_unavailable = {"lse_d": None, "lse_c": None, "av_offset": None, "lse_windows": 0}
    options = (
        MetricOption("syncnet_weights", f"syncnet_v2.model (default ${SYNCNET_ENV})", env=SYNCNET_ENV, file="input"),
    )

    def __init__(self, inputs: EvalInputs, scorer: Any) -> None:
        from singingbot.metrics.face_crops import SyncNetCropper

        super().__init__(inputs)
        self.scorer = scorer
        self.cropper = SyncNetCropper()
        self.faces = 0

    @classmethod
    def open(cls, inputs: EvalInputs) -> Lse | Unavailable:
        path = resolve(inputs.options.get("syncnet_weights"), SYNCNET_ENV)
        if path is None:
            return Unavailable(f"no SyncNet weights given: LSE-D/LSE-C need {SYNCNET_SOURCE}")
        try:
            from singingbot.metrics.syncnet_model import load_syncnet
            from singingbot.metrics.syncnet_scorer import SyncNetScorer
        except ImportError as exc:
            raise MissingResourceError(
                f"LSE needs torch and python_speech_features ({exc.name} is missing): "
                "pip install torch==2.13.0 python_speech_features==0.6"
            ) from None
        return cls(inputs, SyncNetScorer(load_syncnet(path)))

    def on_frame(self, t: float, rgb: np.ndarray, observation: Any) -> None:
        from singingbot.metrics.face_crops import landmark_box

        h, w = rgb.shape[:2]
        self.faces += observation is not None
        box = None if observation is None else landmark_box(observation.landmarks, w, h)
        for crop in self.cropper.push(rgb, box):
            self.scorer.add_crop(crop)

    def finish(self, audio: SongAudio | np.ndarray) -> LseResult | Unavailable:
        for crop in self.cropper.flush():
            self.scorer.add_crop(crop)
        if self.faces == 0:
            return Unavailable("no face found in the video")
        try:
            if isinstance(audio, SongAudio) and audio.mfcc is not None:
                s = self.scorer.finish_mfcc(audio.mfcc, audio.n_samples)
            else:
                s = self.scorer.finish(audio.samples() if isinstance(audio, SongAudio) else audio)
        except ValueError as exc:
            return Unavailable(str(exc))
        return LseResult(s.lse_d, s.lse_c, s.av_offset, s.n_windows)

    @classmethod
    def result_json(cls, outcome: LseResult) -> dict[str, Any]:
        return {
            "lse_d": outcome.lse_d,
            "lse_c": outcome.lse_c,
            "av_offset": outcome.av_offset,
            "lse_windows": outcome.windows,
        }

    @classmethod
    def result_rows(cls, outcome: LseResult) -> list[tuple[str, str]]:
        return [
            ("LSE-D (lower better)", f"{outcome.lse_d:.3f}"),
            ("LSE-C (higher better)", f"{outcome.lse_c:.3f}"),
            ("AV offset (frames @25fps)", str(outcome.av_offset)),
        ]

    @classmethod
    def columns(cls) -> tuple[Column, ...]:
        reason = json_reason("lse_reason")
        return (
            Column("lse_d", "LSE-D", json_path("lse_d"), reason, False, 3, sync=True, claim_best=True, in_paper=True),
            Column("lse_c", "LSE-C", json_path("lse_c"), reason, True, 3, sync=True, claim_best=True, in_paper=True),
        )


PLUGIN = Lse
