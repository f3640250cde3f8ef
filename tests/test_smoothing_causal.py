import numpy as np
import pytest

from singingbot.errors import ConfigError
from singingbot.smoothing import DEFAULT_TIME_CONSTANTS_S, CausalSmoother, causal_smooth_track, delay_s
from singingbot.smoothing.causal import causal_smooth, decay_factor
from singingbot.tracks import BlendshapeTrack
from singingbot.vocabulary import ARKIT_INDEX

FPS = 30.0


def _stream(smoother, weights, pose):
    out_w, out_p = [], []
    for w, p in zip(weights, pose, strict=True):
        a, b = smoother.step(w, p)
        out_w.append(a)
        out_p.append(b)
    return np.array(out_w), np.array(out_p)


def test_a_step_moves_no_output_before_its_frame():
    n, k = 60, 25
    w = np.zeros((n, 52))
    w[k:] = 0.8
    pose = np.zeros((n, 3))
    pose[k:] = 0.3
    y_w, y_p = _stream(CausalSmoother(FPS), w, pose)
    assert np.all(y_w[:k] == 0.0) and np.all(y_p[:k] == 0.0)
    assert np.all(y_w[k] > 0.0) and np.all(y_p[k] > 0.0)  # and it does move at the step's frame
    # Analytic step response: y[k + j] = 0.8 (1 - a^(j + 1)).
    a = decay_factor(DEFAULT_TIME_CONSTANTS_S["brows"], FPS)
    j = np.arange(n - k)
    np.testing.assert_allclose(y_w[k:, ARKIT_INDEX["browInnerUp"]], 0.8 * (1 - a ** (j + 1)), atol=1e-12)


def test_ramp_lags_by_the_documented_delay():
    # A ramp x = v t comes out as v (t - delay) once the start has decayed: the delay is exact.
    fps, n = FPS, 600
    t = np.arange(n) / fps
    for group, tau in DEFAULT_TIME_CONSTANTS_S.items():
        y = causal_smooth(0.001 * t, decay_factor(tau, fps))
        measured = t[-1] - y[-1] / 0.001
        assert measured == pytest.approx(delay_s(tau, fps), rel=1e-6), group


def test_delay_formula_and_its_large_tau_limit():
    assert delay_s(0.0, FPS) == 0.0
    a = np.exp(-1 / (0.1 * 30))
    assert delay_s(0.1, 30.0) == pytest.approx(a / (1 - a) / 30)
    assert delay_s(0.1, 30.0) * 1000 == pytest.approx(84.3, abs=0.1)  # the table in the docstring
    assert delay_s(0.02, 30.0) * 1000 == pytest.approx(7.8, abs=0.1)
    assert delay_s(2.0, 30.0) == pytest.approx(2.0 - 1 / 60, abs=1e-3)  # ~ tau - 1 / (2 fps)


def test_measured_group_delay_of_a_slow_sine_matches():
    # Phase lag / angular frequency at 0.3 Hz (well inside the pass band) equals the centroid delay.
    fps, f = FPS, 0.3
    t = np.arange(int(60 * fps)) / fps
    x = np.sin(2 * np.pi * f * t)
    tau = DEFAULT_TIME_CONSTANTS_S["head_pose"]
    y = causal_smooth(x, decay_factor(tau, fps))
    keep = t > 10  # transient gone
    z = np.exp(-2j * np.pi * f * t[keep])
    phase = np.angle((y[keep] * z).sum()) - np.angle((x[keep] * z).sum())
    measured = -phase / (2 * np.pi * f)
    assert measured == pytest.approx(delay_s(tau, fps), rel=0.02)


def test_gain_matches_the_analytic_response():
    fps, f, tau = FPS, 8.0, DEFAULT_TIME_CONSTANTS_S["mouth"]
    t = np.arange(int(20 * fps)) / fps
    y = causal_smooth(np.sin(2 * np.pi * f * t), decay_factor(tau, fps))
    a = decay_factor(tau, fps)
    gain = (1 - a) / abs(1 - a * np.exp(-2j * np.pi * f / fps))
    amp = np.sqrt(2 * np.mean(y[t > 2] ** 2))
    assert amp == pytest.approx(gain, rel=0.02)
    assert gain == pytest.approx(0.78, abs=0.01)


def test_streaming_equals_batch_and_constants_pass():
    rng = np.random.default_rng(3)
    n = 200
    w = rng.random((n, 52))
    pose = rng.normal(0, 0.2, (n, 3))
    y_w, y_p = _stream(CausalSmoother(25.0, time_constants={"mouth": 0.05}), w, pose)
    batch = causal_smooth_track(BlendshapeTrack(w, pose, 25.0), {"mouth": 0.05})
    np.testing.assert_allclose(y_w, batch.weights, atol=1e-12)
    np.testing.assert_allclose(y_p, batch.head_pose, atol=1e-12)
    assert batch.metadata["causal_time_constants_s"]["mouth"] == 0.05
    const = causal_smooth_track(BlendshapeTrack(np.full((50, 52), 0.6), np.full((50, 3), -0.1), 30.0))
    np.testing.assert_allclose(const.weights, 0.6, atol=1e-12)
    np.testing.assert_allclose(const.head_pose, -0.1, atol=1e-12)


def test_groups_get_their_own_time_constants_and_reset_forgets():
    s = CausalSmoother(FPS)
    s.step(np.zeros(52), np.zeros(3))
    w, p = s.step(np.ones(52), np.ones(3))
    a_mouth = decay_factor(DEFAULT_TIME_CONSTANTS_S["mouth"], FPS)
    a_brow = decay_factor(DEFAULT_TIME_CONSTANTS_S["brows"], FPS)
    assert w[ARKIT_INDEX["jawOpen"]] == pytest.approx(1 - a_mouth)
    assert w[ARKIT_INDEX["browInnerUp"]] == pytest.approx(1 - a_brow)
    assert p[0] == pytest.approx(1 - decay_factor(0.10, FPS))
    s.reset()
    w, _ = s.step(np.full(52, 0.3), np.zeros(3))
    np.testing.assert_allclose(w, 0.3)
    assert s.delays_s["mouth"] == pytest.approx(delay_s(0.02, FPS))


def test_zero_time_constant_is_identity_and_bad_settings_are_named():
    rng = np.random.default_rng(1)
    w = rng.random((20, 52))
    track = BlendshapeTrack(w, np.zeros((20, 3)), 30.0)
    out = causal_smooth_track(track, {g: 0.0 for g in DEFAULT_TIME_CONSTANTS_S})
    np.testing.assert_array_equal(out.weights, w)
    with pytest.raises(ConfigError, match="^causal smoothing: unknown channel group 'lips'; expected one of mouth"):
        CausalSmoother(30.0, time_constants={"lips": 0.1})
    with pytest.raises(
        ConfigError, match=r"^causal smoothing: group 'mouth': expected a time constant in seconds >= 0, got -1$"
    ):
        CausalSmoother(30.0, time_constants={"mouth": -1})
    with pytest.raises(ValueError, match="expected 52 weights and 3 head-pose angles, got 54 values"):
        CausalSmoother(30.0).step(np.zeros(51), np.zeros(3))


def test_uneven_frames_follow_the_same_continuous_time_filter():
    # Two frames of 1/30 s equal one step of 2/30 s when the input is held (exp(-dt/tau) composes).
    a, b = CausalSmoother(FPS), CausalSmoother(FPS)
    for s in (a, b):
        s.step(np.zeros(52), np.zeros(3))
    a.step(np.ones(52), np.ones(3))
    wa, pa = a.step(np.ones(52), np.ones(3))
    wb, pb = b.step(np.ones(52), np.ones(3), dt_s=2 / FPS)
    np.testing.assert_allclose(wa, wb, atol=1e-12)
    np.testing.assert_allclose(pa, pb, atol=1e-12)
    w1, _ = CausalSmoother(FPS).step(np.ones(52), np.ones(3), dt_s=1 / FPS)
    np.testing.assert_allclose(w1, 1.0)
