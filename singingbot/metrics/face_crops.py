"""Face crops for the metric models, placed from MediaPipe landmarks.

Three crops, each following the geometry its model was evaluated with:

- SyncNet (:class:`SyncNetCropper`): syncnet_python's ``run_pipeline.crop_video``. From a face box, size
  ``s = max(w, h) / 2`` and centre ``(x, y)`` are median-filtered over 13 frames (``scipy.signal.medfilt``,
  zero padded at the ends, as there), the frame is padded with grey 110, and the crop is rows
  ``y - s .. y + s (1 + 2 cs)``, columns ``x - s (1 + cs) .. x + s (1 + cs)`` with ``cs = 0.4``, resized to
  224x224, BGR. The standard pipeline's box comes from the S3FD detector; here it is the bounding box of
  the 478 landmarks (see docs/metrics.md for how that can shift scores).
- ``fer`` (:func:`fer_face_crop`): the package's own preprocessing after its Haar detector: grey image
  padded by 40 px with the mean of its two bottom rows, box made square, grown by 10 px on each side,
  resized to 64x64.
- HSEmotion (:func:`hsemotion_face_crop`): the landmarks' bounding box, as HSEmotion's own demo crops it.
"""

from collections import deque
from collections.abc import Iterator

import cv2
import numpy as np

SYNCNET_CROP_SIZE = 224
SYNCNET_CROP_SCALE = 0.4
SYNCNET_MEDIAN_FRAMES = 13
SYNCNET_PAD_VALUE = 110
MAX_WAIT_FOR_FACE = 125
"""Frames (5 s at 25 fps) held back waiting for a first face before the default box is used."""
FER_PADDING = 40
FER_OFFSETS = (10, 10)
FER_SIZE = 64


def landmark_box(landmarks: np.ndarray, width: int, height: int) -> tuple[float, float, float, float]:
    """Pixel bounding box ``(x0, y0, x1, y1)`` of normalized landmarks (478, 3) in a ``width`` x ``height`` frame."""
    xs = landmarks[:, 0] * width
    ys = landmarks[:, 1] * height
    return float(xs.min()), float(ys.min()), float(xs.max()), float(ys.max())


def syncnet_crop(
    bgr: np.ndarray, size: float, cx: float, cy: float, crop_scale: float = SYNCNET_CROP_SCALE
) -> np.ndarray:
    """One syncnet_python face crop.

    Parameters
    ----------
    bgr : np.ndarray, shape (H, W, 3), uint8
    size : float
        Half the larger side of the face box, pixels.
    cx, cy : float
        Box centre, pixels.

    Returns
    -------
    np.ndarray, shape (224, 224, 3), uint8, BGR
    """
    bs = max(float(size), 1.0)
    bsi = int(bs * (1 + 2 * crop_scale))
    frame = np.pad(bgr, ((bsi, bsi), (bsi, bsi), (0, 0)), "constant", constant_values=SYNCNET_PAD_VALUE)
    my, mx = cy + bsi, cx + bsi
    face = frame[
        int(my - bs) : int(my + bs * (1 + 2 * crop_scale)),
        int(mx - bs * (1 + crop_scale)) : int(mx + bs * (1 + crop_scale)),
    ]
    return cv2.resize(face, (SYNCNET_CROP_SIZE, SYNCNET_CROP_SIZE))


class SyncNetCropper:
    """Streamed syncnet_python crops: feed frames in order, get crops out six frames later.

    A frame with no face reuses the last face box; frames before the first face take the first face's
    box (or, if none appears within :data:`MAX_WAIT_FOR_FACE` frames, the centred square of the frame's
    shorter side). Memory: the 6 frames of look-ahead the median filter needs (up to 125 while waiting
    for a first face), plus three floats per frame.
    """

    def __init__(self) -> None:
        self._dets: list[tuple[float, float, float]] = []  # (s, x, y) per frame
        self._frames: deque[np.ndarray] = deque()
        self._next = 0  # index of the next frame to emit
        self._last: tuple[float, float, float] | None = None
        self._pending_default: list[int] = []
        self.n_without_face = 0

    def push(self, rgb: np.ndarray, box: tuple[float, float, float, float] | None) -> Iterator[np.ndarray]:
        """Add one RGB frame and its face box (or None); yield the crops that became ready."""
        if box is None:
            self.n_without_face += 1
            det = self._last
        else:
            x0, y0, x1, y1 = box
            det = (max(y1 - y0, x1 - x0) / 2, (x0 + x1) / 2, (y0 + y1) / 2)
            self._last = det
            for i in self._pending_default:  # frames before the first face take its box
                self._dets[i] = det
            self._pending_default = []
        if det is None:
            h, w = rgb.shape[:2]
            det = (min(h, w) / 2 / (1 + SYNCNET_CROP_SCALE), w / 2, h / 2)
            self._pending_default.append(len(self._dets))
        self._dets.append(det)
        self._frames.append(cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
        if len(self._pending_default) > MAX_WAIT_FOR_FACE:  # give up waiting: keep the default boxes
            self._pending_default = []
        half = SYNCNET_MEDIAN_FRAMES // 2
        while self._next + half < len(self._dets) and not self._pending_default:
            yield self._emit()

    def flush(self) -> Iterator[np.ndarray]:
        """Yield the crops still held back at the end of the stream."""
        while self._frames:
            yield self._emit()

    def _emit(self) -> np.ndarray:
        k = self._next
        half = SYNCNET_MEDIAN_FRAMES // 2
        window = np.zeros((SYNCNET_MEDIAN_FRAMES, 3))  # medfilt pads with zeros
        for i in range(-half, half + 1):
            if 0 <= k + i < len(self._dets):
                window[i + half] = self._dets[k + i]
        s, x, y = np.median(window, axis=0)
        self._next += 1
        return syncnet_crop(self._frames.popleft(), s, x, y)


def _square(x: int, y: int, w: int, h: int) -> tuple[int, int, int, int]:
    if h > w:
        x -= (h - w) // 2
        w = h
    elif w > h:
        y -= (w - h) // 2
        h = w
    return x, y, w, h


def fer_face_crop(gray: np.ndarray, box: tuple[float, float, float, float]) -> np.ndarray:
    """The 64x64 grey crop the ``fer`` model expects, from a face box ``(x0, y0, x1, y1)`` in pixels.

    Returns
    -------
    np.ndarray, shape (64, 64), uint8
    """
    mean = float(gray[-2:, :].mean())
    padded = cv2.copyMakeBorder(
        gray, FER_PADDING, FER_PADDING, FER_PADDING, FER_PADDING, cv2.BORDER_CONSTANT, value=mean
    )
    x0, y0, x1, y1 = box
    x, y, w, h = _square(int(x0), int(y0), int(round(x1 - x0)), int(round(y1 - y0)))
    ox, oy = FER_OFFSETS
    c0, c1 = max(0, x - ox + FER_PADDING), x + w + ox + FER_PADDING
    r0, r1 = max(0, y - oy + FER_PADDING), y + h + oy + FER_PADDING
    region = padded[r0:r1, c0:c1]
    if region.size == 0:  # degenerate box: classify the whole frame rather than fail
        region = gray
    return cv2.resize(region, (FER_SIZE, FER_SIZE))


def hsemotion_face_crop(rgb: np.ndarray, box: tuple[float, float, float, float]) -> np.ndarray:
    """The landmarks' bounding box cut from the RGB frame (HSEmotion's demo crop); shape (h, w, 3) uint8."""
    x0, y0, x1, y1 = box
    return rgb[int(max(y0, 0)) : int(y1), int(max(x0, 0)) : int(x1)]
