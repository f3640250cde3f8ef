"""Audio reading: any soundfile/FFmpeg-readable file -> mono float32 at a chosen rate.

Stereo and multi-channel files are averaged to mono. Other sample rates are resampled with a
polyphase filter (``scipy.signal.resample_poly``'s numbers, computed by :mod:`singingbot.dsp.resample`). Files
whose container libsndfile cannot read (mp4, m4a, ...) are decoded with PyAV. A silent file is returned as is (all zeros); callers decide
what silence means for them.

A truncated file (a WAV whose header declares more samples than the file holds, or any file that
decodes to fewer samples than its header says) is used with the samples present, after one
stderr line per file saying both lengths: the audio there is valid, only its end is missing.
"""

import sys
from collections.abc import Iterator
from dataclasses import dataclass
from math import gcd
from pathlib import Path
from typing import Any

import numpy as np
import soundfile as sf

from singingbot.errors import AudioInputError
from singingbot.io.outputs import atomic_output


@dataclass(frozen=True)
class AudioInfo:
    """Facts about an audio file without decoding it all."""

    sample_rate: int
    channels: int
    frames: int

    @property
    def duration(self) -> float:
        """Seconds."""
        return self.frames / self.sample_rate


def _check_path(path: Path) -> None:
    if not path.exists():
        raise AudioInputError(f"{path}: audio file not found")
    if path.is_dir():
        raise AudioInputError(f"{path}: is a folder, expected an audio file")
    if path.stat().st_size == 0:
        raise AudioInputError(f"{path}: audio file is empty (0 bytes)")


_TRUNCATION_SAID: set[tuple[str, int]] = set()
_WAV_SIZE_UNKNOWN = (0, 0xFFFFFFFF)  # data sizes streaming writers leave in the header


def declared_wav_frames(path: str | Path) -> int | None:
    """Sample frames the ``data`` chunk of a RIFF/WAVE header declares.

    None when the file is not a plain WAV or the size is a streaming placeholder (0 or 0xFFFFFFFF).
    """
    try:
        with open(path, "rb") as f:
            head = f.read(12)
            if len(head) < 12 or head[:4] != b"RIFF" or head[8:12] != b"WAVE":
                return None
            block_align = 0
            while len(chunk := f.read(8)) == 8:
                size = int.from_bytes(chunk[4:], "little")
                if chunk[:4] == b"data":
                    return None if not block_align or size in _WAV_SIZE_UNKNOWN else size // block_align
                body = f.read(size + size % 2) if chunk[:4] == b"fmt " else f.seek(size + size % 2, 1)
                if chunk[:4] == b"fmt " and len(body) >= 14:
                    block_align = int.from_bytes(body[12:14], "little")
    except OSError:
        return None
    return None


def _say_truncated(path: Path, header_s: float, real_s: float) -> None:
    key = (str(path.resolve()), path.stat().st_size)
    if key in _TRUNCATION_SAID:
        return
    _TRUNCATION_SAID.add(key)
    print(
        f"{path}: warning: the header says {header_s:.2f} s of audio but the file holds {real_s:.2f} s "
        f"(truncated?); using the {real_s:.2f} s present",
        file=sys.stderr,
    )


def _last_frame_readable(path: Path, frames: int) -> bool:
    """Whether the frame the header says is last can be read (a cheap seek for formats with a seek table)."""
    try:
        with sf.SoundFile(str(path)) as f:
            f.seek(frames - 1)
            return len(f.read(1)) == 1
    except (sf.LibsndfileError, RuntimeError):
        return False


@dataclass(frozen=True)
class _WavLayout:
    """A PCM/float WAV whose ``data`` chunk runs to the end of the file."""

    offset: int  # of the first sample byte
    frames: int  # real sample frames (from the file size)
    declared: int  # what the header says
    sample_rate: int
    channels: int
    bits: int
    is_float: bool


_SAID_SIZE: set[tuple[str, int]] = set()


def _wav_header_short(path: Path) -> _WavLayout | None:
    """The layout of a WAV whose header declares fewer samples than its last chunk, ``data``, holds (a writer that
    never updated the size: 0, 0xFFFFFFFF or a stale count); None for every other file."""
    try:
        with open(path, "rb") as f:
            head = f.read(12)
            if len(head) < 12 or head[:4] != b"RIFF" or head[8:12] != b"WAVE":
                return None
            fmt = None
            while len(chunk := f.read(8)) == 8:
                size = int.from_bytes(chunk[4:], "little")
                if chunk[:4] == b"fmt ":
                    body = f.read(size + size % 2)
                    if len(body) < 16:
                        return None
                    tag, ch, sr = (int.from_bytes(body[a:b], "little") for a, b in ((0, 2), (2, 4), (4, 8)))
                    bits = int.from_bytes(body[14:16], "little")
                    if tag == 0xFFFE and len(body) >= 26:  # WAVE_FORMAT_EXTENSIBLE: the sub-format's tag
                        tag = int.from_bytes(body[24:26], "little")
                    fmt = (tag, ch, sr, bits)
                elif chunk[:4] == b"data":
                    if fmt is None or fmt[0] not in (1, 3) or fmt[1] < 1 or fmt[3] not in (8, 16, 24, 32, 64):
                        return None
                    tag, ch, sr, bits = fmt
                    align = ch * bits // 8
                    offset = f.tell()
                    real = (path.stat().st_size - offset) // align
                    if size == 0xFFFFFFFF:  # the streaming placeholder: libsndfile reads such a file to its end
                        return None
                    declared = size // align
                    if real <= declared or _chunk_follows(f, offset + declared * align + (declared * align) % 2):
                        return None  # complete, or the declared data is followed by a proper chunk (LIST, ...)
                    return _WavLayout(offset, real, declared, sr, ch, bits, tag == 3)
                else:
                    f.seek(size + size % 2, 1)
    except OSError:
        return None
    return None


def _chunk_follows(f: Any, at: int) -> bool:
    """Whether a RIFF chunk header (four printable ASCII bytes, a size that fits the file) starts at ``at``."""
    f.seek(0, 2)
    end = f.tell()
    f.seek(at)
    head = f.read(8)
    if len(head) < 8:
        return False
    return all(32 <= b < 127 for b in head[:4]) and at + 8 + int.from_bytes(head[4:], "little") <= end + 1


def _read_wav_raw(path: Path, w: _WavLayout) -> np.ndarray:
    """All the samples of a WAV with a short header, (frames, channels) float32 in [-1, 1]."""
    n = w.frames * w.channels
    if w.is_float:
        data = np.fromfile(path, dtype="<f4" if w.bits == 32 else "<f8", count=n, offset=w.offset).astype(np.float32)
    elif w.bits == 8:
        data = (np.fromfile(path, dtype=np.uint8, count=n, offset=w.offset).astype(np.float32) - 128) / 128
    elif w.bits == 24:
        raw = np.fromfile(path, dtype=np.uint8, count=3 * n, offset=w.offset).reshape(-1, 3).astype(np.int32)
        val = raw[:, 0] | (raw[:, 1] << 8) | (raw[:, 2] << 16)
        data = (np.where(val >= 1 << 23, val - (1 << 24), val) / float(1 << 23)).astype(np.float32)
    else:
        dtype = {16: "<i2", 32: "<i4", 64: "<i8"}[w.bits]
        data = (np.fromfile(path, dtype=dtype, count=n, offset=w.offset) / float(2 ** (w.bits - 1))).astype(np.float32)
    key = (str(path.resolve()), path.stat().st_size)
    if key not in _SAID_SIZE:
        _SAID_SIZE.add(key)
        print(
            f"{path}: warning: the WAV header says {w.declared / w.sample_rate:.2f} s of audio but the file holds "
            f"{w.frames / w.sample_rate:.2f} s (the writer did not update its size field); reading all "
            f"{w.frames / w.sample_rate:.2f} s",
            file=sys.stderr,
        )
    return data.reshape(-1, w.channels)


CANCEL_RATIO = 0.05
"""Channels whose mix has less than this share of their own RMS cancel each other (R = -L, a phase-inverted
stereo file): mixing them to mono would make silence, so the first channel is used instead, with a note."""
_SAID_CANCEL: set[str] = set()


def to_mono(path: Path, data: np.ndarray) -> np.ndarray:
    """(frames, channels) -> (frames,): the mean of the channels, or the first one if they cancel (a note)."""
    if data.ndim == 1 or data.shape[1] == 1:
        return data.reshape(len(data), -1)[:, 0]
    mix = data.mean(axis=1)
    own = float(np.mean(np.square(data, dtype=np.float64))) if data.size else 0.0
    if _cancelling(path, data.shape[1], own, float(np.mean(np.square(mix, dtype=np.float64))) if mix.size else 0.0):
        return np.ascontiguousarray(data[:, 0])
    return mix


def _cancelling(path: Path, channels: int, own_power: float, mix_power: float) -> bool:
    """Whether the channels cancel in their mix (mean squares given); says so once per file."""
    if own_power <= 1e-8 or mix_power >= CANCEL_RATIO**2 * own_power:
        return False
    if str(path) not in _SAID_CANCEL:
        _SAID_CANCEL.add(str(path))
        print(
            f"{path}: warning: its {channels} channels cancel when mixed to mono (one is the other inverted); "
            "using the first channel",
            file=sys.stderr,
        )
    return True


def _header_length_known(path: Path) -> bool:
    """Whether libsndfile reads a length from the header (then a cut file is said against it)."""
    try:
        return sf.info(str(path)).frames > 0
    except (sf.LibsndfileError, RuntimeError, TypeError):
        return False


def audio_info(path: str | Path) -> AudioInfo:
    """Sample rate, channel count and length of an audio file (the samples present, if it is truncated; all of
    them, if a WAV header declares fewer)."""
    path = Path(path)
    _check_path(path)
    short = _wav_header_short(path)
    if short is not None:
        return AudioInfo(short.sample_rate, short.channels, short.frames)
    try:
        info = sf.info(str(path))
        result = AudioInfo(int(info.samplerate), int(info.channels), int(info.frames))
        declared = declared_wav_frames(path)
        if declared is not None and declared > result.frames:
            _say_truncated(path, declared / result.sample_rate, result.duration)
        if info.format == "FLAC" and result.frames and not _last_frame_readable(path, result.frames):
            samples, sr = _decode_with_av(path, cut_said=True)  # a cut FLAC: its STREAMINFO length is not there
            _say_truncated(path, result.duration, len(samples) / sr)
            return AudioInfo(sr, result.channels, len(samples))
        return result
    except (sf.LibsndfileError, RuntimeError, TypeError):
        samples, sr = _decode_with_av(path)
        return AudioInfo(sr, 1, len(samples))


MAX_FILLED_GAP_S = 30.0
"""A forward timestamp jump up to this long is filled with silence (audio belongs at its time); a longer one is
taken for a broken timestamp and the audio continues without a gap."""


def _frame_channels(frame: Any) -> np.ndarray:
    """(samples, channels) float32 in [-1, 1] from any PyAV sample format (planar or packed)."""
    arr = frame.to_ndarray()
    kind = frame.format.name.rstrip("p")
    if kind == "u8":
        arr = (arr.astype(np.float32) - 128.0) / 128.0
    elif kind == "s16":
        arr = arr.astype(np.float32) / 32768.0
    elif kind == "s32":
        arr = arr.astype(np.float32) / 2147483648.0
    elif kind == "s64":
        arr = arr.astype(np.float32) / 9.223372036854776e18
    else:
        arr = arr.astype(np.float32)
    if frame.format.is_planar:
        return arr.T
    return arr.reshape(-1, frame.layout.nb_channels)


class _TimedSamples:
    """Decoded audio frames placed at their timestamps: a forward gap (up to :data:`MAX_FILLED_GAP_S`) is
    filled with silence; the mono mix is kept, and the first channel alone in case the channels cancel."""

    def __init__(self, sr: int, time_base: Any, origin: float | None, report: Any) -> None:
        self.sr, self.tb, self.origin, self.report = sr, time_base, origin, report
        self.chunks: list[np.ndarray] = []
        self.firsts: list[np.ndarray] = []  # the first channel alone
        self.power = [0.0, 0.0, 0]  # sum of squares over all channels, over the mix; samples
        self.channels = 1
        self.pos = 0
        self.tol = max(2, sr // 500)  # 2 ms: rounding of timestamps, not a gap
        self.max_gap = int(MAX_FILLED_GAP_S * sr)

    def place(self, frame: Any) -> None:
        data = _frame_channels(frame)
        mono = data.mean(axis=1)
        self.channels = data.shape[1]
        if self.channels > 1:
            self.power[0] += float(np.mean(np.square(data, dtype=np.float64))) * len(data)
            self.power[1] += float(np.square(mono, dtype=np.float64).sum())
            self.power[2] += len(data)
        if frame.pts is not None and self.tb and self.origin is not None:
            gap = int(round((float(frame.pts * self.tb) - self.origin) * self.sr)) - self.pos
            if self.tol < gap <= self.max_gap:
                self.chunks.append(np.zeros(gap, dtype=np.float32))
                if self.channels > 1:
                    self.firsts.append(self.chunks[-1])
                self.pos += gap
            elif gap < -self.tol:
                self.report.backwards += 1
        self.chunks.append(mono)
        if self.channels > 1:
            self.firsts.append(np.ascontiguousarray(data[:, 0]))
        self.pos += len(mono)

    def samples(self, path: Path) -> np.ndarray:
        """The mono mix, or the first channel when the channels cancel in it (said on stderr)."""
        n = max(self.power[2], 1)
        chunks = self.chunks
        if len(self.firsts) == len(chunks) and _cancelling(path, self.channels, self.power[0] / n, self.power[1] / n):
            chunks = self.firsts
        return np.concatenate(chunks).astype(np.float32)


def _decode_packets(container: Any, stream: Any, placed: _TimedSamples, report: Any) -> int:
    """Decode every packet into ``placed``, a damaged one leaving silence; returns the lost packets before the
    latest good one."""
    from singingbot.io.damage import demux_packets

    tb, sr = placed.tb, placed.sr
    good_after = 0
    for packet in demux_packets(container, stream, report):
        t = float(packet.pts * tb) if packet.pts is not None and tb else None
        if placed.origin is None and t is not None:
            placed.origin = t
            report.origin = t
        try:
            frames = packet.decode()
        except Exception:  # noqa: BLE001 - a damaged packet: skipped, its time left silent
            start = t if t is not None else (placed.origin or 0.0) + placed.pos / sr
            report.skip(start, float(packet.duration * tb) if packet.duration and tb else 0.0)
            continue
        if frames:
            good_after = len(report.lost)
        for frame in frames:
            placed.place(frame)
    try:
        for frame in stream.codec_context.decode(None):  # frames the decoder still holds
            placed.place(frame)
    except Exception:  # noqa: BLE001 - a decoder that cannot be flushed has nothing more to give
        pass
    return good_after


def _decode_with_av(path: Path, *, cut_said: bool = False) -> tuple[np.ndarray, int]:
    """Decode the first audio stream packet by packet, reading around damage (:mod:`singingbot.io.damage`).

    A packet that fails to decode leaves silence at its exact time: every later packet lands at its own
    timestamp. Failed packets after the last good one are a cut-off end ("unreadable after"; not said when
    ``cut_said``: the caller says the file is truncated). One stderr line per file says what was lost; too much
    lost, or nothing decoded, raises.
    """
    import av

    from singingbot.io.damage import DamageReport, declared_seconds, media_error_words

    try:
        container = av.open(str(path))
    except Exception as exc:  # noqa: BLE001 - PyAV raises many error types for what is not media
        raise AudioInputError(f"{path}: cannot read as audio: {media_error_words(exc)}") from None
    report = DamageReport(path, "audio")
    with container:
        if not container.streams.audio:
            raise AudioInputError(f"{path}: no audio stream in this file")
        stream = container.streams.audio[0]
        sr = int(stream.codec_context.sample_rate or stream.rate or 0)
        if sr <= 0:
            raise AudioInputError(f"{path}: the audio stream has no sample rate")
        tb = stream.time_base
        report.declared_s = None if cut_said else declared_seconds(container, stream)
        origin: float | None = float(stream.start_time * tb) if stream.start_time is not None and tb else None
        placed = _TimedSamples(sr, tb, origin, report)
        good_after = _decode_packets(container, stream, placed, report)
    if not placed.chunks:
        if report.lost:
            raise AudioInputError(f"{path}: no audio packet could be decoded ({len(report.lost)} damaged)")
        raise AudioInputError(f"{path}: audio stream holds no samples")
    if len(report.lost) > good_after:  # only a cut-off end failed after the last good packet
        if report.cut_at is None and not cut_said:
            report.cut_at = report.lost[good_after][0]
        del report.lost[good_after:]
    report.finish(max(placed.pos / sr, report.lost_end))
    return placed.samples(path), sr


def resample(samples: np.ndarray, sr_in: int, sr_out: int) -> np.ndarray:
    """Polyphase resampling of mono samples from ``sr_in`` to ``sr_out`` Hz at the exact rate ratio.

    Returns float32, computed in float64.
    """
    if sr_in == sr_out:
        return np.asarray(samples, dtype=np.float32)
    from singingbot.dsp.resample import resample_poly  # scipy.signal's numbers without its 1-4 s import

    g = gcd(sr_in, sr_out)
    return resample_poly(np.asarray(samples, dtype=np.float64), sr_out // g, sr_in // g).astype(np.float32)


def _finite(path: Path, samples: np.ndarray) -> np.ndarray:
    if not np.isfinite(samples).all():
        raise AudioInputError(f"{path}: audio contains NaN or infinite samples")
    return samples


def load_audio(path: str | Path, *, sample_rate: int = 16000, max_seconds: float | None = None) -> np.ndarray:
    """Decode a whole file to mono float32 at ``sample_rate``.

    Parameters
    ----------
    path : str or Path
    sample_rate : int
        Output rate in Hz.
    max_seconds : float, optional
        Refuse longer files (use :func:`iter_audio_blocks` to stream those).

    Returns
    -------
    np.ndarray, shape (n,), float32, nominally in [-1, 1]

    Raises
    ------
    AudioInputError
        Missing, empty, corrupt, sample-free, too long, or non-finite audio.
    """
    path = Path(path)
    info = audio_info(path)
    if info.frames == 0:
        raise AudioInputError(f"{path}: audio has no samples")
    if max_seconds is not None and info.duration > max_seconds:
        raise AudioInputError(
            f"{path}: audio is {info.duration:.0f} s long, more than the {max_seconds:.0f} s allowed here"
        )
    short = _wav_header_short(path)
    try:
        if short is not None:
            data, sr = _read_wav_raw(path, short), short.sample_rate
        else:
            data, sr = sf.read(str(path), dtype="float32", always_2d=True)
        samples = to_mono(path, data)
    except (sf.LibsndfileError, RuntimeError, TypeError):
        samples, sr = _decode_with_av(path, cut_said=_header_length_known(path))
    if int(sr) == info.sample_rate and len(samples) < info.frames:
        _say_truncated(path, info.duration, len(samples) / int(sr))
    return _finite(path, resample(samples, int(sr), sample_rate))


def iter_audio_blocks(
    path: str | Path, *, sample_rate: int = 16000, block_seconds: float = 10.0
) -> Iterator[np.ndarray]:
    """Stream a file as consecutive mono float32 blocks at ``sample_rate`` (bounded memory).

    Each block holds ``block_seconds`` of audio (the last one less). Blocks are resampled with
    one second of context on each side, so their concatenation matches :func:`load_audio`
    to within the filter's numerical noise.
    """
    path = Path(path)
    info = audio_info(path)
    if info.frames == 0:
        raise AudioInputError(f"{path}: audio has no samples")
    sr = info.sample_rate
    block = int(block_seconds * sr)
    pad = sr
    out_per_in = sample_rate / sr
    try:
        if _wav_header_short(path) is not None:
            raise RuntimeError("the header is short: read whole")  # handled below, through load_audio
        with sf.SoundFile(str(path)) as f:
            for start in range(0, info.frames, block):
                lo = max(0, start - pad)
                f.seek(lo)
                n = min(info.frames, start + block + pad) - lo
                chunk = to_mono(path, f.read(n, dtype="float32", always_2d=True))
                if len(chunk) < n:  # the file holds fewer samples than its header says: said as load_audio does
                    _say_truncated(path, info.duration, (lo + len(chunk)) / sr)
                res = resample(chunk, sr, sample_rate)
                a = int(round((start - lo) * out_per_in))
                b = int(round((min(start + block, info.frames) - lo) * out_per_in))
                yield _finite(path, res[a:b])
                if len(chunk) < n:
                    return
    except (sf.LibsndfileError, RuntimeError, TypeError):
        samples = load_audio(path, sample_rate=sample_rate)
        step = int(block_seconds * sample_rate)
        for start in range(0, len(samples), step):
            yield samples[start : start + step]


def write_wav(path: str | Path, samples: np.ndarray, sample_rate: int) -> None:
    """Write mono float samples as 16-bit PCM WAV (clipped to [-1, 1])."""
    with atomic_output(path) as tmp:
        sf.write(str(tmp), np.clip(np.asarray(samples, dtype=np.float32), -1, 1), sample_rate, subtype="PCM_16")
