"""Small head motion from phrasing: nods with loudness, a lift on high notes, slow seeded sway.

Head pose is in radians relative to the rest pose (the same convention as the video source).

- pitch (+ = nod down): each phrase (activity smoothed over 0.4 s) dips the head by up to 0.06 rad
  with loudness, and high notes lift it (-0.015 rad per semitone above the median, capped at 0.06 rad);
- yaw and roll: independent Ornstein-Uhlenbeck processes (time constant 1.5 s, SD 0.04 and 0.025 rad),
  seeded, scaled by how active the singer is (a silent singer holds still);
- everything is low-passed (0.3 s) so the neck never jerks, and clipped to +-0.15 rad.
"""

import numpy as np
from scipy.ndimage import uniform_filter1d

TAU_S = 1.5
SD_YAW, SD_ROLL = 0.04, 0.025
LIMIT = 0.15


def _ou(n: int, fps: float, sd: float, rng: np.random.Generator) -> np.ndarray:
    a = np.exp(-1.0 / (TAU_S * fps))
    noise = rng.standard_normal(n) * sd * np.sqrt(1 - a * a)
    out = np.empty(n)
    y = 0.0
    for i in range(n):
        y = a * y + noise[i]
        out[i] = y
    return out


def sway_head(activity: np.ndarray, semitones: np.ndarray, fps: float, rng: np.random.Generator) -> np.ndarray:
    """Head pitch, yaw, roll (T, 3) in radians at ``fps`` from activity and pitch height at the same rate."""
    n = len(activity)
    if n == 0:
        return np.zeros((0, 3))
    phrase = uniform_filter1d(activity, size=max(1, int(0.4 * fps)), mode="nearest")
    pitch = 0.06 * phrase - np.clip(0.015 * semitones, -0.03, 0.06) * phrase
    engaged = np.clip(phrase / 0.3, 0.0, 1.0)
    yaw = _ou(n, fps, SD_YAW, rng) * (0.3 + 0.7 * engaged)
    roll = _ou(n, fps, SD_ROLL, rng) * (0.3 + 0.7 * engaged)
    pose = np.stack([pitch, yaw, roll], axis=1)
    pose = uniform_filter1d(pose, size=max(1, int(0.3 * fps)), axis=0, mode="nearest")
    return np.clip(pose, -LIMIT, LIMIT)
