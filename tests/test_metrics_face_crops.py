"""Crop geometry for SyncNet (syncnet_python's crop_video), fer and HSEmotion."""

import numpy as np
import pytest

from singingbot.metrics.face_crops import (
    SyncNetCropper,
    fer_face_crop,
    hsemotion_face_crop,
    landmark_box,
    syncnet_crop,
)


def _coord_image(h=200, w=200):
    """RGB image with R = column index, G = row index."""
    img = np.zeros((h, w, 3), np.uint8)
    img[:, :, 0] = np.arange(w)[None, :]
    img[:, :, 1] = np.arange(h)[:, None]
    return img


def test_syncnet_crop_takes_the_standard_window():
    bgr = _coord_image()[:, :, ::-1].copy()
    # box 60..140 x 50..150 -> s = 50, centre (100, 100): rows 50..190, cols 30..170
    crop = syncnet_crop(bgr, 50.0, 100.0, 100.0)
    assert crop.shape == (224, 224, 3)
    assert crop[0, 0, 2] == pytest.approx(30, abs=1)  # BGR: channel 2 is R = column
    assert crop[0, 0, 1] == pytest.approx(50, abs=1)
    assert crop[-1, -1, 2] == pytest.approx(169, abs=1.5)
    assert crop[-1, -1, 1] == pytest.approx(189, abs=1.5)


def test_syncnet_crop_pads_with_grey_110():
    bgr = np.zeros((100, 100, 3), np.uint8)
    crop = syncnet_crop(bgr, 40.0, 10.0, 10.0)  # mostly outside the frame, up and left
    assert crop[0, 0, 0] == 110 and crop[-1, -1, 0] == 0


def test_cropper_delays_by_six_frames_and_median_filters_boxes():
    cropper = SyncNetCropper()
    img = _coord_image()
    out = []
    good = (60.0, 50.0, 140.0, 150.0)
    for k in range(20):
        box = (0.0, 0.0, 20.0, 20.0) if k == 10 else good  # one wild detection
        out += list(cropper.push(img, box))
        assert len(out) == max(0, k + 1 - 6)
    out += list(cropper.flush())
    assert len(out) == 20
    np.testing.assert_array_equal(out[10], out[9])  # the outlier box was filtered away


def test_cropper_uses_the_first_face_for_earlier_frames_and_counts_misses():
    cropper = SyncNetCropper()
    img = _coord_image()
    out = []
    for k in range(15):
        out += list(cropper.push(img, None if k < 3 else (60.0, 50.0, 140.0, 150.0)))
    out += list(cropper.flush())
    assert cropper.n_without_face == 3
    assert len(out) == 15
    np.testing.assert_array_equal(out[0], out[7])  # zero-padded median at the start picks the same box


def test_fer_and_hsemotion_crops():
    gray = np.tile(np.arange(200, dtype=np.uint8)[None, :], (200, 1))
    crop = fer_face_crop(gray, (50.0, 60.0, 130.0, 160.0))  # 80 x 100 -> square 100 x 100 at x = 40
    assert crop.shape == (64, 64)
    # columns 40 - 10 .. 140 + 10 of the original
    assert crop[0, 0] == pytest.approx(30, abs=2)
    assert crop[0, -1] == pytest.approx(149, abs=2)
    rgb = _coord_image()
    face = hsemotion_face_crop(rgb, (-5.0, 20.5, 80.0, 90.0))
    assert face.shape == (70, 80, 3)
    lm = np.zeros((478, 3))
    lm[:, 0] = np.linspace(0.25, 0.75, 478)
    lm[:, 1] = 0.5
    lm[0, 1], lm[1, 1] = 0.1, 0.9
    assert landmark_box(lm, 200, 100) == pytest.approx((50.0, 10.0, 150.0, 90.0))
