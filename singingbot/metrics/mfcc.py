"""The audio features the standard SyncNet evaluation feeds the network.

syncnet_python reads the clip's audio as 16 kHz mono 16-bit PCM (``ffmpeg -ac 1 -ar 16000 -acodec pcm_s16le``)
and calls ``python_speech_features.mfcc(audio, 16000)`` with its defaults: 25 ms windows every 10 ms
(100 frames/s), 26 mel filters, 512-point FFT, pre-emphasis 0.97, cepstral lifter 22, 13 coefficients with
the first replaced by the log frame energy. The energy term depends on the sample scale, so the float
samples are scaled back to the int16 range first, as the WAV file would hold them.
"""

import numpy as np

SAMPLE_RATE = 16000
MFCC_RATE = 100
"""MFCC frames per second."""
MFCC_PER_VIDEO_FRAME = 4
"""MFCC frames per 25 fps video frame (100 / 25)."""


def syncnet_mfcc(samples: np.ndarray) -> np.ndarray:
    """13 MFCCs at 100 Hz, exactly as syncnet_python computes them.

    Parameters
    ----------
    samples : np.ndarray, shape (n,), float, 16 kHz mono in [-1, 1]

    Returns
    -------
    np.ndarray, shape (13, n_frames), float64
        ``n_frames = 1 + ceil((n - 400) / 160)`` (python_speech_features' framing).
    """
    import python_speech_features

    return python_speech_features.mfcc(to_pcm(samples), SAMPLE_RATE).T


def to_pcm(samples: np.ndarray) -> np.ndarray:
    """Float samples in [-1, 1] as the int16 a 16-bit WAV holds (what syncnet_python reads)."""
    return np.clip(np.round(np.asarray(samples, dtype=np.float64) * 32768.0), -32768, 32767).astype(np.int16)
