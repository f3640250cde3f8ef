"""MediaPipe's blendshape stage on its own: 146 face landmarks (image pixels) -> 52 ARKit scores.

The Face Landmarker computes blendshapes from landmarks alone, with the small model
``face_blendshapes.tflite`` inside ``face_landmarker.task``, fed 146 of the 478 landmarks
(``kLandmarksSubsetIdxs`` in MediaPipe's ``face_blendshapes_graph.cc``) as ``(x * width, y * height)``.
Running it here on landmarks we choose tells what *any* face could make MediaPipe read
(``benchmarks/bench_perceivable.py``); on the landmarks of a real detection it reproduces the
extractor's weights (tested to 1e-5).
"""

import io
import zipfile

import numpy as np

from singingbot.sources.face_extractor import locate_model
from singingbot.vocabulary import from_mediapipe

LANDMARK_SUBSET: tuple[int, ...] = (
    0, 1, 4, 5, 6, 7, 8, 10, 13, 14, 17, 21, 33, 37, 39, 40, 46, 52, 53, 54, 55, 58, 61, 63, 65, 66,
    67, 70, 78, 80, 81, 82, 84, 87, 88, 91, 93, 95, 103, 105, 107, 109, 127, 132, 133, 136, 144, 145,
    146, 148, 149, 150, 152, 153, 154, 155, 157, 158, 159, 160, 161, 162, 163, 168, 172, 173, 176, 178,
    181, 185, 191, 195, 197, 234, 246, 249, 251, 263, 267, 269, 270, 276, 282, 283, 284, 285, 288, 291,
    293, 295, 296, 297, 300, 308, 310, 311, 312, 314, 317, 318, 321, 323, 324, 332, 334, 336, 338, 356,
    361, 362, 365, 373, 374, 375, 377, 378, 379, 380, 381, 382, 384, 385, 386, 387, 388, 389, 390, 397,
    398, 400, 402, 405, 409, 415, 454, 466, 468, 469, 470, 471, 472, 473, 474, 475, 476, 477,
)  # fmt: skip
"""Face-mesh indices of the landmarks the blendshape model reads, in its input order."""


class BlendshapeHead:
    """The blendshape model of the extractor's ``face_landmarker.task`` (located and sha256-checked by
    :func:`~singingbot.sources.face_extractor.locate_model`).

    Call it with pixel coordinates of the 146 subset landmarks, shape (146, 2), or with all 478
    normalized landmarks and the image size (:meth:`from_landmarks`). Returns ARKit-52 weights in
    ``singingbot.vocabulary`` order, each in [0, 1].
    """

    def __init__(self) -> None:
        from ai_edge_litert.interpreter import Interpreter

        with zipfile.ZipFile(io.BytesIO(locate_model().read_bytes())) as bundle:
            model = bundle.read("face_blendshapes.tflite")
        self._interpreter = Interpreter(model_content=model)
        self._interpreter.allocate_tensors()
        self._input = self._interpreter.get_input_details()[0]["index"]
        self._output = self._interpreter.get_output_details()[0]["index"]

    def __call__(self, points_px: np.ndarray) -> np.ndarray:
        points = np.asarray(points_px, dtype=np.float32)
        if points.shape != (len(LANDMARK_SUBSET), 2):
            raise ValueError(f"expected {len(LANDMARK_SUBSET)} landmarks of (x, y) pixels, got shape {points.shape}")
        self._interpreter.set_tensor(self._input, points[None])
        self._interpreter.invoke()
        return np.clip(from_mediapipe(self._interpreter.get_tensor(self._output).copy()), 0.0, 1.0)

    def from_landmarks(self, landmarks: np.ndarray, width: int, height: int) -> np.ndarray:
        """Weights from the extractor's 478 normalized landmarks (shape (478, 2 or 3)) in a width x height image."""
        return self(subset_pixels(landmarks, width, height))


def subset_pixels(landmarks: np.ndarray, width: int, height: int) -> np.ndarray:
    """The model's input: the 146 subset landmarks of (478, 2 or 3) normalized landmarks, in pixels."""
    lm = np.asarray(landmarks, dtype=np.float64)
    return lm[list(LANDMARK_SUBSET), :2] * np.array([width, height])
