"""Audio reading: any soundfile/FFmpeg-readable file -> mono float32 at a chosen rate.

Stereo and multi-channel files are averaged to mono. Other sample rates are resampled with a
polyphase filter (``scipy.signal.resample_poly``). Files whose container libsndfile cannot read
(mp4, m4a, ...) are decoded with PyAV. A silent file is returned as is (all zeros); callers decide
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

import numpy as np
import soundfile as sf
from scipy.signal import resample_poly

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


def audio_info(path: str | Path) -> AudioInfo:
    """Sample rate, channel count and length of an audio file (the samples present, if it is truncated)."""
    path = Path(path)
    _check_path(path)
    try:
        info = sf.info(str(path))
        result = AudioInfo(int(info.samplerate), int(info.channels), int(info.frames))
        declared = declared_wav_frames(path)
        if declared is not None and declared > result.frames:
            _say_truncated(path, declared / result.sample_rate, result.duration)
        if info.format == "FLAC" and result.frames and not _last_frame_readable(path, result.frames):
            samples, sr = _decode_with_av(path)  # a cut FLAC: its STREAMINFO length is not there
            _say_truncated(path, result.duration, len(samples) / sr)
            return AudioInfo(sr, result.channels, len(samples))
        return result
    except (sf.LibsndfileError, RuntimeError, TypeError):
        samples, sr = _decode_with_av(path)
        return AudioInfo(sr, 1, len(samples))


def _decode_with_av(path: Path) -> tuple[np.ndarray, int]:
    import av

    try:
        with av.open(str(path)) as container:
            if not container.streams.audio:
                raise AudioInputError(f"{path}: no audio stream in this file")
            stream = container.streams.audio[0]
            chunks = []
            try:
                for frame in container.decode(stream):
                    arr = frame.to_ndarray().astype(np.float32)
                    if arr.dtype.kind == "i" or np.abs(arr).max(initial=0) > 1.5:
                        arr = arr / 32768.0
                    if frame.format.is_planar:
                        chunks.append(arr.mean(axis=0))
                    else:
                        chunks.append(arr.reshape(-1, frame.layout.nb_channels).mean(axis=1))
            except av.error.InvalidDataError:
                if not chunks:
                    raise
                # a truncated file: the decoded part is kept (load_audio says so against the header)
            sr = int(stream.rate or stream.codec_context.sample_rate)
    except AudioInputError:
        raise
    except Exception as exc:  # PyAV raises many error types for corrupt input
        raise AudioInputError(f"{path}: cannot decode audio: {exc.__class__.__name__}: {exc}") from None
    if not chunks:
        raise AudioInputError(f"{path}: audio stream holds no samples")
    return np.concatenate(chunks).astype(np.float32), sr


def resample(samples: np.ndarray, sr_in: int, sr_out: int) -> np.ndarray:
    """Polyphase resampling of mono samples from ``sr_in`` to ``sr_out`` Hz at the exact rate ratio.

    Returns float32, computed in float64.
    """
    if sr_in == sr_out:
        return np.asarray(samples, dtype=np.float32)
    g = gcd(sr_in, sr_out)
    return resample_poly(np.asarray(samples, dtype=np.float64), sr_out // g, sr_in // g).astype(np.float32)


def _finite(path: Path, samples: np.ndarray) -> np.ndarray:
    if not np.isfinite(samples).all():
        raise AudioInputError(f"{path}: audio contains NaN or infinite samples")
    return samples


def load_audio(path: str | Path, sample_rate: int = 16000, max_seconds: float | None = None) -> np.ndarray:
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
    try:
        data, sr = sf.read(str(path), dtype="float32", always_2d=True)
        samples = data.mean(axis=1)
    except (sf.LibsndfileError, RuntimeError, TypeError):
        samples, sr = _decode_with_av(path)
    if int(sr) == info.sample_rate and len(samples) < info.frames:
        _say_truncated(path, info.duration, len(samples) / int(sr))
    return _finite(path, resample(samples, int(sr), sample_rate))


def iter_audio_blocks(path: str | Path, sample_rate: int = 16000, block_seconds: float = 10.0) -> Iterator[np.ndarray]:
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
        with sf.SoundFile(str(path)) as f:
            for start in range(0, info.frames, block):
                lo = max(0, start - pad)
                f.seek(lo)
                n = min(info.frames, start + block + pad) - lo
                chunk = f.read(n, dtype="float32", always_2d=True).mean(axis=1)
                res = resample(chunk, sr, sample_rate)
                a = int(round((start - lo) * out_per_in))
                b = int(round((min(start + block, info.frames) - lo) * out_per_in))
                yield _finite(path, res[a:b])
    except (sf.LibsndfileError, RuntimeError, TypeError):
        samples = load_audio(path, sample_rate)
        step = int(block_seconds * sample_rate)
        for start in range(0, len(samples), step):
            yield samples[start : start + step]


def write_wav(path: str | Path, samples: np.ndarray, sample_rate: int) -> None:
    """Write mono float samples as 16-bit PCM WAV (clipped to [-1, 1])."""
    with atomic_output(path) as tmp:
        sf.write(str(tmp), np.clip(np.asarray(samples, dtype=np.float32), -1, 1), sample_rate, subtype="PCM_16")
