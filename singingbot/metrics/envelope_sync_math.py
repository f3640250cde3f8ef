"""A weight-free lip-sync score: mouth opening on the video against the vocal's loudness/voicing envelope.

This is *not* LSE: no learned model is involved. It answers "does the mouth open when the voice sounds?"
and is always available (CI, regression tests). Both series are sampled at 25 fps:

- mouth opening (:func:`mouth_opening`): the gap between the inner lips (MediaPipe landmarks 13 and 14)
  divided by the face height (landmarks 10 to 152), both measured in pixels;
- envelope (:func:`audio_envelope`): for video frame k, the samples of ``[k/25, (k+1)/25)`` s give the RMS
  level in dB, mapped linearly from (peak - 50 dB) .. peak to 0..1, times a voicing degree in [0, 1] (the
  highest normalized autocorrelation for pitch lags of 60..800 Hz over an 80 ms window centred there).

:func:`envelope_sync` computes the Pearson correlation for every offset -15..+15 frames and reports the
best one. Offset sign, as for LSE: video frame t is compared with envelope frame ``t - offset`` (a positive
offset means the mouth lags the voice).
"""

from dataclasses import dataclass

import numpy as np

FPS = 25.0
MAX_OFFSET = 15
DYNAMIC_RANGE_DB = 50.0
PITCH_RANGE_HZ = (60.0, 800.0)
VOICING_WINDOW_S = 0.08
UPPER_INNER_LIP, LOWER_INNER_LIP = 13, 14
FOREHEAD_TOP, CHIN = 10, 152


@dataclass(frozen=True)
class EnvelopeSync:
    """Result of :func:`envelope_sync`.

    Attributes
    ----------
    correlation : float or None
        Pearson r at the best offset, in [-1, 1]; None when undefined (a series without variance).
    offset : int or None
        Best offset in frames at 25 fps (sign: module docstring).
    confidence : float or None
        Best r minus the median r over all offsets (how much the peak stands out).
    correlation_at_zero : float or None
        r at offset 0: sync as the files are given (a shift inside the search range lowers this, not
        ``correlation``, which follows the shift; the shift then shows in ``offset``).
    correlations : np.ndarray, shape (2 * max_offset + 1,)
        r per offset ``-max_offset .. +max_offset`` (NaN where undefined).
    n_frames : int
        Frames with a face that took part.
    reason : str
        Why the score is undefined ("" when defined).
    """

    correlation: float | None
    offset: int | None
    confidence: float | None
    correlation_at_zero: float | None
    correlations: np.ndarray
    n_frames: int
    reason: str = ""


def mouth_opening(landmarks: np.ndarray, width: int, height: int) -> float:
    """Inner-lip gap over face height (dimensionless, ~0 closed, ~0.1-0.3 wide open) from (478, 3) landmarks."""
    scale = np.array([width, height], dtype=np.float64)
    gap = np.linalg.norm((landmarks[UPPER_INNER_LIP, :2] - landmarks[LOWER_INNER_LIP, :2]) * scale)
    face = np.linalg.norm((landmarks[FOREHEAD_TOP, :2] - landmarks[CHIN, :2]) * scale)
    return float(gap / face) if face > 0 else float("nan")


def _voicing(samples: np.ndarray, centre: int, sample_rate: int) -> float:
    half = int(VOICING_WINDOW_S * sample_rate / 2)
    seg = samples[max(0, centre - half) : centre + half].astype(np.float64)
    lo, hi = int(sample_rate / PITCH_RANGE_HZ[1]), int(sample_rate / PITCH_RANGE_HZ[0])
    if seg.size < 2 * hi:
        return 0.0
    seg = seg - seg.mean()
    spec = np.fft.rfft(seg, 2 * seg.size)
    ac = np.fft.irfft(np.abs(spec) ** 2)[: seg.size]
    if ac[0] <= 0:
        return 0.0
    # normalize by the energy of the overlapping parts so long lags are not penalised
    energy = np.cumsum(seg[::-1] ** 2)[::-1]
    lags = np.arange(lo, hi + 1)
    norm = np.sqrt(energy[lags] * energy[0]) + 1e-12
    return float(np.clip((ac[lags] / norm).max(), 0.0, 1.0))


def audio_envelope(samples: np.ndarray, sample_rate: int, n_frames: int, fps: float = FPS) -> np.ndarray:
    """Loudness x voicing per video frame (see module docstring).

    Parameters
    ----------
    samples : np.ndarray, shape (n,), float mono
    sample_rate : int, Hz
    n_frames : int
        Number of video frames to describe; frames past the end of the audio get 0.
    fps : float

    Returns
    -------
    np.ndarray, shape (n_frames,), in [0, 1]
    """
    samples = np.asarray(samples)
    if samples.dtype.kind != "f":
        samples = samples.astype(np.float64)
    # float64 per 40 ms segment, not a float64 copy of the whole song (7.7 MB a minute at 16 kHz): same numbers
    rms_db = np.full(n_frames, -np.inf)
    voicing = np.zeros(n_frames)
    for k in range(n_frames):
        a, b = int(round(k / fps * sample_rate)), int(round((k + 1) / fps * sample_rate))
        if a >= len(samples):
            continue
        rms_db[k], voicing[k] = frame_level(samples, a, b, (a + b) // 2, sample_rate)
    return envelope_from_features(rms_db, voicing)


def frame_level(samples: np.ndarray, a: int, b: int, centre: int, sample_rate: int) -> tuple[float, float]:
    """RMS level in dB of ``samples[a:b]`` (non-empty; ``-inf`` for silence) and the voicing degree at ``centre``."""
    seg = samples[a:b].astype(np.float64)
    rms = np.sqrt(np.mean(seg**2))
    return (20 * np.log10(rms) if rms > 0 else -np.inf), _voicing(samples, centre, sample_rate)


def envelope_from_features(rms_db: np.ndarray, voicing: np.ndarray) -> np.ndarray:
    """Loudness (dB mapped from peak - 50 dB .. peak to 0..1) x voicing, per frame."""
    peak = rms_db.max(initial=-np.inf)
    if not np.isfinite(peak):
        return np.zeros(len(rms_db))
    loud = np.clip((rms_db - (peak - DYNAMIC_RANGE_DB)) / DYNAMIC_RANGE_DB, 0.0, 1.0)
    return loud * voicing


def _pearson(x: np.ndarray, y: np.ndarray) -> float:
    ok = np.isfinite(x) & np.isfinite(y)
    if ok.sum() < 3:
        return float("nan")
    x, y = x[ok] - x[ok].mean(), y[ok] - y[ok].mean()
    den = np.sqrt((x**2).sum() * (y**2).sum())
    return float((x * y).sum() / den) if den > 1e-12 else float("nan")


def lagged_correlations(video: np.ndarray, reference: np.ndarray, max_offset: int) -> np.ndarray:
    """Pearson r of ``video[t]`` with ``reference[t - k]`` for ``k = -max_offset .. max_offset``.

    NaN entries in either series are skipped pairwise; an r is NaN where fewer than 3 pairs remain or a
    side has no variance. Returns shape (2 * max_offset + 1,).
    """
    video = np.asarray(video, dtype=np.float64)
    reference = np.asarray(reference, dtype=np.float64)
    n = min(video.size, reference.size)
    video, reference = video[:n], reference[:n]
    out = np.full(2 * max_offset + 1, np.nan)
    for i, k in enumerate(range(-max_offset, max_offset + 1)):
        if abs(k) >= n:
            continue
        if k >= 0:
            out[i] = _pearson(video[k:], reference[: n - k])
        else:
            out[i] = _pearson(video[: n + k], reference[-k:])
    return out


def envelope_sync(mouth: np.ndarray, envelope: np.ndarray, max_offset: int = MAX_OFFSET) -> EnvelopeSync:
    """Best-offset correlation of mouth opening with the audio envelope (both at 25 fps; NaN = no face)."""
    mouth = np.asarray(mouth, dtype=np.float64)
    n_face = int(np.isfinite(mouth[: len(envelope)]).sum())
    corr = lagged_correlations(mouth, envelope, max_offset)
    if not np.isfinite(corr).any():
        if n_face < 3:
            reason = f"a face was found in only {n_face} frames"
        elif np.nanstd(mouth) < 1e-12:
            reason = "the mouth opening never changes"
        else:
            reason = "the audio envelope never changes (silent or constant audio)"
        return EnvelopeSync(None, None, None, None, corr, n_face, reason)
    best = int(np.nanargmax(corr))
    r = float(corr[best])
    zero = float(corr[max_offset]) if np.isfinite(corr[max_offset]) else None
    return EnvelopeSync(r, best - max_offset, r - float(np.nanmedian(corr)), zero, corr, n_face)
