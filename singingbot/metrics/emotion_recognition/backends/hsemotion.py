"""Paper-comparable: a user-supplied HSEmotion valence-arousal ONNX model (--emotion-model)

The paper's EDR uses HSEmotion (Savchenko 2022/2023). Its multi-task VA models (``enet_b0_8_va_mtl``,
``mbf_va_mtl``, ``mobilevit_va_mtl``) output 10 numbers per face: 8 emotion logits (Anger, Contempt,
Disgust, Fear, Happiness, Neutral, Sadness, Surprise) then valence, arousal. Preprocessing as the
``hsemotion-onnx`` / EmotiEffLib ONNX recognizers do it: the RGB face crop (here the landmarks' bounding
box, as HSEmotion's demo) resized with bilinear interpolation to the model's input size, scaled to
[0, 1], normalized per channel, channels first. Size and normalization follow the file name as those
libraries do: ``mbf_*`` models take 112x112 with mean = std = 0.5; ``*_b2_*`` 260x260 and others 224x224
with the ImageNet mean (0.485, 0.456, 0.406) and std (0.229, 0.224, 0.225). A static input size in the
ONNX file overrides the name rule. Needs ``onnxruntime``.
"""

from pathlib import Path

import cv2
import numpy as np

from singingbot.errors import MissingResourceError
from singingbot.metrics.emotion_recognition.recognizer import EmotionBackend, EmotionFrame
from singingbot.metrics.face_crops import hsemotion_face_crop, landmark_box
from singingbot.metrics.resources import HSEMOTION_ENV, HSEMOTION_SOURCE

HSEMOTION_CLASSES: tuple[str, ...] = (
    "anger", "contempt", "disgust", "fear", "happiness", "neutral", "sadness", "surprise",
)  # fmt: skip
IMAGENET_MEAN = np.array([0.485, 0.456, 0.406], dtype=np.float32)
IMAGENET_STD = np.array([0.229, 0.224, 0.225], dtype=np.float32)
MBF_MEAN = MBF_STD = np.array([0.5, 0.5, 0.5], dtype=np.float32)


def model_conventions(name: str) -> tuple[int, np.ndarray, np.ndarray]:
    """``(size, mean, std)`` the HSEmotion/EmotiEffLib recognizers use for a model file name."""
    if "mbf_" in name:
        return 112, MBF_MEAN, MBF_STD
    return (260 if "_b2_" in name else 224), IMAGENET_MEAN, IMAGENET_STD


def _input_size(shape: list, default: int) -> int:
    h, w = (shape[2], shape[3]) if len(shape) == 4 else (None, None)
    if isinstance(h, int) and isinstance(w, int) and h == w and h > 0:
        return h
    return default


def preprocess(
    face_rgb: np.ndarray, size: int, *, mean: np.ndarray = IMAGENET_MEAN, std: np.ndarray = IMAGENET_STD
) -> np.ndarray:
    """(h, w, 3) uint8 RGB crop -> (1, 3, size, size) float32, ``(x / 255 - mean) / std`` per channel."""
    x = cv2.resize(face_rgb, (size, size)).astype(np.float32) / 255.0
    x = (x - mean) / std
    return x.transpose(2, 0, 1)[None].astype(np.float32)


class HSEmotionVA:
    """An HSEmotion ``*_va_mtl`` ONNX model as an :class:`~singingbot.metrics.emotion_recognition.recognizer.EmotionRecognizer`.

    Raises
    ------
    MissingResourceError
        The file is absent, not loadable by onnxruntime, or its output is not 8 logits + valence, arousal.
    """

    paper_comparable = True

    def __init__(self, model_path: str | Path):
        self.model_path = Path(model_path)
        if not self.model_path.is_file():
            raise MissingResourceError(f"{self.model_path}: emotion model not found; expected {HSEMOTION_SOURCE}")
        try:
            import onnxruntime as ort
        except ImportError:
            raise MissingResourceError("the HSEmotion backend needs onnxruntime: pip install onnxruntime") from None
        try:
            self._session = ort.InferenceSession(str(self.model_path), providers=["CPUExecutionProvider"])
        except Exception as exc:  # onnxruntime raises its own exception types for invalid files
            raise MissingResourceError(
                f"{self.model_path}: onnxruntime cannot load it ({exc.__class__.__name__}); expected {HSEMOTION_SOURCE}"
            ) from None
        inp = self._session.get_inputs()[0]
        self._input_name = inp.name
        size, self.mean, self.std = model_conventions(self.model_path.name)
        self.size = _input_size(list(inp.shape), size)
        self.name = f"hsemotion:{self.model_path.stem}"
        out = self._session.run(None, {self._input_name: np.zeros((1, 3, self.size, self.size), np.float32)})[0]
        if np.asarray(out).reshape(-1).size != len(HSEMOTION_CLASSES) + 2:
            raise MissingResourceError(
                f"{self.model_path}: outputs {np.asarray(out).reshape(-1).size} values per face, expected 10 "
                "(8 emotion logits, then valence and arousal: a *_va_mtl model)"
            )

    def scores(self, face_rgb: np.ndarray) -> np.ndarray:
        """Raw model output (10,) for one RGB face crop."""
        out = self._session.run(
            None, {self._input_name: preprocess(face_rgb, self.size, mean=self.mean, std=self.std)}
        )[0]
        return np.asarray(out, dtype=np.float64).reshape(-1)

    def predict(self, rgb: np.ndarray, landmarks: np.ndarray) -> EmotionFrame:
        """Emotion of the landmarked face in an RGB frame."""
        h, w = rgb.shape[:2]
        crop = hsemotion_face_crop(rgb, landmark_box(landmarks, w, h))
        if crop.size == 0:
            crop = rgb
        s = self.scores(crop)
        logits = s[:-2]
        e = np.exp(logits - logits.max())
        p = e / e.sum()
        label = HSEMOTION_CLASSES[int(np.argmax(p))]
        return EmotionFrame(float(s[-2]), float(s[-1]), label, dict(zip(HSEMOTION_CLASSES, p.tolist(), strict=True)))


PLUGIN = EmotionBackend(HSEmotionVA, model_env=HSEMOTION_ENV, model_source=HSEMOTION_SOURCE)
