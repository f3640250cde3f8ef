"""Weight-free lip-sync score: mouth opening at 25 fps against the vocal's envelope (not LSE)"""

from __future__ import annotations

from typing import Any

import numpy as np

from singingbot.metrics.envelope_sync_math import FPS, EnvelopeSync, audio_envelope, envelope_sync, mouth_opening
from singingbot.metrics.metric import Column, EvalInputs, Metric, Unavailable, json_path
from singingbot.metrics.song_audio import SongAudio

AUDIO_RATE = 16000
DESCRIPTION = "weight-free mouth-opening vs vocal envelope correlation (not LSE)"
"""The ``name`` written into eval's JSON, so a table says which score it shows."""


def _reason(d: dict) -> str:
    sync = d.get("envelope_sync") or {}
    return str(sync.get("reason") or d.get("envelope_sync_reason") or "")


class EnvelopeSyncScore(Metric):
    """Correlation of mouth opening with loudness x voicing, best offset -15..+15 frames (never called LSE)."""

    name = "envelope_sync"
    label = "envelope sync r (not LSE)"
    frame_rate = FPS

    def __init__(self, inputs: EvalInputs) -> None:
        super().__init__(inputs)
        self.mouth: list[float] = []

    def on_frame(self, t: float, rgb: np.ndarray, observation: Any) -> None:
        h, w = rgb.shape[:2]
        self.mouth.append(np.nan if observation is None else mouth_opening(observation.landmarks, w, h))

    def finish(self, audio: SongAudio | np.ndarray) -> EnvelopeSync | Unavailable:
        if isinstance(audio, SongAudio):
            env = audio.envelope(len(self.mouth))
        else:
            env = audio_envelope(audio, AUDIO_RATE, len(self.mouth), FPS)
        sync = envelope_sync(np.array(self.mouth), env)
        return Unavailable(sync.reason) if sync.correlation is None else sync

    @classmethod
    def result_json(cls, outcome: EnvelopeSync) -> dict[str, Any]:
        return {
            "envelope_sync": {
                "name": DESCRIPTION,
                "correlation": outcome.correlation,
                "offset_frames": outcome.offset,
                "confidence": outcome.confidence,
                "correlation_at_zero": outcome.correlation_at_zero,
                "fps": FPS,
                "n_frames": outcome.n_frames,
                "reason": None,
            }
        }

    @classmethod
    def result_rows(cls, outcome: EnvelopeSync) -> list[tuple[str, str]]:
        at_zero = "n/a" if outcome.correlation_at_zero is None else f"{outcome.correlation_at_zero:.3f}"
        return [
            (
                cls.label,
                f"{at_zero} in sync (offset 0); best {outcome.correlation:.3f} at offset {outcome.offset:+d} "
                f"frames (peak - median {outcome.confidence:.3f})",
            )
        ]

    @classmethod
    def columns(cls) -> tuple[Column, ...]:
        r0, best = json_path("envelope_sync", "correlation_at_zero"), json_path("envelope_sync", "correlation")
        return (
            Column("envelope_sync_r0", "env-sync r@0", r0, _reason, True, 3, sync=True, claim_best=True),
            Column("envelope_sync_best", "env-sync best r", best, _reason, True, 3, sync=True, claim_best=True),
            Column(
                "envelope_sync_offset",
                "best offset (frames)",
                json_path("envelope_sync", "offset_frames"),
                _reason,
                None,
                1,
            ),
        )


PLUGIN = EnvelopeSyncScore
