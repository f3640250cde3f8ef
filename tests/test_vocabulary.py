import numpy as np
import pytest

from singingbot import vocabulary as v


def test_arkit_has_52_unique_names_in_apple_order():
    assert len(v.ARKIT_NAMES) == 52 == len(set(v.ARKIT_NAMES))
    assert v.ARKIT_NAMES[:2] == ("eyeBlinkLeft", "eyeLookDownLeft")
    assert v.ARKIT_NAMES[17] == "jawOpen" and v.ARKIT_NAMES[-1] == "tongueOut"


def test_mediapipe_order_maps_by_name_and_fills_tongue():
    assert v.MEDIAPIPE_NAMES[0] == "_neutral" and "tongueOut" not in v.MEDIAPIPE_NAMES
    scores = np.arange(52, dtype=float) / 100  # score i belongs to MEDIAPIPE_NAMES[i]
    arkit = v.from_mediapipe(scores)
    for i, name in enumerate(v.MEDIAPIPE_NAMES[1:], start=1):
        assert arkit[v.ARKIT_INDEX[name]] == pytest.approx(i / 100)
    assert arkit[v.ARKIT_INDEX["tongueOut"]] == 0.0
    assert v.MEDIAPIPE_NAMES.index("jawOpen") != v.ARKIT_INDEX["jawOpen"]


def test_emotalk_round_trip_and_batch_shape():
    rng = np.random.default_rng(0)
    x = rng.random((7, 52))
    assert np.array_equal(v.from_emotalk(v.to_emotalk(x)), x)
    assert v.EMOTALK_NAMES == tuple(sorted(v.ARKIT_NAMES))


def test_reorder_rejects_wrong_width():
    with pytest.raises(ValueError, match="values have 3 columns but 2 names were given"):
        v.reorder(np.zeros(3), ["jawOpen", "mouthClose"])


def test_groups_partition_the_52_names():
    names = [n for g in v.BLENDSHAPE_GROUPS.values() for n in g]
    assert sorted(names) == sorted(v.ARKIT_NAMES)
