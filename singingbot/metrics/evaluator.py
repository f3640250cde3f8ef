"""``evaluate``: one streamed pass over a robot video feeding every registered metric.

Frames come from :func:`singingbot.io.frames.read_frames` (the reader ``extract`` uses: upright, times from
the first frame). Each frame goes through the MediaPipe extractor once; every metric
(:mod:`singingbot.metrics.registry`) then sees ``(t, rgb, observation)`` -- at the video's rate, or
converted to the rate it asks for (:mod:`~singingbot.metrics.fps_resample`: 25 fps for the lip-sync
scores). Memory is bounded: frames are decoded one at a time and each metric keeps what it needs (a few
numbers per frame; 1024 floats per SyncNet window); the song is streamed once into what the metrics read of it
(:class:`~singingbot.metrics.song_audio.SongAudio`: a level and a voicing degree per 25 fps frame, SyncNet's
MFCCs when LSE runs), never held whole. The video is taken to start with the audio.
"""

from __future__ import annotations

import sys
import time
from collections import defaultdict
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from singingbot.io.frames import read_frames
from singingbot.io.video import video_info
from singingbot.metrics.fps_resample import FrameRateConverter
from singingbot.metrics.metric import EvalInputs, Metric, Unavailable
from singingbot.metrics.registry import OLD_METRIC_NAMES, metric_classes, metric_name, metric_options
from singingbot.metrics.song_audio import SongAudio
from singingbot.progress import progress
from singingbot.tracks import BlendshapeTrack, read_blendshape_csv

if TYPE_CHECKING:
    from singingbot.io.video import VideoInfo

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
        """Metric ``name``'s result, or None when it is unavailable (an earlier name such as ``sync`` is accepted)."""
        outcome = self.results.get(OLD_METRIC_NAMES.get(name, name), NOT_REQUESTED)
        return None if isinstance(outcome, Unavailable) else outcome

    def reason(self, name: str) -> str:
        """Why metric ``name`` is unavailable ("" when it has a value)."""
        outcome = self.results.get(OLD_METRIC_NAMES.get(name, name), NOT_REQUESTED)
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
    metrics: Sequence[str] | None = None,
    quiet: bool = True,
    **options: Any,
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
    metrics : sequence of str, optional
        Names of registered metrics to compute (default: all; benchmarks time them one by one). An earlier name
        (``sync``) is accepted.
    quiet : bool
        No progress bar.
    **options
        The options the metrics declare (:attr:`Metric.options <singingbot.metrics.metric.Metric.options>`,
        :func:`~singingbot.metrics.registry.metric_options`; ``singingbot eval --help`` lists them).

    Returns
    -------
    EvalResult

    Raises
    ------
    TypeError
        An option no metric declares.
    VideoInputError, AudioInputError, TrackFormatError, InvalidTrackError
        Unreadable inputs.
    ConfigError
        An unknown metric name (``unknown metric 'x'; expected one of ...``) or a bad option value; a named model
        file that cannot be loaded is a MissingResourceError.
    """
    classes = metric_classes()
    wanted = _requested(classes, metrics)
    opts = _metric_options(classes, options)
    timer = _Timer()
    video, audio = Path(video), Path(audio)
    info = video_info(video)
    with timer("audio"):  # streamed: what the metrics read of the song, never the whole song
        song = SongAudio.read(audio)
    driving, track_name = _driving_track(track, quiet=quiet)
    inputs = EvalInputs(video, info.fps, driving, opts)
    result = EvalResult(str(video), str(audio), track_name, info.fps, 0, 0, 0.0)
    running = _open_metrics(classes, wanted, inputs, result)
    if any(getattr(m, "reads_mfcc", False) for m in running.values()):
        with timer("audio"):  # LSE runs (SyncNet weights given): its MFCCs, in a second streamed pass
            song = SongAudio.read(audio, mfcc=True)
    _stream(video, info, _FrameFeed(running.values(), timer), result, timer, quiet=quiet)
    result.duration_s = result.n_frames / info.fps
    _warn_long_inputs(result, audio, song.duration_s, driving, track_name)
    for name, m in running.items():
        with timer(name):
            result.results[name] = m.finish(song)
    result.results = {name: result.results[name] for name in classes}
    result.timings_s = dict(timer.totals)
    return result


def _requested(classes: Mapping[str, type[Metric]], metrics: Sequence[str] | None) -> tuple[str, ...]:
    """Registered names of the requested metrics (all when None); an unknown name raises UnknownPluginError."""
    return tuple(classes) if metrics is None else tuple(metric_name(m) for m in metrics)


def _metric_options(classes: Mapping[str, type[Metric]], given: Mapping[str, Any]) -> dict[str, Any]:
    """Every declared option (None when not given), after each metric checked the values."""
    declared = [o.name for o in metric_options(classes.values())]
    unknown = sorted(set(given) - set(declared))
    if unknown:
        raise TypeError(
            f"evaluate() got unexpected option(s) {', '.join(unknown)}; metric options: {', '.join(declared)}"
        )
    opts = {name: given.get(name) for name in declared}
    for cls in classes.values():
        cls.check_options(opts)
    return opts


def _open_metrics(
    classes: Mapping[str, type[Metric]], wanted: Sequence[str], inputs: EvalInputs, result: EvalResult
) -> dict[str, Metric]:
    """Open each wanted metric; the others, and those that cannot run, go to ``result.results`` as Unavailable."""
    running: dict[str, Metric] = {}
    for name, cls in classes.items():
        opened = cls.open(inputs) if name in wanted else NOT_REQUESTED
        if isinstance(opened, Unavailable):
            result.results[name] = opened
        else:
            running[name] = opened
    return running


class _FrameFeed:
    """Hands each decoded frame to the metrics at the source rate and, converted, to those that ask for a rate."""

    def __init__(self, metrics: Iterator[Metric] | Sequence[Metric], timer: _Timer) -> None:
        self.timer = timer
        self.at_source_rate: list[Metric] = []
        self.converted: dict[float, tuple[FrameRateConverter, list[Metric]]] = {}
        for m in metrics:
            if m.frame_rate is None:
                self.at_source_rate.append(m)
            else:
                self.converted.setdefault(m.frame_rate, (FrameRateConverter(m.frame_rate), []))[1].append(m)

    def _feed(self, targets: list[Metric], t: float, rgb: Any, obs: Any) -> None:
        for m in targets:
            with self.timer(m.name):
                m.on_frame(t, rgb, obs)

    def push(self, t: float, rgb: Any, obs: Any) -> None:
        """One decoded frame at ``t`` seconds, with its face observation or None."""
        self._feed(self.at_source_rate, t, rgb, obs)
        for converter, targets in self.converted.values():
            for frame_rgb, o in converter.push(t, (rgb, obs)):
                self._feed(targets, (converter.n_out - 1) / converter.fps, frame_rgb, o)

    def flush(self) -> None:
        """The frames the converters still hold at the end of the video."""
        for converter, targets in self.converted.values():
            for frame_rgb, o in converter.flush():
                self._feed(targets, (converter.n_out - 1) / converter.fps, frame_rgb, o)


def _stream(video: Path, info: VideoInfo, feed: _FrameFeed, result: EvalResult, timer: _Timer, *, quiet: bool) -> None:
    """Decode the video once, find the face in each frame, feed the metrics; counts frames into ``result``."""
    from singingbot.sources.face_extractor import FaceExtractor

    frames = progress(read_frames(video), total=info.n_frames or None, desc="eval", quiet=quiet)
    with FaceExtractor() as extractor:
        for frame in frames:
            with timer("face_extraction"):
                obs = extractor.detect(frame.rgb, frame.timestamp_ms)
            result.n_frames += 1
            result.n_frames_with_face += obs is not None
            feed.push(frame.t, frame.rgb, obs)
    feed.flush()


def _warn_long_inputs(
    result: EvalResult, audio: Path, audio_s: float, driving: BlendshapeTrack | None, track_name: str | None
) -> None:
    """A warning on stderr for audio or a track much longer than the video (:func:`length_mismatch_note`)."""
    for what, path, seconds in (
        ("audio", audio, audio_s),
        ("--track", Path(str(track_name)), driving.duration if driving else 0.0),
    ):
        note = length_mismatch_note(what, path, seconds, result)
        if note:
            print(note, file=sys.stderr)
