"""Upper face from prosody: pitch height, loudness and vibrato -> brows and eye opening.

- **Pitch height**: f0 in semitones relative to the song's median voiced f0, linearly interpolated
  through unvoiced frames and smoothed over 150 ms. Singers raise the brows on high notes: browInnerUp
  and browOuterUp rise with notes above the median (0.5 at +7 semitones), browDown with notes far below.
- **Loudness** (the driver's activity, smoothed over 300 ms): loud passages widen the eyes slightly
  (eyeWide up to 0.25); quiet, sustained passages narrow them (eyeSquint up to 0.15).
- **Vibrato**: the 4-8 Hz band of the pitch contour; its RMS extent in cents over 0.5 s, mapped so a
  typical vibrato of 50 cents gives browInnerUp +0.15 (expressive intensity on held notes).
"""

import numpy as np
from scipy.ndimage import uniform_filter1d

from singingbot.dsp import butter, sosfiltfilt
from singingbot.sources.audio_driver.features import FRAME_RATE, Features

_SOS_VIBRATO = butter(2, [4.0, 8.0], btype="bandpass", fs=FRAME_RATE, output="sos")


def pitch_semitones(feat: Features) -> np.ndarray:
    """f0 in semitones re the song's median voiced f0, interpolated through unvoiced frames (T,)."""
    voiced = feat.voiced
    n = feat.n_frames
    if voiced.sum() < 2:
        return np.zeros(n)
    st = 12 * np.log2(feat.f0[voiced] / np.median(feat.f0[voiced]))
    return np.interp(np.arange(n), np.flatnonzero(voiced), st)


def vibrato_extent(semitones: np.ndarray, voiced: np.ndarray) -> np.ndarray:
    """RMS of the 4-8 Hz pitch modulation in cents over 0.5 s windows, zero outside voiced parts (T,)."""
    n = len(semitones)
    if n < 20:
        return np.zeros(n)
    band = sosfiltfilt(_SOS_VIBRATO, semitones * 100.0)
    power = uniform_filter1d(band**2, size=int(0.5 * FRAME_RATE), mode="nearest")
    on = uniform_filter1d(voiced.astype(float), size=int(0.5 * FRAME_RATE), mode="nearest") > 0.8
    return np.where(on, np.sqrt(power) * np.sqrt(2), 0.0)  # amplitude of a sinusoid with that RMS


def upper_face(feat: Features, act: np.ndarray, *, brow_gain: float = 1.0) -> tuple[dict[str, np.ndarray], dict]:
    """Brow and eye-opening curves (name -> (T,) in [0, 1]) plus the prosody curves used."""
    semis = pitch_semitones(feat)
    st = uniform_filter1d(semis, size=int(0.15 * FRAME_RATE), mode="nearest")
    vib = vibrato_extent(semis, feat.voiced)
    loud = uniform_filter1d(act, size=int(0.3 * FRAME_RATE), mode="nearest")
    up = brow_gain * np.clip(st / 14.0, 0.0, 0.6)
    down = brow_gain * np.clip(-(st + 5.0) / 14.0, 0.0, 0.3)
    vib_amt = brow_gain * np.clip(vib / 50.0, 0.0, 1.5) * 0.15
    wide = 0.25 * np.clip((loud - 0.6) / 0.4, 0.0, 1.0)
    squint = 0.15 * np.clip((0.5 - loud) / 0.5, 0.0, 1.0) * (act > 0.05)
    out = {
        "browInnerUp": up + vib_amt,
        "browOuterUpLeft": 0.8 * up,
        "browOuterUpRight": 0.8 * up,
        "browDownLeft": down,
        "browDownRight": down,
        "eyeWideLeft": wide,
        "eyeWideRight": wide,
        "eyeSquintLeft": squint,
        "eyeSquintRight": squint,
    }
    curves = {"pitch_semitones": st, "vibrato_cents": vib, "loudness": loud}
    return {k: np.clip(v, 0.0, 1.0) for k, v in out.items()}, curves
