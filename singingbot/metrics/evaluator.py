"""``evaluate``: one streamed pass over a robot video feeding every registered metric.

Frames come from :func:`singingbot.io.frames.read_frames` (the reader ``extract`` uses: upright, times from
the first frame). Each frame goes through the MediaPipe extractor once; every metric
(:mod:`singingbot.metrics.registry`) then sees ``(t, rgb, observation)`` -- at the video's rate, or
converted to the rate it asks for (:mod:`~singingbot.metrics.fps_resample`: 25 fps for the lip-sync
scores). Memory is bounded: frames are decoded one at a time and each metric keeps what it needs (a few
numbers per frame; 1024 floats per SyncNet window). The video is taken to start with the audio.
"""

from __future__ import annotations

import sys
import time
from collections import defaultdict
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from singingbot.errors import ConfigError
from singingbot.io.audio import load_audio
from singingbot.io.frames import read_frames
from singingbot.io.video import video_info
from singingbot.metrics.fps_resample import FrameRateConverter
from singingbot.metrics.metric import EvalInputs, Metric, Unavailable
from singingbot.metrics.registry import metric_classes
from singingbot.progress import progress
from singingbot.tracks import BlendshapeTrack, read_blendshape_csv

AUDIO_RATE = 16000
NOT_REQUESTED = Unavailable("not requested")


@dataclass
class EvalResult:
    """Everything ``singingbot eval`` reports.

    Attributes
    ----------
    video, audio, track : str
        Inputs (``track`` None without ``--track``).
    fps : float
    n_frames, n_frames_with_face : int
    duration_s : float
    results : dict
        ``{metric name: its result, or Unavailable(reason)}`` for every registered metric.
    timings_s : dict
        Seconds per stage (``audio``, ``face_extraction``) and per metric name.
    """

    video: str
    audio: str
    track: str | None
    fps: float
    n_frames: int
    n_frames_with_face: int
    duration_s: float
    results: dict[str, Any] = field(default_factory=dict)
    timings_s: dict[str, float] = field(default_factory=dict)

    def value(self, name: str) -> Any:
        """Metric ``name``'s result, or None when it is unavailable."""
        outcome = self.results.get(name, NOT_REQUESTED)
        return None if isinstance(outcome, Unavailable) else outcome

    def reason(self, name: str) -> str:
        """Why metric ``name`` is unavailable ("" when it has a value)."""
        outcome = self.results.get(name, NOT_REQUESTED)
        return outcome.reason if isinstance(outcome, Unavailable) else ""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary: the inputs, then each metric's keys (:meth:`Metric.to_json`), then timings."""
        out: dict[str, Any] = {
            "video": self.video,
            "audio": self.audio,
            "track": self.track,
            "fps": self.fps,
            "n_frames": self.n_frames,
            "n_frames_with_face": self.n_frames_with_face,
            "duration_s": self.duration_s,
        }
        for name, cls in metric_classes().items():
            if name in self.results:
                out.update(cls.to_json(self.results[name]))
        out["timings_s"] = {k: round(v, 4) for k, v in self.timings_s.items()}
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


LENGTH_SLACK_S = 1.0
"""Audio or a track longer than the video by more than this (and more than 10 %) is said: most of it is unscored."""


def length_mismatch_note(what: str, path: Path, seconds: float, result: EvalResult) -> str | None:
    """One warning line when ``what`` (``audio`` / ``--track``) at ``path`` is much longer than the video."""
    video_s = result.duration_s
    if seconds - video_s <= max(LENGTH_SLACK_S, 0.1 * video_s):
        return None
    return (
        f"{path}: warning: {what} is {seconds:.2f} s but the video {result.video} is {video_s:.2f} s; "
        f"only the first {video_s:.2f} s are scored (wrong file, or a cut video?)"
    )


def _driving_track(
    track: str | Path | BlendshapeTrack | None, *, quiet: bool
) -> tuple[BlendshapeTrack | None, str | None]:
    if track is None:
        return None, None
    if isinstance(track, BlendshapeTrack):
        return track, str(track.metadata.get("source", "<in-memory BlendshapeTrack>"))
    return read_blendshape_csv(track, quiet=quiet), str(track)


def evaluate(
    video: str | Path,
    audio: str | Path,
    *,
    track: str | Path | BlendshapeTrack | None = None,
    syncnet_weights: str | Path | None = None,
    emotion_model: str | Path | None = None,
    emotion_backend: str | None = None,
    plot: str | Path | None = None,
    metrics: Sequence[str] | None = None,
    quiet: bool = True,
) -> EvalResult:
    """Compute every requested metric of a robot video in one pass.

    Parameters
    ----------
    video : path
        The robot's performance (any frame rate and display rotation; the face must be visible).
    audio : path
        The song (its vocal), aligned with the video's first frame.
    track : path or BlendshapeTrack, optional
        The blendshape track that drove the robot; needed for fidelity.
    syncnet_weights : path, optional
        ``syncnet_v2.model``; default ``$SINGINGBOT_SYNCNET_WEIGHTS``; absent -> LSE unavailable.
    emotion_model : path, optional
        HSEmotion VA ONNX model; default ``$SINGINGBOT_HSEMOTION_MODEL``.
    emotion_backend : str, optional
        ``facs`` (offline default), ``fer`` or ``hsemotion``
        (:mod:`~singingbot.metrics.emotion_recognition.registry`); default ``$SINGINGBOT_EMOTION_BACKEND``, else
        ``hsemotion`` when a model is named, else ``facs``.
    plot : path, optional
        Write the EDR figure (PNG) there.
    metrics : sequence of str, optional
        Names of registered metrics to compute (default: all; benchmarks time them one by one).
    quiet : bool
        No progress bar.

    Returns
    -------
    EvalResult

    Raises
    ------
    VideoInputError, AudioInputError, TrackFormatError, InvalidTrackError
        Unreadable inputs.
    ConfigError
        An unknown metric or emotion backend name.
    MissingResourceError
        A model file that was named (option or environment) cannot be loaded.
    """
    from singingbot.sources.face_extractor import FaceExtractor

    classes = metric_classes()
    wanted = tuple(classes) if metrics is None else tuple(metrics)
    unknown = sorted(set(wanted) - set(classes))
    if unknown:
        raise ConfigError(f"unknown metrics {unknown}; expected a subset of {list(classes)}")
    from singingbot.metrics.emotion_recognition.registry import backend_name

    backend_name(emotion_backend, emotion_model)  # an unknown name fails before any work
    timer = _Timer()
    video, audio = Path(video), Path(audio)
    info = video_info(video)
    with timer("audio"):
        samples = load_audio(audio, sample_rate=AUDIO_RATE)
    driving, track_name = _driving_track(track, quiet=quiet)
    options = {
        "syncnet_weights": syncnet_weights,
        "emotion_model": emotion_model,
        "emotion_backend": emotion_backend,
        "plot": plot,
    }
    inputs = EvalInputs(video, info.fps, driving, options)
    result = EvalResult(str(video), str(audio), track_name, info.fps, 0, 0, 0.0)

    running: dict[str, Metric] = {}
    for name, cls in classes.items():
        opened = cls.open(inputs) if name in wanted else NOT_REQUESTED
        if isinstance(opened, Unavailable):
            result.results[name] = opened
        else:
            running[name] = opened
    at_source_rate = [m for m in running.values() if m.frame_rate is None]
    converted: dict[float, tuple[FrameRateConverter, list[Metric]]] = {}
    for m in running.values():
        if m.frame_rate is not None:
            converted.setdefault(m.frame_rate, (FrameRateConverter(m.frame_rate), []))[1].append(m)

    def feed(targets: list[Metric], t: float, rgb: Any, obs: Any) -> None:
        for m in targets:
            with timer(m.name):
                m.on_frame(t, rgb, obs)

    frames = progress(read_frames(video), total=info.n_frames or None, desc="eval", quiet=quiet)
    with FaceExtractor() as extractor:
        for frame in frames:
            with timer("face_extraction"):
                obs = extractor.detect(frame.rgb, frame.timestamp_ms)
            result.n_frames += 1
            result.n_frames_with_face += obs is not None
            feed(at_source_rate, frame.t, frame.rgb, obs)
            for converter, targets in converted.values():
                for rgb, o in converter.push(frame.t, (frame.rgb, obs)):
                    feed(targets, (converter.n_out - 1) / converter.fps, rgb, o)
    for converter, targets in converted.values():
        for rgb, o in converter.flush():
            feed(targets, (converter.n_out - 1) / converter.fps, rgb, o)
    result.duration_s = result.n_frames / info.fps
    for what, seconds in (("audio", len(samples) / AUDIO_RATE), ("--track", driving.duration if driving else 0.0)):
        note = length_mismatch_note(what, Path(audio if what == "audio" else str(track_name)), seconds, result)
        if note:
            print(note, file=sys.stderr)

    for name, m in running.items():
        with timer(name):
            result.results[name] = m.finish(samples)
    result.results = {name: result.results[name] for name in classes}
    result.timings_s = dict(timer.totals)
    return result
