"""``evaluate``: one streamed pass over a robot video feeding every metric.

Per source frame: the MediaPipe extractor (weights, landmarks) feeds the emotion backend (EDR) and the
fidelity series. The frames are also converted to 25 fps (:mod:`~singingbot.metrics.fps_resample`) for
the two lip-sync scores: the weight-free envelope score and, when SyncNet weights are given, LSE-D/LSE-C.
Memory is bounded: frames are decoded one at a time; what is kept per frame is a few numbers (and 1024
floats per SyncNet window). The video is taken to start with the audio (its first frame at t = 0).
"""

from __future__ import annotations

import time
from collections import Counter, defaultdict
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from singingbot.errors import MissingResourceError
from singingbot.io.audio import load_audio
from singingbot.io.video import iter_frames, video_info
from singingbot.metrics.edr import EdrResult, emotion_dynamic_range
from singingbot.metrics.emotion_types import EmotionBackend
from singingbot.metrics.fidelity import Fidelity, retargeting_fidelity
from singingbot.metrics.fps_resample import FrameRateConverter
from singingbot.metrics.resources import HSEMOTION_ENV, SYNCNET_ENV, SYNCNET_SOURCE, resolve
from singingbot.metrics.sync_envelope import EnvelopeSync, audio_envelope, envelope_sync, mouth_opening
from singingbot.progress import progress
from singingbot.tracks import BlendshapeTrack, read_blendshape_csv

METRICS = ("lse", "sync", "edr", "fidelity")
SYNC_FPS = 25.0
AUDIO_RATE = 16000


@dataclass
class EvalResult:
    """Everything ``singingbot eval`` reports. ``None`` values come with a ``*_reason``."""

    video: str
    audio: str
    track: str | None
    fps: float
    n_frames: int
    n_frames_with_face: int
    duration_s: float
    lse_d: float | None = None
    lse_c: float | None = None
    av_offset: int | None = None
    lse_windows: int = 0
    lse_reason: str = ""
    sync: EnvelopeSync | None = None
    sync_reason: str = ""
    edr: float | None = None
    edr_backend: str = ""
    edr_paper_comparable: bool = False
    edr_result: EdrResult | None = None
    edr_va: np.ndarray | None = None
    edr_labels: dict[str, int] = field(default_factory=dict)
    edr_reason: str = ""
    fidelity: Fidelity | None = None
    fidelity_reason: str = ""
    timings_s: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (no per-frame arrays except the VA hull)."""
        sync = self.sync
        out: dict[str, Any] = {
            "video": self.video,
            "audio": self.audio,
            "track": self.track,
            "fps": self.fps,
            "n_frames": self.n_frames,
            "n_frames_with_face": self.n_frames_with_face,
            "duration_s": self.duration_s,
            "lse_d": self.lse_d,
            "lse_c": self.lse_c,
            "av_offset": self.av_offset,
            "lse_windows": self.lse_windows,
            "lse_reason": self.lse_reason or None,
            "envelope_sync": None
            if sync is None
            else {
                "name": "weight-free mouth-opening vs vocal envelope correlation (not LSE)",
                "correlation": sync.correlation,
                "offset_frames": sync.offset,
                "confidence": sync.confidence,
                "correlation_at_zero": sync.correlation_at_zero,
                "fps": SYNC_FPS,
                "n_frames": sync.n_frames,
                "reason": sync.reason or None,
            },
            "envelope_sync_reason": self.sync_reason or None,
            "edr": self.edr,
            "edr_backend": self.edr_backend or None,
            "edr_paper_comparable": self.edr_paper_comparable,
            "edr_points": None
            if self.edr_result is None
            else int(len(self.edr_result.kept) + len(self.edr_result.outliers)),
            "edr_outliers_removed": None if self.edr_result is None else int(len(self.edr_result.outliers)),
            "edr_hull": None if self.edr_result is None else self.edr_result.hull.round(5).tolist(),
            "edr_va_points": None if self.edr_va is None else np.round(self.edr_va, 4).tolist(),
            "edr_labels": self.edr_labels,
            "edr_reason": self.edr_reason or None,
            "fidelity": None
            if self.fidelity is None
            else {
                "channels": {
                    k: {"r": c.r, "lag_frames": c.lag, "reason": c.reason or None}
                    for k, c in self.fidelity.channels.items()
                },
                "mean_r": self.fidelity.mean_r,
                "fps": self.fidelity.fps,
                "n_frames": self.fidelity.n_frames,
            },
            "fidelity_reason": self.fidelity_reason or None,
            "timings_s": {k: round(v, 4) for k, v in self.timings_s.items()},
        }
        return out


class _Timer:
    def __init__(self) -> None:
        self.totals: dict[str, float] = defaultdict(float)

    @contextmanager
    def __call__(self, name: str) -> Iterator[None]:
        t0 = time.perf_counter()
        try:
            yield
        finally:
            self.totals[name] += time.perf_counter() - t0


def _open_lse(option: str | Path | None) -> tuple[Any, str]:
    """``(scorer, reason)``: a fresh LseScorer, or None and why LSE is unavailable."""
    path = resolve(option, SYNCNET_ENV)
    if path is None:
        return None, f"no SyncNet weights given: LSE-D/LSE-C need {SYNCNET_SOURCE}"
    try:
        from singingbot.metrics.lse_scorer import LseScorer
        from singingbot.metrics.syncnet_model import load_syncnet
    except ImportError as exc:
        raise MissingResourceError(
            f"LSE needs torch and python_speech_features ({exc.name} is missing): "
            "pip install torch==2.13.0 python_speech_features==0.6"
        ) from None
    return LseScorer(load_syncnet(path)), ""


def _open_emotion(option: str | Path | None) -> tuple[EmotionBackend | None, str]:
    path = resolve(option, HSEMOTION_ENV)
    if path is not None:
        from singingbot.metrics.emotion_hsemotion import HSEmotionVA

        return HSEmotionVA(path), ""
    from singingbot.metrics.emotion_fer import FerEmotion

    try:
        return FerEmotion(), ""
    except MissingResourceError as exc:
        return None, f"no emotion model: {exc}"


def _monotonic_ms(t: float, last: int | None) -> int:
    ms = int(round(t * 1000))
    return ms if last is None or ms > last else last + 1


def evaluate(
    video: str | Path,
    audio: str | Path,
    track: str | Path | BlendshapeTrack | None = None,
    syncnet_weights: str | Path | None = None,
    emotion_model: str | Path | None = None,
    plot: str | Path | None = None,
    metrics: tuple[str, ...] = METRICS,
    quiet: bool = True,
) -> EvalResult:
    """Compute every requested metric of a robot video in one pass.

    Parameters
    ----------
    video : path
        The robot's performance (any frame rate; the face must be visible).
    audio : path
        The song (its vocal), aligned with the video's first frame.
    track : path or BlendshapeTrack, optional
        The blendshape track that drove the robot; needed for fidelity.
    syncnet_weights : path, optional
        ``syncnet_v2.model``; default ``$SINGINGBOT_SYNCNET_WEIGHTS``; absent -> LSE unavailable.
    emotion_model : path, optional
        HSEmotion VA ONNX model; default ``$SINGINGBOT_HSEMOTION_MODEL``; absent -> the offline ``fer`` backend.
    plot : path, optional
        Write the EDR figure (PNG) there.
    metrics : tuple of str
        Subset of ``("lse", "sync", "edr", "fidelity")`` (benchmarks time them one by one).
    quiet : bool
        No progress bar.

    Returns
    -------
    EvalResult

    Raises
    ------
    VideoInputError, AudioInputError, TrackFormatError, InvalidTrackError
        Unreadable inputs.
    MissingResourceError
        A model file that was named (option or environment) cannot be loaded.
    """
    from singingbot.metrics.face_crops import SyncNetCropper, landmark_box
    from singingbot.sources.face_extractor import FaceExtractor

    unknown = set(metrics) - set(METRICS)
    if unknown:
        raise ValueError(f"unknown metrics {sorted(unknown)}; expected a subset of {METRICS}")
    timer = _Timer()
    video, audio = Path(video), Path(audio)
    info = video_info(video)
    with timer("audio"):
        samples = load_audio(audio, AUDIO_RATE)
    driving: BlendshapeTrack | None = None
    if isinstance(track, BlendshapeTrack):
        driving = track
    elif track is not None:
        driving = read_blendshape_csv(track, quiet=quiet)
    if track is None:
        track_name = None
    elif isinstance(track, BlendshapeTrack):
        track_name = str(track.metadata.get("source", "<in-memory BlendshapeTrack>"))
    else:
        track_name = str(track)
    result = EvalResult(str(video), str(audio), track_name, info.fps, 0, 0, 0.0)

    scorer, result.lse_reason = _open_lse(syncnet_weights) if "lse" in metrics else (None, "not requested")
    backend, result.edr_reason = _open_emotion(emotion_model) if "edr" in metrics else (None, "not requested")
    if backend is not None:
        result.edr_backend, result.edr_paper_comparable = backend.name, backend.paper_comparable
    want_sync = "sync" in metrics or scorer is not None
    cropper = SyncNetCropper() if scorer is not None else None
    converter: FrameRateConverter = FrameRateConverter(SYNC_FPS)
    perceived: list[np.ndarray] = []
    mouth: list[float] = []
    va: list[tuple[float, float]] = []
    labels: Counter[str] = Counter()

    def on_25fps(item: tuple[np.ndarray, Any]) -> None:
        rgb, obs = item
        h, w = rgb.shape[:2]
        with timer("sync"):
            mouth.append(np.nan if obs is None else mouth_opening(obs.landmarks, w, h))
        if cropper is not None:
            with timer("lse"):
                box = None if obs is None else landmark_box(obs.landmarks, w, h)
                for crop in cropper.push(rgb, box):
                    scorer.add_crop(crop)

    t_first: float | None = None
    last_ms: int | None = None
    frames = iter_frames(video)
    with FaceExtractor() as extractor:
        for t, rgb in progress(frames, total=info.n_frames or None, desc="eval", quiet=quiet):
            t_first = t if t_first is None else t_first
            t_rel = t - t_first
            last_ms = _monotonic_ms(t_rel, last_ms)
            with timer("face_extraction"):
                obs = extractor.detect(rgb, last_ms)
            result.n_frames += 1
            result.n_frames_with_face += obs is not None
            perceived.append(np.full(52, np.nan) if obs is None else obs.weights)
            if backend is not None and obs is not None:
                with timer("edr"):
                    frame = backend.predict(rgb, obs.landmarks)
                    va.append((frame.valence, frame.arousal))
                    labels[frame.label] += 1
            if want_sync:
                for item in converter.push(t_rel, (rgb, obs)):
                    on_25fps(item)
    if want_sync:
        for item in converter.flush():
            on_25fps(item)
    result.duration_s = result.n_frames / info.fps

    if "sync" in metrics:
        with timer("sync"):
            env = audio_envelope(samples, AUDIO_RATE, len(mouth), SYNC_FPS)
            result.sync = envelope_sync(np.array(mouth), env)
    else:
        result.sync_reason = "not requested"
    if scorer is not None:
        with timer("lse"):
            for crop in cropper.flush():
                scorer.add_crop(crop)
            if result.n_frames_with_face == 0:
                result.lse_reason = "no face found in the video"
            else:
                try:
                    scores = scorer.finish(samples)
                    result.lse_d, result.lse_c, result.av_offset = scores.lse_d, scores.lse_c, scores.av_offset
                    result.lse_windows = scores.n_windows
                except ValueError as exc:
                    result.lse_reason = str(exc)
    if backend is not None:
        with timer("edr"):
            if not va:
                result.edr_reason = "no face found in the video"
            else:
                result.edr_va = np.array(va)
                result.edr_result = emotion_dynamic_range(result.edr_va)
                result.edr = result.edr_result.area
                result.edr_labels = dict(labels.most_common())
                if plot is not None:
                    from singingbot.metrics.edr_plot import plot_edr

                    plot_edr({video.stem: result.edr_result}, plot, backend.name)
    if "fidelity" in metrics:
        if driving is None:
            result.fidelity_reason = "no driving track given (--track)"
        else:
            with timer("fidelity"):
                result.fidelity = retargeting_fidelity(np.array(perceived), info.fps, driving)
    else:
        result.fidelity_reason = "not requested"
    result.timings_s = dict(timer.totals)
    return result
