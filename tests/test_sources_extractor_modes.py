"""FaceExtractor running modes: options in one object, IMAGE mode reads each frame on its own."""

import numpy as np
import pytest
from skimage import data, transform

from singingbot.sources.face_extractor import FaceExtractor, FaceExtractorOptions


def _rotated(deg: float) -> np.ndarray:
    return (transform.rotate(data.astronaut(), deg, mode="reflect") * 255).astype(np.uint8)


def test_options_are_validated():
    with pytest.raises(ValueError, match=r"running_mode 'live': expected one of video, image"):
        FaceExtractorOptions(running_mode="live")
    with pytest.raises(ValueError, match=r"min_confidence must be in \(0, 1\), got 1.5"):
        FaceExtractorOptions(min_confidence=1.5)
    with pytest.raises(ValueError, match="pass either options or model_path/min_confidence, not both"):
        FaceExtractor(min_confidence=0.3, options=FaceExtractorOptions())


def test_image_mode_equals_a_fresh_video_graph_per_frame_and_needs_no_clock():
    """IMAGE mode on frames in any order reads what re-opening the VIDEO-mode extractor per frame reads."""
    frames = [_rotated(d) for d in (0, 15, -10, 0)]
    fresh = []
    for f in frames:
        with FaceExtractor() as fx:
            fresh.append(fx.detect(f, 0))
    with FaceExtractor.create_from_options(FaceExtractorOptions(running_mode="image")) as fx:
        assert fx.running_mode == "image"
        image = [fx.detect(f) for f in frames[:2]] + [fx.detect(f, 5) for f in frames[2:]]  # stamps ignored
        assert fx.detect(np.zeros((240, 320, 3), np.uint8)) is None
    for a, b in zip(fresh, image, strict=True):
        assert a is not None and b is not None
        assert np.abs(a.weights - b.weights).max() < 1e-4
        assert np.abs(a.head_pose - b.head_pose).max() < 1e-4
        assert a.confidence == pytest.approx(b.confidence, abs=1e-4)
    # the first and the last frame are the same image: IMAGE mode carries nothing over
    assert np.abs(image[0].weights - image[3].weights).max() < 1e-6


def test_video_mode_still_needs_increasing_timestamps():
    with FaceExtractor(options=FaceExtractorOptions(running_mode="video")) as fx:
        with pytest.raises(ValueError, match="VIDEO running mode needs a timestamp_ms for every frame"):
            fx.detect(_rotated(0))
        fx.detect(_rotated(0), 10)
        with pytest.raises(ValueError, match="timestamp 10 ms does not increase after 10 ms"):
            fx.detect(_rotated(0), 10)


@pytest.mark.parametrize("mode", ["video", "image"])
def test_without_detection_confidence_the_readings_are_the_same_and_confidence_is_nan(mode):
    """Skipping the per-frame face detector changes nothing but the confidence (NaN instead of a score)."""
    frames = [_rotated(d) for d in (0, 10, -5)]
    with FaceExtractor(options=FaceExtractorOptions(running_mode=mode)) as fx:
        full = [fx.detect(f, 100 * (i + 1)) for i, f in enumerate(frames)]
    with FaceExtractor(options=FaceExtractorOptions(running_mode=mode, detection_confidence=False)) as fx:
        assert fx._detector is None
        lean = [fx.detect(f, 100 * (i + 1)) for i, f in enumerate(frames)]
    for a, b in zip(full, lean, strict=True):
        assert a is not None and b is not None
        assert 0.5 <= a.confidence <= 1.0 and np.isnan(b.confidence)
        assert np.abs(a.weights - b.weights).max() < 1e-4
        assert np.abs(a.head_pose - b.head_pose).max() < 1e-4
        assert np.abs(a.landmarks - b.landmarks).max() < 1e-5
