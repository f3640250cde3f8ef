"""Weight-free sync score: audio envelope, mouth opening from landmarks, best-offset correlation."""

import numpy as np
import pytest

from singingbot.metrics.envelope_sync_math import audio_envelope, envelope_sync, lagged_correlations, mouth_opening

SR = 16000


def _bursts(pattern, rng, voiced=True):
    """One 40 ms frame per entry of ``pattern`` (0/1): a 200 Hz tone (or noise) where 1, silence where 0."""
    t = np.arange(640) / SR
    frames = []
    for on in pattern:
        if not on:
            frames.append(np.zeros(640))
        elif voiced:
            frames.append(0.5 * np.sin(2 * np.pi * 200 * t))
        else:
            frames.append(0.5 * rng.uniform(-1, 1, 640))
    return np.concatenate(frames)


def test_envelope_is_high_for_voiced_frames_and_zero_for_silence():
    rng = np.random.default_rng(0)
    pattern = np.array([0, 0, 1, 1, 1, 0, 0, 1, 1, 0])
    env = audio_envelope(_bursts(pattern, rng), SR, len(pattern))
    assert env.shape == (10,)
    assert np.all(env[[3, 7]] > 0.9)  # frames fully inside a tone
    assert np.all(env[[0, 5, 9]] == 0.0)
    noise_env = audio_envelope(_bursts(pattern, rng, voiced=False), SR, len(pattern))
    assert noise_env[3] < 0.5 * env[3]  # loud but unvoiced
    assert audio_envelope(np.zeros(6400), SR, 10).max() == 0.0
    assert audio_envelope(_bursts(pattern, rng), SR, 14)[10:].max() == 0.0  # past the end of the audio


def test_known_delay_is_found():
    rng = np.random.default_rng(1)
    env = rng.uniform(0, 1, 200)
    mouth = np.concatenate([np.zeros(3), env[:-3]]) * 0.2 + 0.01  # mouth lags the voice by 3 frames
    s = envelope_sync(mouth, env)
    assert s.offset == 3
    assert s.correlation == pytest.approx(1.0, abs=1e-9)
    assert s.confidence > 0.8
    assert s.correlation_at_zero < 0.5  # the 3-frame lag shows at offset 0
    s2 = envelope_sync(np.concatenate([env[4:], np.zeros(4)]), env)  # mouth leads by 4
    assert s2.offset == -4


def test_missing_faces_are_skipped_and_constant_mouth_is_undefined():
    rng = np.random.default_rng(2)
    env = rng.uniform(0, 1, 100)
    mouth = env.copy()
    mouth[::7] = np.nan
    s = envelope_sync(mouth, env)
    assert s.offset == 0 and s.correlation == pytest.approx(1.0)
    assert s.n_frames == 100 - 15
    flat = envelope_sync(np.full(100, 0.05), env)
    assert flat.correlation is None and flat.offset is None
    assert flat.reason == "the mouth opening never changes"
    silent = envelope_sync(env, np.zeros(100))
    assert silent.reason == "the audio envelope never changes (silent or constant audio)"
    noface = envelope_sync(np.full(100, np.nan), env)
    assert noface.reason == "a face was found in only 0 frames"


def test_lagged_correlations_sign_convention():
    x = np.sin(np.arange(60) / 3.0)
    r = lagged_correlations(np.roll(x, 2), x, 5)  # video[t] = ref[t - 2]
    assert int(np.nanargmax(r)) - 5 == 2


def test_mouth_opening_from_landmarks():
    lm = np.zeros((478, 3))
    lm[10, :2] = (0.5, 0.2)  # forehead
    lm[152, :2] = (0.5, 0.8)  # chin: face height 0.6 * 200 px = 120 px
    lm[13, :2] = (0.5, 0.60)
    lm[14, :2] = (0.5, 0.66)  # inner lips 0.06 * 200 = 12 px apart
    assert mouth_opening(lm, 100, 200) == pytest.approx(0.1)


def test_series_shorter_than_the_offset_range():
    x = np.array([0.0, 1.0, 0.0, 2.0, 1.0])
    r = lagged_correlations(x, x, 15)
    assert r.shape == (31,)
    assert r[15] == pytest.approx(1.0)
    assert np.isnan(r[:11]).all() and np.isnan(r[20:]).all()  # |k| >= 5: nothing overlaps
