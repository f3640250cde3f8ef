"""Mouth from audio: jaw opening from voicing and loudness, lip shape from vowel quality, lip closures.

All functions work on the 100 Hz feature frames of :mod:`.features`.

- **Activity** (how much the singer is singing, [0, 1]): the level relative to the song's own loud
  level (95th percentile of voiced frames) over a 36 dB range, gated by periodicity. Levels are relative
  to the song, so a quiet recording drives the face as much as a loud one; accompaniment bleed that is
  much quieter than the voice stays below the range.
- **Vowel posteriors**: a soft nearest-prototype classifier on (log F1, log F2) over the five vowels
  :data:`VOWELS`; prototypes are textbook adult averages, checked against our own Festival-synthesized
  sung vowels (tests/test_sources_driver.py). Unvoiced frames and frames without formants get the
  previous voiced posterior (lip shape holds through consonants).
- **Jaw**: ``activity * openness`` through a centred follower (:func:`centred_follow`: an asymmetric
  one-pole follower, attack 25 ms / release 70 ms, averaged with its time-reversed twin, so the jaw closes
  more slowly than it opens but every ramp is centred on the sound's edge instead of trailing it), then a
  30 ms moving average (no sub-syllable bumps). A causal follower puts the jaw's peak at the end of a short
  vowel (or in the consonant after it); the articulators move ahead of the sound as much as after it (the
  jaw starts to open during the preceding consonant and to close before the vowel ends: Ohman 1966,
  "Coarticulation in VCV utterances", JASA 39:151; Fowler 1980, "Coarticulation and theories of extrinsic
  timing", J. Phonetics 8:113), so the peak belongs in the vowel's middle. The song is analysed offline, so
  the future is known.
  ``openness`` averages the vowel class's jaw scale (:data:`JAW_SCALE`) and F1 (F1 rises as the jaw
  opens: 250 Hz -> 0.2, 800 Hz -> 1), so sonorant consonants (low F1) open the jaw less than vowels; it is
  cut by up to 90 % on fricative-like frames (power above 4 kHz: s, z, sh, f keep the teeth together).
  Between sung parts (activity >= 0.5 within 200 ms on both sides) the jaw keeps at least 25 % of its local
  maximum (smoothed over 100 ms): only lip closures shut it; t, d, k, s leave the teeth a little apart.
- **Lip closures**: candidates of :mod:`.closure_detector` (level or oral-contrast dips) that its discriminant
  scores above :data:`SCORE_THRESHOLD` (0, the discriminant's own decision boundary: most missed bilabials had a
  candidate scored between 0 and 0.25) shut the lips over the closure's span with 30 ms Gaussian edges (a
  bilabial's formant transitions last 20-40 ms: Stevens 1998, *Acoustic Phonetics*, ch. 7; wider edges shut the
  lips in the middle of a short neighbouring vowel); the jaw is pulled shut with them (the robot's lips close
  only by the jaw: no actuator seals the lips over an open jaw). A closure also shuts the
  follower's forward memory, so after a closure the jaw reopens only with new sound (not to its level before
  the closure, which made a spurious jaw peak after a phrase-final m).
"""

import numpy as np
from scipy.ndimage import maximum_filter1d, uniform_filter1d

from singingbot.sources.audio_driver.closure_detector import (
    bilabial_scores,
    candidate_dips,
    closure_curves,
    closure_spans,
    descriptors,
    lower_side_peak,
)
from singingbot.sources.audio_driver.features import FRAME_RATE, Features

VOWELS: tuple[str, ...] = ("a", "e", "i", "o", "u")
VOWEL_FORMANTS: dict[str, tuple[float, float]] = {
    "a": (750.0, 1200.0),
    "e": (500.0, 1800.0),
    "i": (320.0, 2250.0),
    "o": (520.0, 900.0),
    "u": (350.0, 1050.0),
}
"""Prototype (F1, F2) in Hz per vowel class."""
_LOG_SIGMA = np.array([0.22, 0.22])

JAW_SCALE: dict[str, float] = {"a": 1.0, "e": 0.6, "i": 0.35, "o": 0.7, "u": 0.35}
"""jawOpen at full activity per vowel."""

LIP_SHAPES: dict[str, dict[str, float]] = {
    "a": {"mouthLowerDownLeft": 0.35, "mouthLowerDownRight": 0.35, "mouthFunnel": 0.05},
    "e": {"mouthStretchLeft": 0.3, "mouthStretchRight": 0.3, "mouthSmileLeft": 0.2, "mouthSmileRight": 0.2,
          "mouthUpperUpLeft": 0.1, "mouthUpperUpRight": 0.1},
    "i": {"mouthStretchLeft": 0.5, "mouthStretchRight": 0.5, "mouthSmileLeft": 0.4, "mouthSmileRight": 0.4},
    "o": {"mouthFunnel": 0.6, "mouthPucker": 0.3},
    "u": {"mouthPucker": 0.8, "mouthFunnel": 0.35},
}  # fmt: skip
"""Lip blendshapes at full activity per vowel (channels not listed are 0)."""

CLOSURE_SHAPE: dict[str, float] = {
    "mouthClose": 0.25,
    "mouthPressLeft": 0.5,
    "mouthPressRight": 0.5,
    "mouthRollLower": 0.3,
    "mouthRollUpper": 0.2,
}
"""Lip blendshapes at a full closure; the jaw is also pulled shut by the same amount."""

LEVEL_RANGE_DB = 36.0
ATTACK_S, RELEASE_S = 0.025, 0.070
CLOSURE_DIP_DB = 8.0
CLOSURE_WIDTH_S = 0.03
FRICATIVE_JAW_CUT = 0.9
JAW_FLOOR = 0.25
JAW_SMOOTH_FRAMES = 3
SCORE_THRESHOLD = 0.0


def reference_level(feat: Features) -> float:
    """The song's loud level (dB): 95th percentile over voiced frames, else over all frames."""
    voiced = feat.voiced
    pool = feat.level_db[voiced] if voiced.sum() >= 10 else feat.level_db
    return float(np.percentile(pool, 95)) if len(pool) else -120.0


def activity(feat: Features, ref_db: float) -> np.ndarray:
    """Singing activity in [0, 1] per frame (see module docstring)."""
    loud = np.clip((feat.level_db - (ref_db - LEVEL_RANGE_DB)) / LEVEL_RANGE_DB, 0.0, 1.0)
    gate = np.clip((feat.periodicity - 0.3) / 0.3, 0.0, 1.0)
    # unvoiced but loud frames (fricatives, breathy onsets) open the mouth a little
    return np.maximum(loud * gate, 0.1 * loud * (1 - gate))


def vowel_posteriors(feat: Features) -> np.ndarray:
    """Soft vowel class per frame, shape (T, 5) in :data:`VOWELS` order, rows sum to 1."""
    protos = np.log(np.array([VOWEL_FORMANTS[v] for v in VOWELS]))
    obs = np.log(np.stack([feat.f1, feat.f2], axis=1))
    d2 = (((obs[:, None, :] - protos[None, :, :]) / _LOG_SIGMA) ** 2).sum(axis=2)
    ok = np.isfinite(d2).all(axis=1)
    post = np.full((feat.n_frames, len(VOWELS)), 1.0 / len(VOWELS))
    if ok.any():
        z = -0.5 * d2[ok]
        z -= z.max(axis=1, keepdims=True)
        e = np.exp(z)
        post[ok] = e / e.sum(axis=1, keepdims=True)
    # hold the last voiced posterior through gaps; smooth over 50 ms so single-frame errors vanish
    idx = np.where(ok, np.arange(feat.n_frames), -1)
    np.maximum.accumulate(idx, out=idx)
    held = np.where((idx >= 0)[:, None], post[np.maximum(idx, 0)], post)
    return uniform_filter1d(held, size=5, axis=0, mode="nearest")


def follow(
    target: np.ndarray, *, attack_s: float = ATTACK_S, release_s: float = RELEASE_S, frame_rate: float = FRAME_RATE
) -> np.ndarray:
    """Asymmetric one-pole envelope follower of ``target`` sampled at ``frame_rate`` Hz (rise with attack, fall
    with release, both in seconds)."""
    a_up = 1 - np.exp(-1 / (attack_s * frame_rate))
    a_dn = 1 - np.exp(-1 / (release_s * frame_rate))
    out = np.empty_like(target)
    y = 0.0
    for i, x in enumerate(target.tolist()):
        y += (a_up if x > y else a_dn) * (x - y)
        out[i] = y
    return out


def centred_follow(
    target: np.ndarray,
    *,
    forward_target: np.ndarray | None = None,
    attack_s: float = ATTACK_S,
    release_s: float = RELEASE_S,
    frame_rate: float = FRAME_RATE,
) -> np.ndarray:
    """:func:`follow` without its lag: the mean of the forward follower and the time-reversed follower with attack
    and release swapped. On a long step the output crosses half height at the step's edges (a causal follower
    crosses it 17 ms after a rise, 49 ms after a fall); a short pulse peaks at its middle.

    Parameters
    ----------
    target : (T,) curve sampled at ``frame_rate`` Hz
    forward_target : (T,), optional
        What the forward half follows instead of ``target`` (the jaw's: with the lip closures shut in).
    """
    ahead = target if forward_target is None else forward_target
    fwd = follow(ahead, attack_s=attack_s, release_s=release_s, frame_rate=frame_rate)
    bwd = follow(target[::-1], attack_s=release_s, release_s=attack_s, frame_rate=frame_rate)[::-1]
    return 0.5 * (fwd + bwd)


def closures(feat: Features, act: np.ndarray) -> np.ndarray:
    """Closure strength per frame in [0, 1]: held over each closure the discriminant of :mod:`.closure_detector`
    calls bilabial (its span, :func:`.closure_detector.closure_spans`), with Gaussian edges of
    :data:`CLOSURE_WIDTH_S` full width at half maximum; the strength rises with its score and the singing around
    it."""
    n = feat.n_frames
    out = np.zeros(n)
    if n < 3:
        return out
    curves = closure_curves(feat)
    idx, _, peak, around = candidate_dips(feat, act, curves=curves)
    if len(idx) == 0:
        return out
    score = bilabial_scores(descriptors(feat, idx, peak, curves=curves))
    keep = score > SCORE_THRESHOLD
    strength = np.clip(0.6 + 0.4 * (score - SCORE_THRESHOLD), 0.0, 1.0) * np.clip(around / 0.4, 0.0, 1.0)
    first, last = closure_spans(feat, idx[keep], curves=curves)
    width = CLOSURE_WIDTH_S * FRAME_RATE / 2.355  # Gaussian sigma from the FWHM
    reach = int(np.ceil(3 * width))
    frames = np.arange(n)
    for a, b, s in zip(first, last, strength[keep], strict=True):
        lo, hi = max(0, a - reach), min(n, b + reach + 1)
        gap = np.maximum(np.maximum(a - frames[lo:hi], frames[lo:hi] - b), 0)
        out[lo:hi] = np.maximum(out[lo:hi], s * np.exp(-0.5 * (gap / width) ** 2))
    return out


def openness_from_f1(f1: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    """Jaw openness in [0, 1] from F1 (F1 rises as the jaw opens): 250 Hz -> 0.2, 800 Hz -> 1.

    Frames without F1 use ``fallback``.
    """
    return np.where(np.isfinite(f1), np.clip(0.2 + 0.8 * (np.nan_to_num(f1) - 250.0) / 550.0, 0.2, 1.0), fallback)


def fricative_share(hf_ratio: np.ndarray) -> np.ndarray:
    """How much a frame sounds like a fricative (s, z, sh, f ...), in [0, 1], from its share of power above 4 kHz:
    0 below 0.08, 1 from 0.3 (vowels stay under a few per cent). The jaw is nearly shut on fricatives."""
    return np.clip((np.nan_to_num(hf_ratio) - 0.08) / 0.22, 0.0, 1.0)


def mouth_curves(
    act: np.ndarray,
    post: np.ndarray,
    closure: np.ndarray,
    *,
    jaw_gain: float = 1.0,
    f1: np.ndarray | None = None,
    hf_ratio: np.ndarray | None = None,
) -> dict[str, np.ndarray]:
    """Mouth blendshape curves (name -> (T,) in [0, 1]) from activity, vowel posteriors and closures."""
    out: dict[str, np.ndarray] = {}
    jaw_scale = post @ np.array([JAW_SCALE[v] for v in VOWELS])
    if f1 is not None:
        jaw_scale = 0.5 * jaw_scale + 0.5 * openness_from_f1(f1, jaw_scale)
    if hf_ratio is not None:
        jaw_scale = jaw_scale * (1 - FRICATIVE_JAW_CUT * fricative_share(hf_ratio))
    target = np.clip(act * jaw_scale * jaw_gain, 0.0, 1.0)
    shut = 1 - 0.9 * closure  # what the lip closures leave of the jaw
    jaw = centred_follow(target, forward_target=target * shut)
    # inside a phrase the jaw shuts only for lip closures: t, d, k, s keep the teeth a little apart
    half = int(0.2 * FRAME_RATE)
    between = lower_side_peak(act)
    floor = (
        JAW_FLOOR * maximum_filter1d(jaw, size=2 * half + 1, mode="nearest") * np.clip((between - 0.2) / 0.3, 0.0, 1.0)
    )
    floor = uniform_filter1d(floor, size=int(0.1 * FRAME_RATE), mode="nearest")  # no corners: they would be peaks
    jaw = np.maximum(jaw, floor) * shut
    out["jawOpen"] = uniform_filter1d(jaw, size=JAW_SMOOTH_FRAMES, mode="nearest")
    shape_amount = follow(np.sqrt(np.clip(act, 0.0, 1.0)), attack_s=0.04, release_s=0.15)
    for k, vowel in enumerate(VOWELS):
        for name, value in LIP_SHAPES[vowel].items():
            out[name] = out.get(name, 0.0) + value * post[:, k] * shape_amount
    for name, value in CLOSURE_SHAPE.items():
        out[name] = np.maximum(out.get(name, 0.0), value * closure)
    for name in ("mouthFunnel", "mouthPucker", "mouthLowerDownLeft", "mouthLowerDownRight"):
        out[name] = out[name] * (1 - 0.8 * closure)
    return {k: np.clip(v, 0.0, 1.0) for k, v in out.items()}
