import numpy as np
import pytest

from singingbot.errors import ConfigError
from singingbot.smoothing import DEFAULT_SIGMAS_S, gaussian_smooth, smooth_track
from singingbot.tracks import BlendshapeTrack
from singingbot.vocabulary import ARKIT_INDEX


def test_impulse_response_has_the_requested_width():
    x = np.zeros(201)
    x[100] = 1.0
    y = gaussian_smooth(x, 3.0)
    t = np.arange(201) - 100
    assert y.sum() == pytest.approx(1.0)
    assert np.sqrt((y * t**2).sum()) == pytest.approx(3.0, rel=0.01)


def test_constant_and_held_edges_are_not_pulled_toward_zero():
    x = np.full((50, 2), 0.7)
    np.testing.assert_allclose(gaussian_smooth(x, 5.0), 0.7, atol=1e-12)
    step = np.r_[np.ones(30), np.zeros(30)]
    y = gaussian_smooth(step, 2.0)
    assert y[0] == pytest.approx(1.0) and y[-1] == pytest.approx(0.0)


def test_sigma_in_seconds_means_the_same_at_25_and_30_fps():
    def smoothed(fps):
        t = np.arange(int(4 * fps)) / fps
        w = np.zeros((len(t), 52))
        w[:, ARKIT_INDEX["browInnerUp"]] = 0.5 + 0.4 * np.sin(2 * np.pi * 3.0 * t)
        out = smooth_track(BlendshapeTrack(w, np.zeros((len(t), 3)), fps))
        return t, out.channel("browInnerUp")

    t25, y25 = smoothed(25.0)
    t30, y30 = smoothed(30.0)
    # Away from the edges, both equal the analytic Gaussian response to a 3 Hz sine.
    gain = np.exp(-2 * np.pi**2 * DEFAULT_SIGMAS_S["brows"] ** 2 * 3.0**2)
    for t, y in ((t25, y25), (t30, y30)):
        mid = (t > 0.5) & (t < 3.5)
        expected = 0.5 + 0.4 * gain * np.sin(2 * np.pi * 3.0 * t[mid])
        np.testing.assert_allclose(y[mid], expected, atol=0.01)


def test_groups_get_their_own_widths():
    rng = np.random.default_rng(0)
    w = rng.random((300, 52))
    out = smooth_track(BlendshapeTrack(w, np.zeros((300, 3)), 30.0))
    rough = lambda x: np.std(np.diff(x))  # noqa: E731
    jaw = rough(out.channel("jawOpen"))
    brow = rough(out.channel("browInnerUp"))
    assert brow < 0.5 * jaw
    assert out.metadata["smoothing_sigmas_s"]["mouth"] == DEFAULT_SIGMAS_S["mouth"]


def test_zero_sigma_is_identity_and_bad_groups_are_named():
    rng = np.random.default_rng(1)
    w = rng.random((20, 52))
    track = BlendshapeTrack(w, np.zeros((20, 3)), 30.0)
    zero = {g: 0.0 for g in DEFAULT_SIGMAS_S}
    np.testing.assert_array_equal(smooth_track(track, zero).weights, track.weights)
    with pytest.raises(ConfigError, match="smoothing: unknown channel group 'lips'"):
        smooth_track(track, {"lips": 0.1})
    with pytest.raises(ConfigError, match="group 'mouth': expected a sigma in seconds >= 0, got -1"):
        smooth_track(track, {"mouth": -1})
