"""EDR: hull areas of known point sets, the 5% outlier rule, degenerate sets, and the VA table."""

import numpy as np
import pytest

from singingbot.metrics.edr_math import emotion_dynamic_range, hull_area, split_outliers
from singingbot.metrics.va_table import FER_CLASSES, VA_COORDINATES, probabilities_to_va


def _square_points(rng, n, half=0.5):
    corners = np.array([[-half, -half], [half, -half], [half, half], [-half, half]])
    inner = rng.uniform(-half * 0.9, half * 0.9, size=(n - 4, 2))
    return np.vstack([corners, inner])


def test_square_and_triangle_areas():
    rng = np.random.default_rng(0)
    assert hull_area(_square_points(rng, 19))[0] == pytest.approx(1.0)  # 19 points: nothing removed
    assert emotion_dynamic_range(_square_points(rng, 19)).area == pytest.approx(1.0)
    tri = np.array([[0, 0], [1, 0], [0, 1], [0.2, 0.2], [0.1, 0.5]])
    area, hull = hull_area(tri)
    assert area == pytest.approx(0.5)
    assert len(hull) == 3


def test_planted_outliers_are_removed():
    rng = np.random.default_rng(1)
    square = _square_points(rng, 95, half=0.25)  # area 0.25
    planted = np.array([[0.95, 0.9], [-0.9, 0.95], [0.9, -0.95], [-0.95, -0.9], [0.0, 0.99]])
    res = emotion_dynamic_range(np.vstack([square, planted]))
    assert len(res.outliers) == 5
    assert {tuple(p) for p in res.outliers} == {tuple(p) for p in planted}
    assert res.area == pytest.approx(0.25)
    # without the rule the hull would take the planted points
    assert hull_area(np.vstack([square, planted]))[0] > 2.0


def test_outlier_count_is_floor_of_five_percent():
    pts = np.random.default_rng(2).normal(size=(59, 2))
    assert len(split_outliers(pts)[1]) == 2  # floor(2.95)
    assert len(split_outliers(pts[:20])[1]) == 1
    assert len(split_outliers(pts[:19])[1]) == 0


def test_degenerate_sets_have_zero_area():
    assert emotion_dynamic_range(np.zeros((0, 2))).area == 0.0
    assert emotion_dynamic_range(np.array([[0.1, 0.2], [0.3, 0.4]])).area == 0.0
    line = np.column_stack([np.linspace(-1, 1, 30), 0.5 * np.linspace(-1, 1, 30)])
    assert emotion_dynamic_range(line).area == 0.0
    same = np.tile([[0.3, -0.2]], (40, 1))
    res = emotion_dynamic_range(same)
    assert res.area == 0.0 and len(res.hull) == 0


def test_non_finite_points_are_ignored():
    pts = np.array([[0, 0], [1, 0], [0, 1], [np.nan, 0.5]])
    assert emotion_dynamic_range(pts).area == pytest.approx(0.5)


def test_va_table_one_hot_and_mixtures():
    eye = np.eye(len(FER_CLASSES))
    va = probabilities_to_va(eye)
    for i, name in enumerate(FER_CLASSES):
        np.testing.assert_allclose(va[i], VA_COORDINATES[name])
    np.testing.assert_allclose(VA_COORDINATES["happy"], (0.81, 0.51))
    np.testing.assert_allclose(VA_COORDINATES["neutral"], (0.0, 0.0))
    half = np.zeros(7)
    half[FER_CLASSES.index("happy")] = 2.0  # unnormalized on purpose
    half[FER_CLASSES.index("sad")] = 2.0
    np.testing.assert_allclose(probabilities_to_va(half), [(0.81 - 0.63) / 2, (0.51 - 0.27) / 2])
    np.testing.assert_allclose(probabilities_to_va(np.zeros(7)), [0.0, 0.0])
