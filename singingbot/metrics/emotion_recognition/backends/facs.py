"""Offline default: MediaPipe's blendshapes -> FACS action units -> EMFACS combinations -> VA; no model file

No pixels and no learned weights: it reads the ARKit weights MediaPipe already produced for each frame
(the pass every metric shares), so it costs microseconds per frame. It scores a whole clip at once
(:meth:`FacsEmotion.predict_clip`), because steps 2-4 look at more than one frame:

1. **Action units** (:func:`~singingbot.metrics.action_units.arkit_to_aus`), only those MediaPipe reads
   (:data:`READ_GAIN` > 0, measured on the ICT avatar: docs/avatar3d.md, "Perception ground truth"); an AU
   it cannot read is missing evidence, not absent evidence. Articulation AUs (:data:`ARTICULATION`:
   pucker, funnel, jaw drop) carry the song and never count for or against an emotion.
2. **Expressions last**: each AU is averaged over :data:`EXPRESSION_SECONDS` s centred on the frame (Ekman
   2003, *Emotions Revealed*: macro-expressions last 0.5-4 s), so sub-second twitches average out while a
   held expression keeps its pattern. Lid closure (AU 43) counts only as far as it is sustained over
   :data:`DROOP_SECONDS` s (its minimum there): a blink (AU 45) is brief and is not drowsiness.
3. **This face's resting face** (:func:`resting_face`): the configuration the face keeps returning to (among
   the :data:`REST_CANDIDATES` least active share of its frames, the one visited most often, visits apart by
   :data:`RETURN_SECONDS`; ties: the one most candidate frames are within :data:`REST_RADIUS` of), at most
   :data:`BASELINE_CAP`, is subtracted, plus a dead zone of :data:`DEAD_ZONE` (person-specific normalisation,
   as in Baltrusaitis, Mahmoud & Robinson 2015, "Cross-dataset learning and person-specific normalisation for
   automatic action unit detection", FG, who subtract the median over the person's video, assuming most frames
   neutral; a song or a test ladder need not be mostly neutral, but the face returns to its rest between
   expressions and phrases). Faces read as neutral by MediaPipe with some AUs at 0.1-0.25 (identity, lids,
   lashes). Returns, not least activation, pick the rest because of antagonists: raised brows lower a face's
   resting brow-lowerer reading and an opening mouth its chin-raise reading, so a held surprise can be the
   least active stretch of a clip. A constant offset on every frame (a droop, a face's build) cancels exactly.
   A face that never relaxes in the clip loses up to :data:`BASELINE_CAP` of its expression.
4. **Coherence with an EMFACS combination**: for each emotion, the AU combinations that predict it
   (:data:`~singingbot.metrics.emfacs.COMBINATIONS`: the prototype and EMFACS's alternatives, e.g. sadness
   1+4+15B+17 and 11+17), plus ``sleepy`` (AU 43 alone); each has an expected reading ``t`` (intensities times
   :data:`READ_GAIN`). For the frame's AU vector ``x``: *completeness* ``cos^2(x, t)`` of the category's best
   combination and *explained* share (the share of ``|x|^2`` on the AUs the prototype or its EMFACS variants
   move) pick the category (softmax of ``SHARPNESS * (completeness + explained)``); the amount of emotion is the
   share of the best combination's expected reading the frame shows, ``<x, t> / |t|^2`` (at most 1: a weakly
   read combination, such as sadness, counts as much as a strongly read one at the same share), times
   ``exp(-STRAY_PENALTY * (unexplained + unsteady))``: *unexplained* is the share of ``|x|^2`` outside
   the AUs of the category or compound pair (:data:`COMPOUNDS`, Du, Tao & Martinez 2014) that explains most,
   *unsteady* the share of the movement within :data:`STEADY_SECONDS` s that does not evolve smoothly (a
   straight line through time fits holds and ramps, not twitches). *Unexplained* is measured over the
   :data:`EXPLAINED_SECONDS` s around the frame (:func:`windowed_explained_share`: the largest share of the
   window's summed activation one category or compound pair explains), so a frame that happens to look
   like a prototype amid incoherent movement (random twitching: every AU moves, in no prototype's
   pattern) is not an emotion, while a brief expression on an otherwise quiet face (singing: the rest
   of the movement is articulation, which is not counted) keeps its weight. A face that moves a lot but
   in no prototype's pattern, or twitches, reads near neutral.
5. **Neutral as an outcome**: ``P(emotional) = m^2 / (m^2 + NEUTRAL_LEVEL^2)`` for amount ``m``; the
   (valence, arousal) point is ``sum_k p_k * VA_k`` with :data:`VA_COORDINATES` (neutral at the origin).

Not a trained emotion model, and its EDR is not comparable with the paper's (HSEmotion); docs/metrics.md
lists its limits.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np

from singingbot.metrics.action_units import AU_ALIASES, AU_INDEX, AU_NUMBERS, arkit_to_aus, au_column
from singingbot.metrics.emfacs import COMBINATIONS, EMOTIONS, PROTOTYPES, VARIANTS
from singingbot.metrics.emotion_recognition.recognizer import EmotionBackend, EmotionFrame
from singingbot.metrics.va_table import VA_COORDINATES as RM1977
from singingbot.vocabulary import ARKIT_INDEX

BACKEND_NAME = "facs-emfacs-blendshapes+RussellMehrabian1977-VA"
BACKEND_VERSION = 6
"""Bumped whenever a change alters the numbers (benchmarks/table1.py keys its run cache on it)."""

EXPRESSION_SECONDS = 0.5
"""AUs are averaged over this many seconds centred on the frame."""
DROOP_SECONDS = 0.3
"""Lid closure counts as far as it is held this long (its minimum over the window)."""
REST_CANDIDATES = 0.5
"""This face's resting face is looked for among this share of its frames, those with the least summed activation."""
REST_RADIUS = 0.05
"""Frames within this of a configuration on every AU (AU units) are at it (:func:`resting_face`)."""
RETURN_SECONDS = 0.5
"""A face back at a configuration after this long away has returned to it (the shortest macro-expression)."""
REST_SAMPLES = 300
"""At most this many candidate configurations are tried (evenly spaced in activation order)."""
BASELINE_CAP = 0.3
"""The resting level of an AU is at most this (a face that never relaxes keeps the rest of its expression)."""
DEAD_ZONE = 0.02
"""Subtracted after the resting face: reading noise (AU units). On rendered still faces MediaPipe's reading, averaged
over :data:`EXPRESSION_SECONDS`, varies by at most 0.004 (standard deviation) after its first half second; the
rest is margin for camera video (docs/metrics.md)."""
SHARPNESS = 20.0
"""How sharply completeness + explained share pick one category (softmax gain)."""
STRAY_PENALTY = 10.0
"""The amount of emotion is multiplied by exp(-STRAY_PENALTY * (unexplained + unsteady share))."""
EXPLAINED_SECONDS = 1.5
"""Window over which the matched category (or compound pair) must explain the face's activation."""
STEADY_SECONDS = 0.5
"""Window of the steadiness test (a straight line through time per AU)."""
STEADY_FLOOR = 0.1
"""Movement below this level (per frame, in AU units) cannot make a window unsteady (it is reading noise)."""
NEUTRAL_LEVEL = 0.3
"""The amount of emotion (the share of a combination's expected reading the face shows) at which P(emotional) = 0.5
(P = m^2 / (m^2 + NEUTRAL_LEVEL^2)): a trace (FACS intensity A, ~0.2) against the combinations' C-D (~0.7)."""

READ_GAIN: dict[int, float] = {
    1: 0.58, 2: 0.22, 4: 0.17, 5: 0.0, 6: 0.0, 7: 0.0, 9: 0.0, 10: 0.48, 12: 0.80, 14: 0.0, 15: 0.0,
    16: 0.0, 17: 0.75, 18: 0.96, 20: 0.22, 22: 0.29, 24: 0.0, 26: 0.78, 43: 0.56,
}  # fmt: skip
"""Slope of MediaPipe's reading per unit ARKit weight in single-channel sweeps on the ICT avatar (docs/avatar3d.md;
L/R halves averaged); 0 = "not carried" there (eyeWide, eyeSquint, cheekSquint, noseSneer, mouthFrown,
mouthLowerDown, mouthPress, mouthDimple)."""

APPEARANCE: dict[int, dict[int, float]] = {9: {10: 0.5}}
"""AUs whose appearance includes another AU's (FACS: the nose wrinkler also raises the upper lip)."""

ARTICULATION: frozenset[int] = frozenset({18, 22, 26})
SLEEPY: dict[int, float] = {43: 0.6}
CATEGORIES: tuple[str, ...] = (*EMOTIONS, "sleepy", "neutral")
VA_COORDINATES: dict[str, tuple[float, float]] = {
    **{k: RM1977[k] for k in EMOTIONS},
    "sleepy": (0.0, -0.6),
    "neutral": (0.0, 0.0),
}
"""Six emotions: Russell & Mehrabian 1977 (:mod:`~singingbot.metrics.va_table`); sleepy: the low-arousal pole of
the circumplex (Russell 1980 puts sleepy/tired there at near-zero valence), arousal -0.6 chosen here (not from a
rating table); neutral: the origin."""

STRAY_AUS: tuple[int, ...] = (14,)
"""AUs MediaPipe reads (in mixtures) that none of the six emotions uses (14, dimpler: contempt's): counted
against every category. The ARKit lateral mouth shifts of :data:`STRAY_SHAPES` likewise."""
STRAY_SHAPES: tuple[str, ...] = ("mouthLeft", "mouthRight")
EVIDENCE_AUS: tuple[int, ...] = tuple(
    au for au in AU_NUMBERS if (READ_GAIN[au] > 0 and au not in ARTICULATION) or au in STRAY_AUS
)
_COLS = np.array([AU_NUMBERS.index(au) for au in EVIDENCE_AUS])
_STRAY_COLS = np.array([ARKIT_INDEX[n] for n in STRAY_SHAPES])
_BLINK = EVIDENCE_AUS.index(43)
N_EVIDENCE = len(EVIDENCE_AUS) + len(STRAY_SHAPES)


def expected_reading(prototype: dict[int, float]) -> np.ndarray:
    """MediaPipe's expected reading of a prototype ``{AU: intensity}`` over :data:`EVIDENCE_AUS`."""
    t = np.zeros(N_EVIDENCE)
    for au, value in prototype.items():
        if AU_ALIASES.get(au, au) not in AU_INDEX:
            continue  # no ARKit shape (AU 11): nothing to read
        col = AU_NUMBERS[au_column(au)]
        for target, share in {col: 1.0, **APPEARANCE.get(col, {})}.items():
            if target in EVIDENCE_AUS and target not in STRAY_AUS:
                t[EVIDENCE_AUS.index(target)] += value * share * READ_GAIN[target]
    return t


def _support(emotion: str | None) -> np.ndarray:
    aus = set(PROTOTYPES[emotion]) | set(VARIANTS[emotion]) if emotion else set(SLEEPY)
    aus |= {t for au in list(aus) for t in APPEARANCE.get(au, {})}
    return np.array([float(au in aus and au not in STRAY_AUS) for au in EVIDENCE_AUS] + [0.0] * len(STRAY_SHAPES))


TEMPLATES = np.array([expected_reading(PROTOTYPES[e]) for e in EMOTIONS] + [expected_reading(SLEEPY)])
"""Shape (7, n_evidence): expected readings of the six emotions' prototypes and sleepy."""
_COMBINED = [(c, expected_reading(combo)) for c, e in enumerate(EMOTIONS) for combo in COMBINATIONS[e]]
_COMBINED += [(len(EMOTIONS), expected_reading(SLEEPY))]
_COMBINED = [(c, t) for c, t in _COMBINED if t.any()]
COMBINATION_TEMPLATES = np.array([t for _, t in _COMBINED])
"""Shape (n_combinations, n_evidence): expected readings of every EMFACS combination (:data:`COMBINATIONS`) and
sleepy; combinations MediaPipe cannot read at all are left out."""
COMBINATION_CATEGORY = np.array([c for c, _ in _COMBINED])
"""Index in :data:`CATEGORIES` of each row of :data:`COMBINATION_TEMPLATES`."""
SUPPORT = np.array([_support(e) for e in EMOTIONS] + [_support(None)])
"""Readable AUs each category's prototype or EMFACS variants move (a variant AU counts neither for nor against)."""
COMPOUNDS: tuple[tuple[str, str], ...] = (
    ("happy", "surprise"), ("happy", "disgust"), ("sad", "fear"), ("sad", "angry"), ("sad", "surprise"),
    ("sad", "disgust"), ("fear", "angry"), ("fear", "surprise"), ("fear", "disgust"), ("angry", "surprise"),
    ("angry", "disgust"), ("disgust", "surprise"),
)  # fmt: skip
"""Pairs of basic emotions that form compound facial expressions (Du, Tao & Martinez 2014, PNAS 111:E1454: happily
surprised / disgusted, sadly fearful / angry / surprised / disgusted, fearfully angry / surprised / disgusted,
angrily surprised / disgusted, disgustedly surprised, appalled, hatred, awed). Happy with sad, fear or anger is not
one: such a mixture is left unexplained."""
_CATEGORY_INDEX = {c: i for i, c in enumerate((*EMOTIONS, "sleepy"))}
_PAIR_SUPPORT = np.vstack(
    [SUPPORT] + [np.maximum(SUPPORT[_CATEGORY_INDEX[a]], SUPPORT[_CATEGORY_INDEX[b]]) for a, b in COMPOUNDS]
)
"""Every category alone and every compound pair: the AUs they move together."""
_NORMS = np.sqrt((COMBINATION_TEMPLATES**2).sum(axis=1))
_CATEGORY_ROWS = [np.flatnonzero(COMBINATION_CATEGORY == c) for c in range(len(TEMPLATES))]
"""Per category, its rows of :data:`COMBINATION_TEMPLATES`."""
_VA = np.array([VA_COORDINATES[c] for c in CATEGORIES])


def category_probabilities(x: np.ndarray, steadiness: float = 1.0, explained_share: float | None = None) -> np.ndarray:
    """Probabilities over :data:`CATEGORIES` for one frame's AU evidence ``x`` (n_evidence,), baseline removed.

    ``steadiness`` in [0, 1]: the share of the frame's movement that evolves smoothly (:func:`_steadiness`).
    ``explained_share`` in [0, 1]: the share of the activation around the frame that one category or compound
    pair explains (:func:`windowed_explained_share`); None: that share in this frame alone.
    """
    xx = float(x @ x)
    n_cat = len(TEMPLATES)
    if xx < 1e-12:
        return np.append(np.zeros(n_cat), 1.0)
    dot = COMBINATION_TEMPLATES @ x
    fit = dot**2 / (_NORMS**2 * xx)  # cos^2 against every combination
    shown = np.clip(dot / _NORMS**2, 0.0, 1.0)  # share of the combination's expected reading the face shows
    completeness, fraction = np.zeros(n_cat), np.zeros(n_cat)
    for c, rows in enumerate(_CATEGORY_ROWS):
        best = rows[np.argmax(fit[rows])]
        completeness[c], fraction[c] = fit[best], shown[best]
    explained = (SUPPORT @ (x**2)) / xx
    logit = SHARPNESS * (completeness + explained)
    which = np.exp(logit - logit.max())
    which /= which.sum()
    if explained_share is None:
        explained_share = float((_PAIR_SUPPORT @ (x**2)).max() / xx)
    unexplained = 1.0 - float(explained_share)
    unexplained += 1.0 - float(steadiness)
    amount = float(which @ fraction) * np.exp(-STRAY_PENALTY * unexplained)
    emotional = amount**2 / (amount**2 + NEUTRAL_LEVEL**2)
    return np.append(which * emotional, 1.0 - emotional)


def _window_bounds(times: np.ndarray, seconds: float) -> tuple[np.ndarray, np.ndarray]:
    """Per frame, the frames ``[lo, hi)`` within ``seconds`` centred on it (``times`` in seconds, increasing)."""
    lo = np.searchsorted(times, times - seconds / 2 - 1e-9, side="left")
    hi = np.searchsorted(times, times + seconds / 2 + 1e-9, side="right")
    return lo, hi


def _window(times: np.ndarray, values: np.ndarray, seconds: float, reduce: str) -> np.ndarray:
    """``values`` (T, n) summed (``"sum"``), averaged (``"mean"``) or minimised (``"min"``) over each frame's window."""
    lo, hi = _window_bounds(times, seconds)
    if reduce == "min":
        return np.array([values[a:b].min(axis=0) for a, b in zip(lo, hi, strict=True)])
    cum = np.vstack([np.zeros((1, values.shape[1])), np.cumsum(values, axis=0)])
    sums = cum[hi] - cum[lo]
    return sums if reduce == "sum" else sums / (hi - lo)[:, None]


def clip_evidence(weights: np.ndarray, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-frame AU evidence of one clip's face frames, and how steadily it evolves.

    Parameters
    ----------
    weights : np.ndarray, shape (T, 52)
        ARKit weights of the frames with a face, in time order.
    times : np.ndarray, shape (T,)
        Their times in seconds (increasing).

    Returns
    -------
    evidence : np.ndarray, shape (T, N_EVIDENCE)
        Averaged over :data:`EXPRESSION_SECONDS`, lids sustained, this face's baseline removed.
    steadiness : np.ndarray, shape (T,), in [0, 1]
        1 - the share of the window's movement (baseline removed) that a straight line through time does
        not follow: 1 for a held or ramping expression, low for twitching.
    """
    w = np.clip(np.nan_to_num(np.asarray(weights, dtype=np.float64)), 0.0, 1.0)
    aus = np.hstack([arkit_to_aus(w)[:, _COLS], w[:, _STRAY_COLS]])
    times = np.asarray(times, dtype=np.float64)
    smooth = _window(times, aus, EXPRESSION_SECONDS, "mean")
    smooth[:, _BLINK] = _window(times, aus[:, [_BLINK]], DROOP_SECONDS, "min")[:, 0]
    baseline = np.minimum(resting_face(smooth, times), BASELINE_CAP)
    evidence = np.clip(smooth - baseline - DEAD_ZONE, 0.0, None)
    moving = np.clip(aus - baseline - DEAD_ZONE, 0.0, None)
    moving[:, _BLINK] = 0.0  # blinks are brief by nature
    return evidence, _steadiness(times, moving)


def resting_face(smooth: np.ndarray, times: np.ndarray | None = None) -> np.ndarray:
    """This face's resting reading (n,) from its per-frame AU evidence ``smooth`` (T, n) at ``times`` (T,) seconds.

    The configuration the face keeps returning to: among the :data:`REST_CANDIDATES` share of frames whose summed
    reading (each AU above its clip minimum) is lowest, the one the face comes back to most often (visits to
    within :data:`REST_RADIUS` on every AU, apart by at least :data:`RETURN_SECONDS`; ties: the one with the most
    candidate frames within reach); the per-AU median of the frames within reach of it. Counting returns rather
    than frames keeps one long held expression from being taken for the rest, and choosing by returns rather than
    by least activation alone keeps an antagonist's fall (raised brows lower a face's resting brow-lowerer
    reading) from making a held expression look like rest.
    """
    smooth = np.asarray(smooth, dtype=np.float64)
    n_frames = len(smooth)
    times = np.arange(n_frames, dtype=np.float64) if times is None else np.asarray(times, dtype=np.float64)
    activation = (smooth - smooth.min(axis=0)).sum(axis=1)
    order = np.argsort(activation, kind="stable")[: max(1, int(np.ceil(REST_CANDIDATES * n_frames)))]
    picks = order[np.unique(np.linspace(0, len(order) - 1, min(len(order), REST_SAMPLES)).astype(int))]
    returns, dense = np.zeros(len(picks), dtype=int), np.zeros(len(picks), dtype=int)
    candidate = np.zeros(n_frames, dtype=bool)
    candidate[order] = True
    for start in range(0, len(picks), 16):  # 16 configurations at a time: memory stays a few bytes a frame
        near = _within_reach(smooth, smooth[picks[start : start + 16]])
        for j, row in enumerate(near, start):
            returns[j] = 1 + int(np.sum(np.diff(times[row]) >= RETURN_SECONDS))
            dense[j] = int(np.count_nonzero(row & candidate))  # candidate frames within reach
    best = np.lexsort((-dense, -returns))[0]
    near = _within_reach(smooth, smooth[picks[[best]]])[0]
    return np.median(smooth[near], axis=0)


def _within_reach(smooth: np.ndarray, configurations: np.ndarray) -> np.ndarray:
    """(k, T) bool: frames of ``smooth`` (T, n) within :data:`REST_RADIUS` of each of ``configurations`` (k, n)."""
    near = np.ones((len(configurations), len(smooth)), dtype=bool)
    for k in range(smooth.shape[1]):
        near &= np.abs(configurations[:, k, None] - smooth[None, :, k]) <= REST_RADIUS
    return near


def windowed_explained_share(times: np.ndarray, evidence: np.ndarray) -> np.ndarray:
    """Per frame, the largest share of the activation within :data:`EXPLAINED_SECONDS` s centred on it that one
    category or compound pair explains.

    Parameters
    ----------
    times : np.ndarray, shape (T,)
        Seconds, increasing.
    evidence : np.ndarray, shape (T, N_EVIDENCE)
        :func:`clip_evidence`'s AU evidence (resting face removed).

    Returns
    -------
    np.ndarray, shape (T,), in [0, 1]
        ``max_c sum_window(support_c . x^2) / sum_window(|x|^2)``; 1 where the window has no activation.
    """
    x2 = evidence**2
    e = _window(times, x2 @ _PAIR_SUPPORT.T, EXPLAINED_SECONDS, "sum")
    t = _window(times, x2.sum(axis=1, keepdims=True), EXPLAINED_SECONDS, "sum")[:, 0]
    return np.where(t > 1e-12, e.max(axis=1) / np.maximum(t, 1e-12), 1.0)


def _steadiness(times: np.ndarray, x: np.ndarray) -> np.ndarray:
    lo, hi = _window_bounds(times, STEADY_SECONDS)
    out = np.ones(len(times))
    for i, (a, b) in enumerate(zip(lo, hi, strict=True)):
        if b - a < 3:
            continue
        seg = x[a:b]
        energy = max(float((seg**2).sum()), (b - a) * STEADY_FLOOR**2)
        t = times[a:b] - times[a:b].mean()
        slope = (t[:, None] * seg).sum(axis=0) / max(float(t @ t), 1e-12)
        residual = float(((seg - seg.mean(axis=0) - t[:, None] * slope) ** 2).sum())
        out[i] = 1.0 - min(1.0, residual / energy)
    return out


class FacsEmotion:
    """EMFACS prototypes matched on MediaPipe's blendshapes, a clip at a time (see module docstring)."""

    name = BACKEND_NAME
    paper_comparable = False
    reads_blendshapes = True

    def predict_clip(self, weights: np.ndarray, times: np.ndarray) -> list[EmotionFrame]:
        """One :class:`EmotionFrame` per face frame of a clip (``weights`` (T, 52), ``times`` (T,) seconds)."""
        return list(self.iter_clip(weights, times))

    def iter_clip(self, weights: np.ndarray, times: np.ndarray) -> Iterator[EmotionFrame]:
        """:meth:`predict_clip` one frame at a time (an EmotionFrame with its probabilities is ~1 kB: a long clip's
        list of them would be most of eval's memory)."""
        weights = np.asarray(weights, dtype=np.float64).reshape(-1, 52)
        if len(weights) == 0:
            return
        evidence, steady = clip_evidence(weights, times)
        share = windowed_explained_share(np.asarray(times, dtype=np.float64), evidence)
        for x, k, e in zip(evidence, steady, share, strict=True):
            p = category_probabilities(x, k, float(e))
            v, a = p @ _VA
            probs = dict(zip(CATEGORIES, p.tolist(), strict=True))
            yield EmotionFrame(float(v), float(a), CATEGORIES[int(np.argmax(p))], probs)

    def predict(self, rgb: np.ndarray, landmarks: np.ndarray) -> EmotionFrame:
        """Not available: this backend reads a clip's blendshapes (:meth:`predict_clip`)."""
        raise TypeError(f"{self.name} reads MediaPipe's blendshapes of a whole clip: call predict_clip(weights, times)")


def _open_facs(model: Path | None) -> FacsEmotion:
    return FacsEmotion()


PLUGIN = EmotionBackend(_open_facs)
