"""Expression styles (``drive --style``): a constant expression bias plus gains on the driver's mouth and brow curves.

This plays the role of the paper's text prompt and reference portrait for the audio-only driver.
Each style's bias is the EMFACS prototype of its emotion at its tabulated intensity (Friesen & Ekman 1983, as
tabulated by Lucey et al. 2010, CK+, Table 1; the same numbers as :mod:`singingbot.metrics.emfacs`), written as
ARKit weights (the action-unit shapes of :mod:`singingbot.metrics.action_units`), so the face shows the emotion,
not a hint of it. AUs that would fight the singing mouth (AU 23/24 lip press, AU 26 jaw) are left to the mouth;
tender, not an EMFACS emotion, is half of happy with the inner brows a little raised. The bias is held over
phrases (:func:`expression_presence`) and scales the jaw and brow motion:

=========  ===================================================  ========  =========
style      bias (ARKit weights; FACS action units)              jaw gain  brow gain
=========  ===================================================  ========  =========
neutral    none                                                 1.0       1.0
happy      smile 0.8, cheekSquint 0.8 (happiness: AU 6 + 12)    1.0       1.1
sad        browInnerUp 0.8, browDown 0.6, frown 0.8 (sadness:   0.8       0.7
           AU 1 + 4 + 15)
tender     smile 0.4, cheekSquint 0.4, browInnerUp 0.15         0.7       0.8
powerful   browDown 0.9, eyeWide 0.6, eyeSquint 0.7 (anger:     1.25      1.2
           AU 4 + 5 + 7; its AU 23 is left to the mouth)
=========  ===================================================  ========  =========
"""

from dataclasses import dataclass, field

import numpy as np

from singingbot.errors import ConfigError
from singingbot.sources.audio_driver.visemes import follow
from singingbot.vocabulary import ARKIT_INDEX


@dataclass(frozen=True)
class ExpressionStyle:
    bias: dict[str, float] = field(default_factory=dict)
    jaw_gain: float = 1.0
    brow_gain: float = 1.0


def _pair(prefix: str, value: float) -> dict[str, float]:
    return {f"{prefix}Left": value, f"{prefix}Right": value}


STYLES: dict[str, ExpressionStyle] = {  # keys: singingbot.vocabulary.EXPRESSION_STYLES, in that order
    "neutral": ExpressionStyle(),
    "happy": ExpressionStyle({**_pair("mouthSmile", 0.8), **_pair("cheekSquint", 0.8)}, 1.0, 1.1),
    "sad": ExpressionStyle({"browInnerUp": 0.8, **_pair("browDown", 0.6), **_pair("mouthFrown", 0.8)}, 0.8, 0.7),
    "tender": ExpressionStyle({**_pair("mouthSmile", 0.4), **_pair("cheekSquint", 0.4), "browInnerUp": 0.15}, 0.7, 0.8),
    "powerful": ExpressionStyle(
        {**_pair("browDown", 0.9), **_pair("eyeWide", 0.6), **_pair("eyeSquint", 0.7)}, 1.25, 1.2
    ),
}
PRESENCE_ATTACK_S, PRESENCE_RELEASE_S = 0.3, 1.0
"""The expression comes on over 0.3 s of singing and fades over 1 s of silence (see :func:`expression_presence`)."""


def expression_presence(activity: np.ndarray, frame_rate: float) -> np.ndarray:
    """How present the expression is, in [0, 1] per frame, from the singing activity sampled at ``frame_rate`` Hz.

    An asymmetric one-pole follower (attack :data:`PRESENCE_ATTACK_S`, release :data:`PRESENCE_RELEASE_S`): an
    emotional expression is held over the phrase, as macro-expressions last 0.5-4 s (Ekman 2003, *Emotions
    Revealed*), instead of pulsing with every syllable.
    """
    target = np.clip(np.asarray(activity, dtype=np.float64), 0.0, 1.0)
    return follow(target, attack_s=PRESENCE_ATTACK_S, release_s=PRESENCE_RELEASE_S, frame_rate=frame_rate)


def get_style(name: str) -> ExpressionStyle:
    """The style called ``name``; ConfigError naming the choices otherwise."""
    try:
        return STYLES[name]
    except KeyError:
        raise ConfigError(f"style {name!r} is not known; choose one of {', '.join(STYLES)}") from None


def bias_weights(style: ExpressionStyle, presence: np.ndarray) -> np.ndarray:
    """The style's expression bias per frame (T, 52): ``bias * (0.4 + 0.6 * presence)``."""
    out = np.zeros((len(presence), len(ARKIT_INDEX)))
    scale = 0.4 + 0.6 * np.clip(presence, 0.0, 1.0)
    for name, value in style.bias.items():
        out[:, ARKIT_INDEX[name]] = value * scale
    return out


def bias_matrix() -> np.ndarray:
    """(S, 52) each style's bias vector, rows in :data:`STYLES` order."""
    out = np.zeros((len(STYLES), len(ARKIT_INDEX)))
    for k, style in enumerate(STYLES.values()):
        for name, value in style.bias.items():
            out[k, ARKIT_INDEX[name]] = value
    return out


def mixed_bias(weights: np.ndarray, presence: np.ndarray) -> np.ndarray:
    """Expression bias per frame (T, 52) of a style mix ``weights`` (T, S), scaled like :func:`bias_weights`."""
    scale = 0.4 + 0.6 * np.clip(presence, 0.0, 1.0)
    return (weights @ bias_matrix()) * scale[:, None]


def mixed_gains(weights: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Jaw and brow gains per frame (T,) of a style mix ``weights`` (T, S)."""
    jaw = np.array([s.jaw_gain for s in STYLES.values()])
    brow = np.array([s.brow_gain for s in STYLES.values()])
    return weights @ jaw, weights @ brow
