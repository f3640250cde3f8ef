"""What ``singingbot eval``'s metrics keep per frame: a long song must not cost more than a few numbers a frame.

Measured with tracemalloc over a synthetic stream of face observations (each with a fresh (478, 3) float64
landmark array, 11.5 kB, as MediaPipe gives): the growth from N to 2N frames, so fixed costs cancel.

Bounds, per frame:
- retained while streaming (all metrics that run without weights or a track: EDR with the offline facs backend,
  envelope sync): 52 float32 blendshapes as a numpy array (208 B + 112 B header), a float time, a mouth opening
  and their list slots: measured 0.31 kB -> bound 1.5 kB. Keeping one landmark array per frame would be 11.5 kB,
  a 96x96 BGR crop 27 kB.
- peak while finishing (EDR scores the clip, envelope sync reads the song): the stacked float32 and float64
  weights, the facs evidence and the valence-arousal points: measured 1.15 kB -> bound 2 kB. An envelope
  that took a float64 copy of the whole 16 kHz song would hold 5.24 kB a 25 fps frame.
"""

from __future__ import annotations

import tracemalloc
from pathlib import Path

import numpy as np

from singingbot.metrics.envelope_sync_math import FPS, audio_envelope
from singingbot.metrics.metric import EvalInputs
from singingbot.metrics.plugins.edr import Edr
from singingbot.metrics.plugins.envelope_sync import AUDIO_RATE, EnvelopeSyncScore
from singingbot.sources.face_extractor import FaceObservation

RETAINED_BOUND_BYTES = 1500
FINISH_PEAK_BOUND_BYTES = 2000


def _observation(rng: np.random.Generator, k: int) -> FaceObservation:
    landmarks = rng.random((478, 3))
    landmarks[14, 1] = landmarks[13, 1] + 0.02 * (1 + np.sin(k / 5))  # a mouth that opens and closes
    weights = np.clip(rng.normal(0.3, 0.1, 52), 0, 1)
    return FaceObservation(weights, np.zeros(3), 0.9, landmarks)


def _memory(n_frames: int) -> tuple[int, int, object]:
    """(bytes retained after the frames, peak bytes above that during finish, the EDR result) for ``n_frames``."""
    rng = np.random.default_rng(0)
    rgb = np.zeros((16, 16, 3), np.uint8)
    audio = (0.3 * np.sin(np.arange(int(n_frames / FPS * AUDIO_RATE)) * 0.1)).astype(np.float32)
    inputs = EvalInputs(Path("clip.mp4"), FPS, None, {"emotion_backend": "facs"})
    tracemalloc.start()
    try:
        start = tracemalloc.get_traced_memory()[0]
        metrics = [Edr.open(inputs), EnvelopeSyncScore(inputs)]
        for k in range(n_frames):
            obs = _observation(rng, k)
            for m in metrics:
                m.on_frame(k / FPS, rgb, obs)
        del obs
        retained = tracemalloc.get_traced_memory()[0] - start
        tracemalloc.reset_peak()
        before = tracemalloc.get_traced_memory()[0]
        results = [m.finish(audio) for m in metrics]
        peak = tracemalloc.get_traced_memory()[1] - before
    finally:
        tracemalloc.stop()
    return retained, peak, results[0]


def test_metrics_keep_a_few_numbers_per_frame_not_landmarks_or_crops() -> None:
    n = 1000  # 40 s at 25 fps
    retained_1, peak_1, edr_1 = _memory(n)
    retained_2, peak_2, edr_2 = _memory(2 * n)
    assert edr_1.n_frames == n and edr_2.n_frames == 2 * n and len(edr_2.va) == 2 * n
    per_frame_retained = (retained_2 - retained_1) / n
    per_frame_peak = (peak_2 - peak_1) / n
    assert 0 < per_frame_retained < RETAINED_BOUND_BYTES, per_frame_retained
    assert per_frame_peak < FINISH_PEAK_BOUND_BYTES, per_frame_peak


def test_audio_envelope_does_not_copy_the_song() -> None:
    sr = AUDIO_RATE
    song = (0.3 * np.sin(2 * np.pi * 220 * np.arange(60 * sr) / sr)).astype(np.float32)  # 3.8 MB
    tracemalloc.start()
    try:
        envelope = audio_envelope(song, sr, 60 * 25)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 1_000_000, peak  # a float64 copy of the song alone is 7.7 MB
    # the same numbers as from a float64 song
    np.testing.assert_array_equal(envelope, audio_envelope(song.astype(np.float64), sr, 60 * 25))
