"""RT, NNR and Zhu et al. on constructed data: exact retrieval, known linear map, training values only."""

import numpy as np
import pytest

from singingbot.baselines import DirectRegression, NearestNeighbor, RandomTrainingSamples, load_baseline
from singingbot.dataset.pairs import PairedData
from singingbot.errors import ConfigError, MissingResourceError
from singingbot.motor_layout import load_motor_layout
from singingbot.tracks import BlendshapeTrack


def make_pairs(n: int, seed: int = 0, linear: np.ndarray | None = None, detected_every: int = 0) -> PairedData:
    rng = np.random.default_rng(seed)
    weights = rng.uniform(0, 1, size=(n, 52))
    head = rng.uniform(-0.3, 0.3, size=(n, 3))
    if linear is None:
        motors = rng.uniform(0, 1, size=(n, 32))
    else:
        x = np.hstack([weights, head])
        motors = 0.5 + (x - x.mean(axis=0)) @ linear
    detected = np.ones(n, bool)
    if detected_every:
        detected[::detected_every] = False
    return PairedData(motors, weights, head, detected, detected.astype(float))


def known_linear_map(seed: int = 1) -> np.ndarray:
    return np.random.default_rng(seed).normal(0, 0.03, size=(55, 32))


def track_from(weights: np.ndarray, head: np.ndarray, fps: float = 30.0) -> BlendshapeTrack:
    return BlendshapeTrack(weights, head, fps)


def test_nnr_returns_exact_training_pair():
    data = make_pairs(500, seed=2)
    model = NearestNeighbor()
    model.fit(data)
    q = [3, 77, 499, 250]
    feats = data.features()[q]
    dist, idx = model.nearest(feats)
    assert list(idx) == q
    assert np.all(dist == 0.0)
    np.testing.assert_array_equal(model.predict_values(feats, 30.0), data.motors[q])
    # a query slightly off a training point still retrieves that point
    _, idx2 = model.nearest(feats + 1e-4)
    assert list(idx2) == q


def test_nnr_ignores_samples_without_face():
    data = make_pairs(100, seed=3, detected_every=2)  # even rows: no face
    model = NearestNeighbor()
    assert model.fit(data)["n_train"] == 50
    _, idx = model.nearest(data.features()[[0, 1]])  # row 0 not detected, row 1 detected
    np.testing.assert_array_equal(model.motors[idx[1]], data.motors[1])
    assert not any(np.array_equal(model.motors[i], data.motors[0]) for i in range(50))


def test_rt_draws_only_training_values_and_is_seeded():
    data = make_pairs(64, seed=4)
    model = RandomTrainingSamples(seed=7, hold_s=0.1)
    model.fit(data)
    feats = np.zeros((90, 55))
    raw = model.predict_values(feats, 30.0)
    rows = {tuple(r) for r in data.motors}
    assert all(tuple(r) in rows for r in raw)
    assert len({tuple(r) for r in raw}) > 5  # really random, not one value
    # held for 3 frames (0.1 s at 30 fps)
    assert np.array_equal(raw[0], raw[2]) and not np.array_equal(raw[2], raw[3])
    twin = RandomTrainingSamples(seed=7, hold_s=0.1)
    twin.fit(data)
    np.testing.assert_array_equal(twin.predict_values(feats, 30.0), raw)
    other = RandomTrainingSamples(seed=8)
    other.fit(data)
    assert not np.array_equal(other.predict_values(feats, 30.0), raw)


def test_linear_model_recovers_known_map():
    A = known_linear_map()
    data = make_pairs(3000, seed=5, linear=A)
    model = DirectRegression(hidden=(), epochs=400, lr=1e-2, patience=40, weight_decay=0.0, seed=0)
    rep = model.fit(data)
    W = model.net.W[0] / model.net.x_scale[:, None]  # back to raw feature units
    assert np.max(np.abs(W - A)) < 5e-3
    assert rep["val_rmse"] < 2e-3


def test_mlp_fits_known_linear_map_on_validation():
    A = known_linear_map()
    data = make_pairs(3000, seed=6, linear=A)
    model = DirectRegression(hidden=(64, 64), epochs=150, patience=20, seed=0)
    rep = model.fit(data)
    assert rep["n_val"] == 300 and rep["n_train"] == 2700
    assert rep["val_rmse"] < 0.01
    per_motor = np.array(list(rep["val_rmse_per_motor"].values()))
    assert len(per_motor) == 32 and np.all(per_motor < 0.02)
    fresh = make_pairs(200, seed=99, linear=A)
    pred = model.predict_values(fresh.features(), 30.0)
    # fresh data centred on its own mean; compare with the map applied to the training mean
    x_train = data.features()
    expect = 0.5 + (fresh.features() - x_train.mean(axis=0)) @ A
    assert np.sqrt(np.mean((pred - expect) ** 2)) < 0.015


@pytest.mark.parametrize("cls", [RandomTrainingSamples, NearestNeighbor, DirectRegression])
def test_save_load_same_output_and_limits(tmp_path, cls):
    data = make_pairs(400, seed=8)
    model = cls(epochs=5) if cls is DirectRegression else cls()
    model.fit(data)
    path = model.save(tmp_path / f"{model.kind}.npz")
    again = load_baseline(path)
    assert type(again) is cls and again.report == model.report
    rng = np.random.default_rng(0)
    track = track_from(rng.uniform(0, 1, (60, 52)), rng.uniform(-0.2, 0.2, (60, 3)))
    a, b = model.map(track), again.map(track)
    np.testing.assert_array_equal(a.values, b.values)
    robot = load_motor_layout()
    steps = np.abs(np.diff(np.vstack([robot.rest, a.values]), axis=0))
    assert np.all(steps <= robot.max_slew_per_s / 30.0 + 1e-9)
    assert a.values.min() >= 0 and a.values.max() <= 1
    assert a.metadata["baseline"] == model.kind


def test_map_applies_slew_limit_to_raw_predictions():
    data = make_pairs(50, seed=9)
    model = NearestNeighbor()
    model.fit(data)
    w, h = data.weights[[0] * 10 + [1] * 10], data.head_pose[[0] * 10 + [1] * 10]
    out = model.map(track_from(w, h), smooth=False)
    robot = load_motor_layout()
    # after enough frames at one target, the output reaches it exactly (within slew reach)
    reach = robot.max_slew_per_s / 30.0 * 10
    ok = np.abs(data.motors[1] - data.motors[0]) <= reach - 1e-9
    np.testing.assert_allclose(out.values[-1, ok], data.motors[1, ok], atol=1e-12)


def test_load_errors(tmp_path):
    with pytest.raises(MissingResourceError, match="baseline model not found"):
        load_baseline(tmp_path / "nope.npz")
    bad = tmp_path / "bad.npz"
    np.savez(bad, meta=np.array('{"kind": "svm", "format": 1}'))
    with pytest.raises(ConfigError, match=r"key 'kind' is 'svm'; expected one of rt, nnr, zhu"):
        load_baseline(bad)
    with pytest.raises(ConfigError, match="no sample with a detected face"):
        NearestNeighbor().fit(make_pairs(10, detected_every=1))


def test_a_model_predicting_another_motor_count_is_a_config_error():
    rt = RandomTrainingSamples()
    rt.fit(make_pairs(20))
    rt.predict_values = lambda features, fps: np.zeros((len(features), 30))  # a model made for a 30-motor head
    track = BlendshapeTrack(np.zeros((4, 52)), np.zeros((4, 3)), 30.0)
    with pytest.raises(ConfigError, match=r"^rt: the model predicts motor arrays of shape \(30,\), expected \(32,\)"):
        rt.map(track)
