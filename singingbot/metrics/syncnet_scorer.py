"""Streamed SyncNet scoring of a clip: 25 fps face crops in, :class:`~singingbot.metrics.lse_math.LseScores` out.

Follows syncnet_python's ``SyncNetInstance.evaluate``: with ``n`` video frames and audio of ``L`` samples at
16 kHz, ``min_length = min(n, floor(L / 640))`` and windows ``i = 0 .. min_length - 6`` are scored (video
frames ``i..i+4``, MFCC frames ``4i .. 4i+19``). Video windows are embedded as crops arrive (batches of
:data:`BATCH`), so only the last 5 crops and the embeddings are held.
"""

from collections import deque

import numpy as np
import torch

from singingbot.metrics.lse_math import VSHIFT, LseScores, lse_scores
from singingbot.metrics.mfcc import MFCC_PER_VIDEO_FRAME, SAMPLE_RATE, syncnet_mfcc
from singingbot.metrics.syncnet_model import SyncNet

BATCH = 16
WINDOW = 5
AUDIO_WINDOW = 20
SAMPLES_PER_FRAME = SAMPLE_RATE // 25  # 640


class SyncNetScorer:
    """Accumulate SyncNet video embeddings for one clip and score it against its audio.

    Parameters
    ----------
    model : SyncNet
        In eval mode (see :func:`~singingbot.metrics.syncnet_model.load_syncnet`).
    vshift : int
        Largest offset searched, video frames.
    """

    def __init__(self, model: SyncNet, *, vshift: int = VSHIFT):
        self.model = model
        self.vshift = vshift
        self._recent: deque[np.ndarray] = deque(maxlen=WINDOW)
        self._batch: list[np.ndarray] = []
        self._feats: list[np.ndarray] = []
        self.n_frames = 0

    def add_crop(self, crop_bgr: np.ndarray) -> None:
        """Add the next 25 fps frame's 224x224x3 uint8 BGR face crop."""
        self._recent.append(crop_bgr)
        self.n_frames += 1
        if len(self._recent) == WINDOW:
            self._batch.append(np.stack(self._recent, axis=0))  # (5, 224, 224, 3)
            if len(self._batch) >= BATCH:
                self._run_batch()

    def _run_batch(self) -> None:
        if not self._batch:
            return
        x = np.stack(self._batch, axis=0).astype(np.float32)  # (B, 5, H, W, 3)
        x = torch.from_numpy(x).permute(0, 4, 1, 2, 3).contiguous()  # (B, 3, 5, H, W)
        with torch.inference_mode():
            self._feats.append(self.model.forward_lip(x).numpy().astype(np.float64))
        self._batch = []

    def audio_embeddings(self, samples: np.ndarray, n_windows: int) -> np.ndarray:
        """SyncNet audio embeddings of the first ``n_windows`` windows, shape (n_windows, 1024)."""
        return self.mfcc_embeddings(syncnet_mfcc(samples).astype(np.float32), n_windows)

    def mfcc_embeddings(self, mfcc: np.ndarray, n_windows: int) -> np.ndarray:
        """The same from the song's MFCCs (:func:`~singingbot.metrics.mfcc.syncnet_mfcc`, float32)."""
        patches = np.stack(
            [mfcc[:, i * MFCC_PER_VIDEO_FRAME : i * MFCC_PER_VIDEO_FRAME + AUDIO_WINDOW] for i in range(n_windows)]
        )
        out = []
        with torch.inference_mode():
            for start in range(0, n_windows, 64):
                x = torch.from_numpy(patches[start : start + 64, None, :, :])
                out.append(self.model.forward_aud(x).numpy().astype(np.float64))
        return np.concatenate(out, axis=0)

    def n_windows(self, n_samples: int) -> int:
        """Windows scored for a clip of :attr:`n_frames` frames and ``n_samples`` 16 kHz samples."""
        return min(self.n_frames, n_samples // SAMPLES_PER_FRAME) - WINDOW

    def finish(self, samples: np.ndarray) -> LseScores:
        """Score the clip against its 16 kHz mono audio (aligned to the first video frame).

        Raises
        ------
        ValueError
            Fewer than 6 frames (or 6 frames' worth of audio) to score.
        """
        n = self._windows(len(samples))
        video = np.concatenate(self._feats, axis=0)[:n]
        return lse_scores(video, self.audio_embeddings(samples, n), vshift=self.vshift)

    def finish_mfcc(self, mfcc: np.ndarray, n_samples: int) -> LseScores:
        """:meth:`finish` from the song's MFCCs (float32, as ``syncnet_mfcc`` gives them) and its length."""
        n = self._windows(n_samples)
        video = np.concatenate(self._feats, axis=0)[:n]
        return lse_scores(video, self.mfcc_embeddings(mfcc, n), vshift=self.vshift)

    def _windows(self, n_samples: int) -> int:
        self._run_batch()
        n = self.n_windows(n_samples)
        if n < 1:
            raise ValueError(
                f"LSE needs at least {WINDOW + 1} frames of video and audio at 25 fps, got {self.n_frames} frames "
                f"and {n_samples / SAMPLE_RATE:.2f} s of audio"
            )
        return n
