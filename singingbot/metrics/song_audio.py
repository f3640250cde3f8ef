"""The song as eval's metrics read it: what they need of the audio, computed in one streamed pass.

``evaluate`` never holds the whole song: :meth:`SongAudio.read` streams it in blocks
(:func:`singingbot.io.audio.iter_audio_blocks`, 16 kHz mono) and keeps, per 25 fps video frame, the RMS level
and the voicing degree the envelope sync needs (16 bytes a frame: 24 kB a minute) and, when asked, the 13
MFCCs at 100 Hz SyncNet reads (float32: 312 kB a minute). Both are computed frame by frame exactly as from
the whole song (:func:`~singingbot.metrics.envelope_sync_math.audio_envelope`,
:func:`~singingbot.metrics.mfcc.syncnet_mfcc`): each value depends only on the samples around its frame,
so blocks change nothing but the resampling of a song not at 16 kHz (within the filter's noise,
:func:`~singingbot.io.audio.iter_audio_blocks`).

A metric that wants the samples themselves calls :meth:`SongAudio.samples` (the whole song, decoded again).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from singingbot.metrics.envelope_sync_math import FPS, VOICING_WINDOW_S, envelope_from_features, frame_level

SAMPLE_RATE = 16000
MFCC_WINDOW, MFCC_STEP = 400, 160
"""python_speech_features' 25 ms windows every 10 ms at 16 kHz, in samples."""
PREEMPHASIS = 0.97


@dataclass(frozen=True)
class SongAudio:
    """What eval's metrics read of the song.

    Attributes
    ----------
    path : Path or None
        The song's file (None for samples given in memory).
    n_samples : int
        Its length at 16 kHz.
    rms_db : np.ndarray, shape (n_frames,), float64
        RMS level in dB of each 25 fps frame's samples (``-inf`` for silence).
    voicing : np.ndarray, shape (n_frames,), float64 in [0, 1]
    mfcc : np.ndarray or None, shape (13, n_mfcc), float32
        SyncNet's MFCCs (:func:`~singingbot.metrics.mfcc.syncnet_mfcc`), when asked for.
    """

    path: Path | None
    n_samples: int
    rms_db: np.ndarray
    voicing: np.ndarray
    mfcc: np.ndarray | None = None

    @property
    def duration_s(self) -> float:
        return self.n_samples / SAMPLE_RATE

    def __len__(self) -> int:
        return self.n_samples

    def envelope(self, n_frames: int) -> np.ndarray:
        """Loudness x voicing of the first ``n_frames`` 25 fps frames, as ``audio_envelope`` gives it."""
        rms_db, voicing = np.full(n_frames, -np.inf), np.zeros(n_frames)
        k = min(n_frames, len(self.rms_db))
        rms_db[:k], voicing[:k] = self.rms_db[:k], self.voicing[:k]
        return envelope_from_features(rms_db, voicing)

    def samples(self) -> np.ndarray:
        """The whole song, mono float32 at 16 kHz (decoded again: memory grows with the song)."""
        if self.path is None:
            raise ValueError("this SongAudio was made from samples in memory and keeps no samples")
        from singingbot.io.audio import load_audio

        return load_audio(self.path, sample_rate=SAMPLE_RATE)

    @classmethod
    def read(cls, path: str | Path, *, mfcc: bool = False) -> SongAudio:
        """Stream ``path`` once; ``mfcc`` also computes SyncNet's MFCCs.

        Raises
        ------
        AudioInputError
            As :func:`~singingbot.io.audio.load_audio`.
        """
        from singingbot.io.audio import iter_audio_blocks

        path = Path(path)
        return cls.from_blocks(iter_audio_blocks(path, sample_rate=SAMPLE_RATE), path=path, mfcc=mfcc)

    @classmethod
    def from_samples(cls, samples: np.ndarray, *, mfcc: bool = False) -> SongAudio:
        """The same, from the whole song in memory (16 kHz mono)."""
        return cls.from_blocks([np.asarray(samples, dtype=np.float32)], path=None, mfcc=mfcc)

    @classmethod
    def from_blocks(cls, blocks: Iterable[np.ndarray], *, path: Path | None, mfcc: bool = False) -> SongAudio:
        """From consecutive 16 kHz mono blocks of any lengths."""
        levels = _FrameLevels()
        cepstra = _StreamedMfcc() if mfcc else None
        for block in blocks:
            levels.push(block)
            if cepstra is not None:
                cepstra.push(block)
        rms_db, voicing = levels.finish()
        return cls(path, levels.n, rms_db, voicing, None if cepstra is None else cepstra.finish(levels.n))


class _FrameLevels:
    """RMS dB and voicing per 25 fps frame, from blocks, keeping only the samples frames still need."""

    def __init__(self) -> None:
        self.buf = np.zeros(0, np.float32)
        self.start = 0  # song index of buf[0]
        self.n = 0
        self.k = 0
        self.half = int(VOICING_WINDOW_S * SAMPLE_RATE / 2)
        self.rms_db: list[float] = []
        self.voicing: list[float] = []

    def _bounds(self, k: int) -> tuple[int, int]:
        return int(round(k / FPS * SAMPLE_RATE)), int(round((k + 1) / FPS * SAMPLE_RATE))

    def _emit(self, *, final: bool) -> None:
        while True:
            a, b = self._bounds(self.k)
            centre = (a + b) // 2
            if a >= self.n or (not final and max(b, centre + self.half) > self.n):
                break
            level, voiced = frame_level(self.buf, a - self.start, b - self.start, centre - self.start, SAMPLE_RATE)
            self.rms_db.append(level)
            self.voicing.append(voiced)
            self.k += 1
        a, b = self._bounds(self.k)
        keep = max(min(a, (a + b) // 2 - self.half), 0)
        if keep > self.start:
            self.buf = self.buf[keep - self.start :]
            self.start = keep

    def push(self, block: np.ndarray) -> None:
        self.buf = np.concatenate([self.buf, np.asarray(block, dtype=np.float32)])
        self.n += len(block)
        self._emit(final=False)

    def finish(self) -> tuple[np.ndarray, np.ndarray]:
        self._emit(final=True)
        return np.array(self.rms_db, dtype=np.float64), np.array(self.voicing, dtype=np.float64)


class _StreamedMfcc:
    """:func:`~singingbot.metrics.mfcc.syncnet_mfcc` of blocks: the pre-emphasis carried across blocks, then
    python_speech_features on whole windows (each MFCC frame depends only on its 400 samples)."""

    def __init__(self) -> None:
        self.emph = np.zeros(0)  # pre-emphasized samples from frame self.done on
        self.last: float | None = None  # the previous block's last int16 sample
        self.done = 0
        self.parts: list[np.ndarray] = []

    def push(self, block: np.ndarray) -> None:
        from singingbot.metrics.mfcc import to_pcm

        pcm = to_pcm(block)
        if not len(pcm):
            return
        x = pcm.astype(np.float64)
        if self.last is None:  # the song's first sample is kept as it is
            emph = np.concatenate([x[:1], x[1:] - PREEMPHASIS * x[:-1]])
        else:
            emph = x - PREEMPHASIS * np.concatenate([[self.last], x[:-1]])
        self.last = float(pcm[-1])
        self.emph = np.concatenate([self.emph, emph])
        if len(self.emph) >= MFCC_WINDOW:
            m = (len(self.emph) - MFCC_WINDOW) // MFCC_STEP + 1
            self._frames(self.emph[: (m - 1) * MFCC_STEP + MFCC_WINDOW], m)
            self.emph = self.emph[m * MFCC_STEP :]

    def _frames(self, emph: np.ndarray, m: int) -> None:
        import python_speech_features

        out = python_speech_features.mfcc(emph, SAMPLE_RATE, preemph=0).T.astype(np.float32)
        assert out.shape[1] == m
        self.parts.append(out)
        self.done += m

    def finish(self, n: int) -> np.ndarray:
        total = 1 if n <= MFCC_WINDOW else 1 + int(np.ceil((n - MFCC_WINDOW) / MFCC_STEP))
        if total > self.done:
            self._frames(self.emph, total - self.done)
        return np.concatenate(self.parts, axis=1) if self.parts else np.zeros((13, 0), np.float32)
