"""Closed-loop fidelity: best-lag Pearson r per channel, undefined channels, resampling."""

import numpy as np
import pytest

from singingbot.metrics.fidelity_math import FIDELITY_CHANNELS, channel_fidelity, retargeting_fidelity
from singingbot.tracks import BlendshapeTrack
from singingbot.vocabulary import ARKIT_INDEX


def _smooth_noise(rng, n, k=9):
    x = np.convolve(rng.uniform(0, 1, n + k), np.ones(k) / k, mode="valid")[:n]
    return (x - x.min()) / (x.max() - x.min())


def test_delayed_noisy_copy_gives_high_r_and_the_delay():
    rng = np.random.default_rng(0)
    drive = _smooth_noise(rng, 300)
    perceived = 0.4 * np.concatenate([np.zeros(2), drive[:-2]]) + 0.1 + 0.01 * rng.normal(size=300)
    c = channel_fidelity(perceived, drive)
    assert c.lag == 2
    assert c.r > 0.95


def test_constant_channels_are_undefined_not_zero():
    rng = np.random.default_rng(1)
    drive = _smooth_noise(rng, 100)
    assert channel_fidelity(drive, np.full(100, 0.3)).reason == "the driving track does not move this channel"
    still = channel_fidelity(np.full(100, 0.2), drive)
    assert still.r is None and still.lag is None
    assert still.reason == "the channel never changes on the video"
    assert channel_fidelity(np.full(100, np.nan), drive).reason == "fewer than 3 frames with a face"


def test_track_fidelity_resamples_the_driving_track_and_averages_defined_channels():
    rng = np.random.default_rng(2)
    fps_drive, fps_video, seconds = 60.0, 30.0, 8.0
    n_d = int(fps_drive * seconds)
    weights = np.zeros((n_d, 52))
    jaw = _smooth_noise(rng, n_d, k=25)
    blink = _smooth_noise(rng, n_d, k=25)
    weights[:, ARKIT_INDEX["jawOpen"]] = jaw
    weights[:, ARKIT_INDEX["eyeBlinkLeft"]] = blink
    track = BlendshapeTrack(weights, np.zeros((n_d, 3)), fps_drive)
    video = track.resampled(fps_video).weights.copy()
    video = np.roll(video, 1, axis=0)  # robot one video frame late
    video[0] = 0.0
    video[:, ARKIT_INDEX["eyeBlinkLeft"]] = 1.0 - video[:, ARKIT_INDEX["eyeBlinkLeft"]]  # inverted: r = -1
    video[5] = np.nan  # a frame without a face
    fid = retargeting_fidelity(video, fps_video, track)
    assert fid.fps == fps_video and fid.n_frames == int(fps_video * seconds)
    assert set(fid.channels) == set(FIDELITY_CHANNELS)
    assert fid.channels["jawOpen"].lag == 1
    assert fid.channels["jawOpen"].r == pytest.approx(1.0, abs=1e-6)
    assert fid.channels["eyeBlinkLeft"].r < 0  # best of a negative correlation stays negative
    assert fid.channels["mouthSmileLeft"].r is None
    defined = [c.r for c in fid.channels.values() if c.r is not None]
    assert len(defined) == 2
    assert fid.mean_r == pytest.approx(np.mean(defined))
