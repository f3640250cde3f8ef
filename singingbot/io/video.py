"""Video reading (streamed, RGB uint8) and H.264 mp4 writing with an optional audio track (PyAV)."""

import contextlib
import queue
import threading
from collections.abc import Iterator
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from types import TracebackType
from typing import Any

import av
import numpy as np

from singingbot.errors import VideoInputError
from singingbot.io.audio import iter_audio_blocks
from singingbot.io.damage import DamageReport, declared_seconds, demux_packets, media_error_words
from singingbot.io.outputs import AtomicFile


@dataclass(frozen=True)
class VideoInfo:
    """Facts about a video file's first video stream."""

    fps: float
    n_frames: int
    width: int
    height: int
    has_audio: bool

    @property
    def duration(self) -> float:
        return self.n_frames / self.fps


def _open(path: Path) -> "av.container.InputContainer":
    if not path.exists():
        raise VideoInputError(f"{path}: video file not found")
    if path.is_dir():
        raise VideoInputError(f"{path}: is a folder, expected a video file")
    if path.stat().st_size == 0:
        raise VideoInputError(f"{path}: video file is empty (0 bytes)")
    try:
        container = av.open(str(path))
    except Exception as exc:  # PyAV raises InvalidDataError, ValueError, ...
        raise VideoInputError(f"{path}: cannot open as video: {media_error_words(exc)}") from None
    if not container.streams.video:
        container.close()
        raise VideoInputError(f"{path}: no video stream in this file")
    return container


MAX_PLAUSIBLE_FPS = 240.0
"""A header frame rate above this is taken for a time base, and the rate is measured from the timestamps."""


def _measured_fps(container: "av.container.InputContainer", stream: "av.video.stream.VideoStream") -> float:
    """Frames per second from the mean step of the first 120 packets' timestamps, jumps left out (0: unknown)."""
    pts = []
    try:
        for packet in container.demux(stream):
            if packet.pts is not None and packet.size:
                pts.append(packet.pts)
            if len(pts) >= 120:
                break
    except Exception:  # noqa: BLE001 - unreadable: the header's rate stays
        return 0.0
    finally:
        container.seek(0)
    steps = np.diff(np.sort(np.array(pts, dtype=np.float64)))
    steps = steps[steps > 0]
    if not len(steps) or not stream.time_base:
        return 0.0
    steps = steps[steps <= 4 * np.median(steps)]  # a timestamp jump is not a frame step; variable steps average
    return 1.0 / float(np.mean(steps) * stream.time_base)


def video_info(path: str | Path) -> VideoInfo:
    """Frame rate, frame count (from the container, or counted), size and audio presence."""
    path = Path(path)
    with _open(path) as container:
        stream = container.streams.video[0]
        rate = stream.average_rate or stream.guessed_rate
        fps = float(rate) if rate else 0.0
        if not 1.0 <= fps <= MAX_PLAUSIBLE_FPS:  # a header rate that is the time base (e.g. 1000 in mkv): measure it
            fps = _measured_fps(container, stream) or fps
        n = int(stream.frames or 0)
        if n == 0 and stream.duration and stream.time_base and fps:
            n = int(round(float(stream.duration * stream.time_base) * fps))
        if n == 0 and container.duration and fps:  # e.g. Matroska: only the container has a duration
            n = int(round(container.duration / 1_000_000 * fps))
        info = VideoInfo(fps, n, stream.codec_context.width, stream.codec_context.height, bool(container.streams.audio))
    if info.fps <= 0:
        raise VideoInputError(f"{path}: the video stream has no frame rate")
    return info


class _ReadEnough(Exception):
    """Internal: ``iter_frames`` reached its ``until_s``."""


def iter_frames(path: str | Path, *, until_s: float | None = None) -> Iterator[tuple[float, np.ndarray]]:
    """Yield ``(time_seconds, rgb)`` for every frame, one at a time; rgb is (H, W, 3) uint8.

    ``until_s``: stop after the first frame at or past this time (seconds), saying what was lost up to there
    (a caller that breaks out of the loop early instead gets no warning line).

    Decoded packet by packet, reading around damage (:mod:`singingbot.io.damage`): a packet that fails to
    decode is replaced by the frame before it (the first good frame, for damage at the start) at the lost
    packet's own time, so later frames keep their times. One stderr line per file says what was lost.

    Raises
    ------
    VideoInputError
        No frame could be decoded, or more than :data:`~singingbot.io.damage.MAX_LOST_FRACTION` was lost
        (raised when the stream has been read).
    """
    path = Path(path)
    container = _open(path)
    report = DamageReport(path, "video")
    timeline: _FrameTimeline | None = None
    try:
        stream = container.streams.video[0]
        stream.thread_type = "AUTO"
        report.declared_s = declared_seconds(container, stream)
        rate = stream.average_rate or stream.guessed_rate
        timeline = _FrameTimeline(report, stream.time_base, 1.0 / float(rate) if rate else 1.0 / 30.0)
        yield from timeline.frames(demux_packets(container, stream, report), until_s=until_s)
    except _ReadEnough:
        assert timeline is not None
        report.finish_early(timeline.span())
        return
    finally:
        container.close()
    if not timeline.got:
        raise VideoInputError(f"{path}: the video holds no decodable frames")
    report.finish(timeline.span())


class _FrameTimeline:
    """Decoded frames at their times, with each lost packet's time filled by the frame before it."""

    def __init__(self, report: DamageReport, time_base: Any, period: float) -> None:
        self.report, self.tb, self.period = report, time_base, period
        self.lost: list[float] = []  # times of skipped packets not yet replaced by a held frame
        # pts -> send order of packets given to the decoder that have not come out as a frame yet
        self.sent: dict[int, int] = {}
        self.n_sent = 0
        self.track_sent = True  # off when frames do not carry their packet's pts (then only failed packets count)
        self.last: np.ndarray | None = None
        self.got = 0
        self.t_first: float | None = None
        self.t_last: float | None = None

    def span(self) -> float:
        """Seconds from the first frame to the end of the last (or of the last lost packet)."""
        return max((self.t_last or 0.0) - (self.t_first or 0.0) + self.period, self.report.lost_end)

    def held_until(self, t: float, rgb: np.ndarray) -> Iterator[tuple[float, np.ndarray]]:
        """The held frame at every lost time before ``t``."""
        due = sorted(x for x in self.lost if x < t - 1e-6)
        self.lost = [x for x in self.lost if x >= t - 1e-6]
        for x in due:
            if self.t_last is None or x > self.t_last + 1e-6:
                yield x, (self.last if self.last is not None else rgb)

    def dropped_before(self, pts: int | None, *, end: bool = False) -> None:
        """Packets before ``pts`` that the decoder swallowed without a frame (damage it concealed by dropping)."""
        if not self.track_sent or not self.tb:
            return
        if not end and (pts is None or pts not in self.sent):
            self.track_sent = False
            return
        # sent before this frame's packet and stamped before it (B-frames are sent before earlier-stamped frames;
        # after timestamps that go backwards, packets stamped earlier are sent later)
        order = self.sent.get(pts, 0) if pts is not None else 0
        for q in sorted(q for q, k in self.sent.items() if end or (q < pts and k < order)):
            del self.sent[q]
            self.report.skip(float(q * self.tb), self.period)
            self.lost.append(float(q * self.tb))
        if pts is not None:
            self.sent.pop(pts, None)

    def frames(self, packets: Iterator[Any], *, until_s: float | None) -> Iterator[tuple[float, np.ndarray]]:
        """``(time, rgb)`` of every frame of ``packets`` and of every lost packet; raises _ReadEnough at ``until_s``."""
        tb, period = self.tb, self.period
        for packet in packets:
            try:
                frames = packet.decode()
            except Exception:  # noqa: BLE001 - a damaged packet: the frame before is held in its place
                t = float(packet.pts * tb) if packet.pts is not None and tb else (self.t_last or 0.0) + period
                self.report.skip(t, period)
                self.lost.append(t)
                continue
            if packet.pts is not None and packet.size:
                self.sent[int(packet.pts)] = self.n_sent
                self.n_sent += 1
            for frame in frames:
                self.dropped_before(frame.pts)
                t_last = self.t_last
                t = float(frame.time) if frame.time is not None else (t_last + period if t_last is not None else 0.0)
                if t_last is not None and t < t_last - 1e-9:
                    self.report.backwards += 1  # kept in file order (read_frames keeps the clock increasing)
                rgb = frame.to_ndarray(format="rgb24")
                if self.t_first is None:
                    self.t_first = min([t, *self.lost])
                    self.report.origin = self.t_first
                yield from self.held_until(t, rgb)
                self.got += 1
                self.last, self.t_last = rgb, t
                yield t, rgb
                if until_s is not None and t >= until_s - 1e-9:
                    raise _ReadEnough
        if self.last is not None:
            self.dropped_before(None, end=True)
            yield from self.held_until(float("inf"), self.last)


_AUDIO_DONE = object()


class Mp4Writer:
    """Write RGB frames to an H.264 (yuv420p) mp4, optionally muxing a song as AAC audio.

    Use as a context manager; frames must all have the size given at construction.
    Width and height must be even (H.264 4:2:0). The video is written to a temporary name in the same folder
    and renamed onto ``path`` only when :meth:`close` completes; an exception (or Ctrl-C) inside the ``with``
    removes it, leaving ``path`` as it was.

    Encoder settings: libx264 ``preset`` ``ultrafast`` at ``crf`` 20. Measured on sim frames
    (docs/performance.md): 2.4 ms CPU per 256 px frame against 5.7 ms for ``veryfast`` (6.6 vs 16.0 at 512 px),
    with a higher PSNR (37.8 vs 36.1 dB: the rate control spends more bits) and ~2x the file size
    (~100 kB per second at 256 px). It is still H.264 in yuv420p with AAC audio, and ``movflags=+faststart``
    puts the index first so browsers start playing before the whole file has loaded. The song is decoded,
    resampled and AAC-encoded block by block in a background thread while the frames come in; its packets are
    muxed along with the frames (up to 1 s ahead of them, at most :attr:`AUDIO_QUEUE` waiting), so memory stays
    bounded whatever the song's length.
    """

    AUDIO_RATE = 44100
    PRESET = "ultrafast"
    AUDIO_QUEUE = 256
    """Encoded audio packets waiting to be muxed (~6 s of AAC): the song is streamed, never held whole."""

    def __init__(
        self,
        path: str | Path,
        fps: float,
        width: int,
        height: int,
        audio: str | Path | None = None,
        crf: int = 20,
        metadata: dict[str, str] | None = None,
        preset: str = PRESET,
    ):
        if width % 2 or height % 2:
            raise ValueError(f"H.264 needs even frame sizes, got {width}x{height}")
        self.path = Path(path)
        self._audio = Path(audio) if audio is not None else None
        self._file = AtomicFile(self.path)
        try:
            self._container = av.open(str(self._file.tmp), mode="w", options={"movflags": "+faststart"})
        except OSError as exc:
            raise self._file.failed(exc) from None
        for key, value in (metadata or {}).items():  # container tags, e.g. {"comment": "what made this video"}
            self._container.metadata[key] = value
        self._fps = float(fps)
        self._video = self._container.add_stream("libx264", rate=Fraction(fps).limit_denominator(1001))
        self._video.width, self._video.height = width, height
        self._video.pix_fmt = "yuv420p"
        self._video.options = {"crf": str(crf), "preset": preset}
        self._audio_stream = None
        if self._audio is not None:  # streams must all exist before the first packet is muxed
            self._audio_stream = self._container.add_stream("aac", rate=self.AUDIO_RATE)
            self._audio_stream.layout = "mono"
        self._audio_queue: queue.Queue = queue.Queue(maxsize=self.AUDIO_QUEUE)
        self._audio_stop = threading.Event()
        self._audio_next: object = None  # the packet taken from the queue and not muxed yet
        self._audio_thread: threading.Thread | None = None
        if self._audio_stream is not None:
            self._audio_thread = threading.Thread(target=self._encode_audio, name="singingbot-aac", daemon=True)
            self._audio_thread.start()
        self.frames_written = 0

    def write(self, rgb: np.ndarray) -> None:
        """Append one (H, W, 3) uint8 frame.

        Raises OutputPathError (the temporary file removed) when the disk is full or the file cannot be written.
        """
        frame = av.VideoFrame.from_ndarray(np.ascontiguousarray(rgb, dtype=np.uint8), format="rgb24")
        with self._aborting():
            for packet in self._video.encode(frame):
                self._container.mux(packet)
            self._mux_audio(until=(self.frames_written + 1) / self._fps + 1.0)
        self.frames_written += 1

    @contextlib.contextmanager
    def _aborting(self) -> Iterator[None]:
        """Abort the file on any failure inside; a write error (e.g. a full disk) becomes the output's one-line error."""
        try:
            yield
        except OSError as exc:
            self.abort()
            raise self._file.failed(exc) from None
        except BaseException:
            self.abort()
            raise

    def _put(self, item: object) -> bool:
        """Queue ``item`` for the muxer (waits while the queue is full); False once the writer was aborted."""
        while not self._audio_stop.is_set():
            try:
                self._audio_queue.put(item, timeout=0.1)
                return True
            except queue.Full:
                continue
        return False

    def _encode_audio(self) -> None:
        """Decode, resample and AAC-encode the song block by block (the audio thread); packets go to the queue."""
        sr = self.AUDIO_RATE
        stream = self._audio_stream
        chunk = 1024
        start = 0
        try:
            for block in iter_audio_blocks(self._audio, sample_rate=sr, block_seconds=10.0):
                block = np.asarray(block, dtype=np.float32)
                for k in range(0, len(block), chunk):
                    frame = av.AudioFrame.from_ndarray(block[None, k : k + chunk].copy(), format="fltp", layout="mono")
                    frame.sample_rate = sr
                    frame.pts = start + k
                    for packet in stream.encode(frame):
                        if not self._put(packet):
                            return
                start += len(block)
            for packet in stream.encode(None):
                if not self._put(packet):
                    return
            self._put(_AUDIO_DONE)
        except BaseException as exc:  # noqa: BLE001 - raised in the writer's thread by _mux_audio
            self._put(exc)

    def _mux_audio(self, *, until: float | None) -> None:
        """Mux the song's packets up to ``until`` seconds (None: all of them, waiting for the audio thread)."""
        if self._audio_thread is None:
            return
        while True:
            if self._audio_next is None:
                try:
                    self._audio_next = self._audio_queue.get(block=until is None, timeout=None)
                except queue.Empty:
                    return
            item = self._audio_next
            if item is _AUDIO_DONE:
                return
            if isinstance(item, BaseException):
                self._audio_next = _AUDIO_DONE
                raise item
            if until is not None and item.pts is not None and float(item.pts * item.time_base) > until:
                return
            self._container.mux(item)
            self._audio_next = None

    def _stop_audio(self) -> None:
        if self._audio_thread is not None:
            self._audio_stop.set()
            self._audio_thread.join(timeout=10)
            self._audio_thread = None

    def close(self) -> None:
        """Flush the encoder, mux the audio and rename the finished file onto ``path``."""
        with self._aborting():
            for packet in self._video.encode(None):
                self._container.mux(packet)
            self._mux_audio(until=None)
            self._stop_audio()
            self._container.close()
        self._file.commit()

    def abort(self) -> None:
        """Stop writing and remove the temporary file; ``path`` keeps its old content (or stays absent)."""
        self._stop_audio()
        try:
            self._container.close()
        except Exception:  # closing a half-written container may fail; the file is removed anyway
            pass
        self._file.discard()

    def __enter__(self) -> "Mp4Writer":
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()
