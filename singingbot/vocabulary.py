"""The ARKit-52 blendshape vocabulary: the single source of truth for names and orders.

``ARKIT_NAMES`` is Apple's ``ARFaceAnchor.BlendShapeLocation`` order (left eye, right eye, jaw,
mouth, brows, cheeks, nose, tongue), which is also the Live Link Face CSV order. Other tools use
other orders: MediaPipe puts ``_neutral`` first and has no ``tongueOut``; EmoTalk uses the 52 names
sorted alphabetically. Convert by *name*, never by index.
"""

from collections.abc import Sequence

import numpy as np

ARKIT_NAMES: tuple[str, ...] = (
    "eyeBlinkLeft", "eyeLookDownLeft", "eyeLookInLeft", "eyeLookOutLeft", "eyeLookUpLeft",
    "eyeSquintLeft", "eyeWideLeft",
    "eyeBlinkRight", "eyeLookDownRight", "eyeLookInRight", "eyeLookOutRight", "eyeLookUpRight",
    "eyeSquintRight", "eyeWideRight",
    "jawForward", "jawLeft", "jawRight", "jawOpen",
    "mouthClose", "mouthFunnel", "mouthPucker", "mouthLeft", "mouthRight",
    "mouthSmileLeft", "mouthSmileRight", "mouthFrownLeft", "mouthFrownRight",
    "mouthDimpleLeft", "mouthDimpleRight", "mouthStretchLeft", "mouthStretchRight",
    "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper",
    "mouthPressLeft", "mouthPressRight", "mouthLowerDownLeft", "mouthLowerDownRight",
    "mouthUpperUpLeft", "mouthUpperUpRight",
    "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft", "browOuterUpRight",
    "cheekPuff", "cheekSquintLeft", "cheekSquintRight",
    "noseSneerLeft", "noseSneerRight",
    "tongueOut",
)  # fmt: skip
"""The 52 ARKit blendshape names in ARKit order."""

ARKIT_INDEX: dict[str, int] = {name: i for i, name in enumerate(ARKIT_NAMES)}

EMOTALK_NAMES: tuple[str, ...] = tuple(sorted(ARKIT_NAMES))
"""The 52 names in EmoTalk's (alphabetical) order."""

MEDIAPIPE_NAMES: tuple[str, ...] = ("_neutral",) + tuple(n for n in EMOTALK_NAMES if n != "tongueOut")
"""MediaPipe FaceLandmarker's 52 categories: ``_neutral`` first, then 51 ARKit names, no ``tongueOut``."""

HEAD_POSE_NAMES: tuple[str, ...] = ("head_pitch", "head_yaw", "head_roll")
"""Head pose columns, radians: pitch (+ = nod down), yaw (+ = turn to the subject's left), roll."""

BLENDSHAPE_GROUPS: dict[str, tuple[str, ...]] = {
    "mouth": tuple(n for n in ARKIT_NAMES if n.startswith(("mouth", "jaw"))),
    "eyelids": ("eyeBlinkLeft", "eyeBlinkRight", "eyeSquintLeft", "eyeSquintRight",
                "eyeWideLeft", "eyeWideRight"),
    "gaze": tuple(n for n in ARKIT_NAMES if n.startswith("eyeLook")),
    "brows": tuple(n for n in ARKIT_NAMES if n.startswith("brow")),
    "cheeks_nose": ("cheekPuff", "cheekSquintLeft", "cheekSquintRight", "noseSneerLeft",
                    "noseSneerRight"),
    "tongue": ("tongueOut",),
}  # fmt: skip
"""Channel groups that share a smoothing width (see :mod:`singingbot.smoothing`)."""


def reorder(values: np.ndarray, names: Sequence[str], *, fill: float = 0.0) -> np.ndarray:
    """Reorder blendshape columns given under ``names`` into ARKit order, by name.

    Parameters
    ----------
    values : np.ndarray, shape (..., len(names))
        Blendshape weights in the order of ``names``.
    names : sequence of str
        Column names. Names outside ARKit (e.g. MediaPipe's ``_neutral``) are dropped.
    fill : float
        Value for ARKit channels missing from ``names`` (e.g. ``tongueOut`` from MediaPipe).

    Returns
    -------
    np.ndarray, shape (..., 52)
    """
    values = np.asarray(values, dtype=np.float64)
    if values.shape[-1] != len(names):
        raise ValueError(f"values have {values.shape[-1]} columns but {len(names)} names were given")
    out = np.full(values.shape[:-1] + (len(ARKIT_NAMES),), fill, dtype=np.float64)
    for src, name in enumerate(names):
        dst = ARKIT_INDEX.get(name)
        if dst is not None:
            out[..., dst] = values[..., src]
    return out


def from_mediapipe(values: np.ndarray) -> np.ndarray:
    """MediaPipe's 52 scores (``_neutral`` first) -> ARKit order; ``tongueOut`` is set to 0."""
    return reorder(values, MEDIAPIPE_NAMES)


def from_emotalk(values: np.ndarray) -> np.ndarray:
    """EmoTalk's 52 alphabetical weights -> ARKit order."""
    return reorder(values, EMOTALK_NAMES)


def to_emotalk(values: np.ndarray) -> np.ndarray:
    """ARKit-ordered weights -> EmoTalk's alphabetical order."""
    values = np.asarray(values, dtype=np.float64)
    return values[..., [ARKIT_INDEX[n] for n in EMOTALK_NAMES]]


EXPRESSION_STYLES: tuple[str, ...] = ("neutral", "happy", "sad", "tender", "powerful")
"""The audio-only driver's expression styles (``drive --emotion``), one list for the CLI, the driver and table1."""
