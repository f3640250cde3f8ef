import os

import numpy as np
import pytest

from singingbot.sources.blendshape_head import LANDMARK_SUBSET, BlendshapeHead, subset_pixels

pytest.importorskip("ai_edge_litert")


def test_subset_is_mediapipes_146_landmarks_with_both_irises():
    assert len(LANDMARK_SUBSET) == 146 and len(set(LANDMARK_SUBSET)) == 146
    assert list(LANDMARK_SUBSET) == sorted(LANDMARK_SUBSET)
    assert set(range(468, 478)) <= set(LANDMARK_SUBSET)


def test_wrong_shape_is_a_clear_error():
    with pytest.raises(ValueError, match=r"expected 146 landmarks of \(x, y\) pixels, got shape \(10, 2\)"):
        BlendshapeHead()(np.zeros((10, 2)))


@pytest.mark.skipif(not os.environ.get("MUJOCO_GL"), reason="needs an off-screen GL (MUJOCO_GL)")
def test_reproduces_the_extractor_on_a_rendered_face():
    from singingbot.mapping import load_mapping_config
    from singingbot.motor_layout import default_layout
    from singingbot.sim import SimHobbs
    from singingbot.sources.face_extractor import FaceExtractor

    command = load_mapping_config().rest.copy()
    command[default_layout().motor_index["jaw_open"]] = 0.6
    with SimHobbs(size=256) as sim, FaceExtractor() as extractor:
        sim.settle(command, seconds=0.5)
        image = sim.get_observation()["image"]
        obs = extractor.detect(image, 0)
    assert obs is not None
    weights = BlendshapeHead().from_landmarks(obs.landmarks, image.shape[1], image.shape[0])
    np.testing.assert_allclose(weights, obs.weights, atol=1e-5)
    assert subset_pixels(obs.landmarks, 256, 256).shape == (146, 2)
