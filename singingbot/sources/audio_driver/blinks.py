"""A natural blink process: seeded, more likely in pauses and at phrase ends, never mid-closure.

Blinks are a renewal process: inter-blink intervals are gamma distributed (shape 3, mean
:data:`MEAN_INTERVAL_S` = 3.5 s, a typical rate for a performer, a little below conversation) but never
shorter than 0.8 s. A candidate blink that would land during loud singing is moved, with probability 0.7,
to the nearest quieter frame within 0.6 s (singers blink at breaths). Each blink closes in 80 ms, holds
40 ms and reopens in 150 ms (eyeBlink peak 1.0); both eyes blink together.
"""

import numpy as np

from singingbot.sources.audio_driver.features import FRAME_RATE

MEAN_INTERVAL_S = 3.5
MIN_INTERVAL_S = 0.8
CLOSE_S, HOLD_S, OPEN_S = 0.08, 0.04, 0.15


def blink_profile(fps: float) -> np.ndarray:
    """One blink's eyeBlink curve sampled at ``fps`` (close, hold, open), peak 1."""
    t = np.arange(0.0, CLOSE_S + HOLD_S + OPEN_S, 1.0 / fps)
    up = np.clip(t / CLOSE_S, 0, 1)
    down = np.clip(1 - (t - CLOSE_S - HOLD_S) / OPEN_S, 0, 1)
    return np.sin(0.5 * np.pi * np.minimum(up, down)) ** 2


def blink_times(duration_s: float, activity: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Blink onset times in seconds over ``[0, duration_s)``; ``activity`` is at :data:`FRAME_RATE`."""
    shape = 3.0
    times = []
    t = float(rng.uniform(0.5, MEAN_INTERVAL_S))
    reach = int(0.6 * FRAME_RATE)
    n = len(activity)
    while t < duration_s:
        i = min(int(t * FRAME_RATE), n - 1) if n else 0
        move = rng.random() < 0.7
        if n and move and activity[i] > 0.5:
            lo, hi = max(0, i - reach), min(n, i + reach + 1)
            j = lo + int(np.argmin(activity[lo:hi] + 0.001 * np.abs(np.arange(lo, hi) - i)))
            if activity[j] < activity[i]:
                t = j / FRAME_RATE
        if not times or t - times[-1] >= MIN_INTERVAL_S:
            times.append(t)
        t += max(MIN_INTERVAL_S, float(rng.gamma(shape, MEAN_INTERVAL_S / shape)))
    return np.array(times)


def blink_curve(times: np.ndarray, n_frames: int, fps: float) -> np.ndarray:
    """eyeBlink weight per output frame (T,) in [0, 1] for blinks starting at ``times`` (s)."""
    out = np.zeros(n_frames)
    prof = blink_profile(fps)
    for t in times:
        start = int(round(t * fps))
        stop = min(n_frames, start + len(prof))
        if start < n_frames:
            out[start:stop] = np.maximum(out[start:stop], prof[: stop - start])
    return out
