"""The song's emotional arc: phrases -> vocal cues -> valence-arousal -> a continuous mix of expression styles.

**Phrases** (:func:`phrases`): runs of singing separated by pauses of >= 0.25 s (activity < 0.05); phrases
under 0.4 s join their neighbour; phrases over 6 s are split at their quietest point within the middle half
(a breath or a loudness valley; a pitch reset usually falls there too).

**Cues** per phrase (:func:`phrase_cues`), each a dimensionless score around 0 (about +-1 over the range met
in singing), absolute where the cue is absolute (soft singing stays soft even on a quiet recording):

=============  ===========================================================  =====================================
cue            measure                                                      basis
=============  ===========================================================  =====================================
loudness       median level of the phrase's voiced frames, dBFS; (L + 20) / 8  J&L 2003: high sound level -> anger,
                                                                            happiness (arousal); low -> sadness,
                                                                            tenderness
rise           level of the phrase's last third minus its first third, / 6 dB  G&L 2010: crescendo -> tension,
                                                                            activity; E 2013: dynamics -> arousal
pitch height   median f0 in semitones re 220 Hz, / 6; plus the phrase's     J&L 2003: high F0 -> happiness, anger;
               offset from the song median, / 4                             low -> sadness; G&L 2010: high
                                                                            register -> happy, low -> sad;
                                                                            E 2013: register -> valence
pitch range    10-90 % spread of the phrase's f0 in semitones, (R - 5) / 3  J&L 2003: large F0 variability ->
                                                                            happiness, small -> sadness
tempo          syllable nuclei (activity peaks) per second of singing,      J&L 2003, G&L 2010: fast -> happiness,
               (rate - 2) / 1                                               anger; slow -> sadness, tenderness;
                                                                            E 2013: tempo -> arousal
vibrato        median 4-8 Hz pitch-modulation extent around the note pitch       J&L 2003: vibrato extent larger in
               (a 350 ms median removed first), (cents - 30) / 30          anger/fear, smaller in tenderness
brightness     power 1-8 kHz over 0.1-1 kHz of voiced frames, dB, (B + 12) / 6  J&L 2003: bright timbre (more
                                                                            high-frequency energy) -> anger,
                                                                            happiness; dull -> sadness, tenderness
mode           the sung notes' pitch classes (duration-weighted) correlated  G&L 2010, E 2013: major -> happy,
               with the Krumhansl-Kessler major and minor key profiles      minor -> sad (mode is the strongest
               (Krumhansl 1990): best major r minus best minor r, x 4; the  valence cue in E 2013); intervals
               song's value averaged with the phrase's                      decide it: a melody with m3/m6 over
                                                                            the tonic reads minor
=============  ===========================================================  =====================================

References: P. N. Juslin & P. Laukka (2003), "Communication of emotions in vocal expression and music
performance: different channels, same code?", *Psychological Bulletin* 129(5):770-814 (J&L 2003);
A. Gabrielsson & E. Lindström (2010), "The role of structure in the musical expression of emotions",
*Handbook of Music and Emotion*, Oxford UP, 367-400 (G&L 2010); T. Eerola, A. Friberg & R. Bresin (2013),
"Emotional expression in music: contribution, linearity, and additivity of primary musical cues",
*Frontiers in Psychology* 4:487 (E 2013); C. L. Krumhansl (1990), *Cognitive Foundations of Musical Pitch*,
Oxford UP (key profiles; the Krumhansl-Schmuckler key-finding algorithm). E 2013's cue effects are largely
linear and additive,
which is why the model below is a weighted sum.

**Valence-arousal** (:func:`valence_arousal`): ``tanh`` of a weighted sum of the cues (weights in
:data:`AROUSAL_WEIGHTS`, :data:`VALENCE_WEIGHTS`, chosen by the references' direction and relative strength, not
fitted); loud-and-bright beyond the happy range pulls valence down (anger shares those cues, J&L 2003).

**Style mix** (:func:`style_weights`): each expression style has a point in the valence-arousal plane
(:data:`STYLE_VA`; happy and sad from Russell & Mehrabian 1977 as in :mod:`singingbot.metrics.va_table`,
tender and powerful placed by us in the calm-positive and the high-arousal, slightly negative quadrants).
The plane is read as a circumplex (J. A. Russell 1980, "A circumplex model of affect", *J. Personality and
Social Psychology* 39:1161; R. Reisenzein 1994, "Pleasure-arousal theory and the intensity of emotions", same
journal 67:525): the direction of a frame's point picks the emotional styles (a Gaussian kernel, sigma 0.45,
over the distances to their points, normalized), its distance from the origin sets how strong the expression
is (full from :data:`FULL_RADIUS` = 0.5 on); the neutral style takes the rest. A song the cues call clearly
sad thus shows the sad face at full strength instead of half sad, half neutral.
``--style`` biases the arc: its point, x 0.8, is added before the mix (``neutral`` adds nothing).
Phrase values are held over the phrase and cross-faded over 0.8 s, so the face changes between phrases,
not inside a syllable.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import uniform_filter1d

from singingbot.dsp import find_peaks
from singingbot.sources.audio_driver.features import FRAME_RATE, Features
from singingbot.sources.audio_driver.prosody import vibrato_extent

PAUSE_S = 0.25
MIN_PHRASE_S = 0.4
MAX_PHRASE_S = 6.0
SILENT_ACTIVITY = 0.05
CROSSFADE_S = 0.8
STYLE_SIGMA = 0.45
STYLE_BIAS = 0.8
FULL_RADIUS = 0.5
"""Distance from the neutral origin of the valence-arousal plane at which a style shows at full strength."""

CUES: tuple[str, ...] = ("loudness", "rise", "pitch_height", "pitch_range", "tempo", "vibrato", "brightness", "mode")
AROUSAL_WEIGHTS: dict[str, float] = {
    "loudness": 0.45,
    "rise": 0.15,
    "pitch_height": 0.25,
    "pitch_range": 0.05,
    "tempo": 0.3,
    "vibrato": 0.1,
    "brightness": 0.15,
    "mode": 0.0,
}
VALENCE_WEIGHTS: dict[str, float] = {
    "loudness": 0.1,
    "rise": 0.05,
    "pitch_height": 0.25,
    "pitch_range": 0.15,
    "tempo": 0.25,
    "vibrato": -0.05,
    "brightness": 0.05,
    "mode": 0.45,
}
STYLE_VA: dict[str, tuple[float, float]] = {
    "neutral": (0.0, 0.0),
    "happy": (0.81, 0.51),
    "sad": (-0.63, -0.27),
    "tender": (0.55, -0.45),
    "powerful": (-0.2, 0.8),
}
"""(valence, arousal) of each expression style (keys: singingbot.vocabulary.EXPRESSION_STYLES)."""

_BAND_EDGES = np.geomspace(100.0, 7800.0, 17)
_LOW_BANDS = _BAND_EDGES[1:] <= 1000.0
_HIGH_BANDS = _BAND_EDGES[:-1] >= 1000.0


@dataclass(frozen=True)
class Phrase:
    """A sung phrase: frames ``[start, stop)`` at :data:`FRAME_RATE`, its cues and valence-arousal."""

    start: int
    stop: int
    cues: dict[str, float]
    valence: float
    arousal: float


def phrases(act: np.ndarray, level_db: np.ndarray) -> list[tuple[int, int]]:
    """Phrase frame ranges ``[start, stop)`` (see module docstring)."""
    singing = uniform_filter1d(act, size=5, mode="nearest") > SILENT_ACTIVITY
    edges = np.diff(np.concatenate([[0], singing.astype(np.int8), [0]]))
    runs = list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True))
    pause = int(PAUSE_S * FRAME_RATE)
    merged: list[list[int]] = []
    for a, b in runs:
        if merged and a - merged[-1][1] < pause:
            merged[-1][1] = b
        else:
            merged.append([a, b])
    out: list[list[int]] = []
    for a, b in merged:
        if out and (b - a < MIN_PHRASE_S * FRAME_RATE or out[-1][1] - out[-1][0] < MIN_PHRASE_S * FRAME_RATE):
            out[-1][1] = b
        else:
            out.append([a, b])
    level = uniform_filter1d(level_db, size=int(0.2 * FRAME_RATE), mode="nearest")
    split: list[tuple[int, int]] = []
    todo = [tuple(r) for r in out]
    while todo:
        a, b = todo.pop(0)
        if b - a <= MAX_PHRASE_S * FRAME_RATE:
            split.append((a, b))
            continue
        q = (b - a) // 4
        cut = a + q + int(np.argmin(level[a + q : b - q]))
        todo[:0] = [(a, cut), (cut, b)]
    return split


KK_MAJOR = np.array([6.35, 2.23, 3.48, 2.33, 4.38, 4.09, 2.52, 5.19, 2.39, 3.66, 2.29, 2.88])
KK_MINOR = np.array([6.33, 2.68, 3.52, 5.38, 2.60, 3.53, 2.54, 4.75, 3.98, 2.69, 3.34, 3.17])
"""Krumhansl-Kessler probe-tone key profiles (Krumhansl 1990), tonic first."""
_KEY_PROFILES = np.array([np.roll(p, k) for p in (KK_MAJOR, KK_MINOR) for k in range(12)])
_KEY_PROFILES = (_KEY_PROFILES - _KEY_PROFILES.mean(axis=1, keepdims=True)) / _KEY_PROFILES.std(axis=1, keepdims=True)


def mode_score(notes: list[tuple[float, float]]) -> float:
    """Major (> 0) vs minor (< 0) of notes ``(MIDI pitch, seconds)``: best major minus best minor key-profile r, x 4."""
    hist = np.zeros(12)
    for midi, dur in notes:
        hist[int(round(midi)) % 12] += dur
    if np.count_nonzero(hist) < 3:
        return 0.0
    h = (hist - hist.mean()) / hist.std()
    r = _KEY_PROFILES @ h / 12.0  # Pearson r with each of the 12 major and 12 minor keys
    return 4.0 * (float(r[:12].max()) - float(r[12:].max()))


def pitch_note_events(midi: np.ndarray, voiced: np.ndarray) -> list[tuple[float, float]]:
    """Sung notes ``(MIDI pitch, seconds)``: voiced stretches of >= 80 ms with a stable pitch (within 0.7 st)."""
    smooth = uniform_filter1d(midi, size=5, mode="nearest")
    out: list[tuple[float, float]] = []
    cur: list[float] = []  # the note's pitches so far, kept sorted (an exact running median in O(n) per frame)

    def median() -> float:
        k = len(cur)
        return cur[k // 2] if k % 2 else 0.5 * (cur[k // 2 - 1] + cur[k // 2])

    for st, v in zip(smooth.tolist(), voiced.tolist(), strict=True):
        if v and (not cur or abs(st - median()) < 0.7):
            bisect.insort(cur, st)
            continue
        if len(cur) >= 8:
            out.append((float(median()), len(cur) / FRAME_RATE))
        cur = [st] if v else []
    if len(cur) >= 8:
        out.append((float(median()), len(cur) / FRAME_RATE))
    return out


def vibrato_cents(midi: np.ndarray, voiced: np.ndarray) -> np.ndarray:
    """4-8 Hz pitch-modulation extent (cents) around the note pitch: a 350 ms median is removed first, so note
    steps do not count as vibrato, and residuals over a semitone (tracking slips) are zeroed."""
    from scipy.ndimage import median_filter

    residual = midi - median_filter(midi, size=int(0.35 * FRAME_RATE), mode="nearest")
    # pitch-tracking slips at consonants (octave jumps) are not vibrato: a vibrato stays within a semitone
    residual = np.where(np.abs(residual) > 1.0, 0.0, residual)
    return vibrato_extent(residual, voiced)


def phrase_cues(feat: Features, act: np.ndarray, start: int, stop: int, song: dict[str, float]) -> dict[str, float]:
    """The cue scores of frames ``[start, stop)`` (module docstring); ``song`` holds song-level values."""
    sl = slice(start, stop)
    voiced = feat.voiced[sl]
    level = feat.level_db[sl]
    lv = level[voiced] if voiced.sum() >= 5 else level
    third = max(1, (stop - start) // 3)
    f0 = feat.f0[sl][voiced]
    st = 12 * np.log2(f0 / 220.0) if len(f0) >= 5 else np.array([song["median_st"]])
    seconds = max((stop - start) / FRAME_RATE, 0.1)
    peaks, _ = find_peaks(uniform_filter1d(act[sl], size=5, mode="nearest"), prominence=0.1, distance=10)
    bands = feat.bands[sl][voiced] if voiced.sum() >= 5 else feat.bands[sl]
    power = 10.0 ** (bands.astype(np.float64) / 10.0)
    bright = 10 * np.log10((power[:, _HIGH_BANDS].sum() + 1e-12) / (power[:, _LOW_BANDS].sum() + 1e-12))
    mode_phrase = mode_score(pitch_note_events(song["midi"][sl], feat.voiced[sl]))
    vib = song["vibrato"][sl][voiced]  # median: note steps leak into the 4-8 Hz band at a few frames
    return {
        "loudness": (float(np.median(lv)) + 20.0) / 8.0,
        "rise": (float(np.median(level[-third:])) - float(np.median(level[:third]))) / 6.0,
        "pitch_height": float(np.median(st)) / 6.0 + (float(np.median(st)) - song["median_st"]) / 4.0,
        "pitch_range": (float(np.percentile(st, 90) - np.percentile(st, 10)) - 5.0) / 3.0,
        "tempo": (len(peaks) / seconds - 2.0) / 1.0,
        "vibrato": ((float(np.median(vib)) if len(vib) else 0.0) - 30.0) / 30.0,
        "brightness": (bright + 12.0) / 6.0,
        "mode": 0.5 * mode_phrase + 0.5 * song["mode"],
    }


def valence_arousal(cues: dict[str, float]) -> tuple[float, float]:
    """(valence, arousal) in (-1, 1) from cue scores (module docstring)."""
    c = {k: float(np.clip(v, -2.0, 2.0)) for k, v in cues.items()}
    arousal = sum(AROUSAL_WEIGHTS[k] * c[k] for k in CUES)
    harsh = max(0.0, c["loudness"] - 1.0) + max(0.0, c["brightness"] - 1.0)
    valence = sum(VALENCE_WEIGHTS[k] * c[k] for k in CUES) - 0.3 * harsh
    return float(np.tanh(valence)), float(np.tanh(arousal))


def song_arc(feat: Features, act: np.ndarray) -> list[Phrase]:
    """Phrases of the song with their cues and valence-arousal."""
    voiced = feat.voiced
    if voiced.sum() >= 2:
        midi = np.interp(np.arange(feat.n_frames), np.flatnonzero(voiced), 69 + 12 * np.log2(feat.f0[voiced] / 440.0))
    else:
        midi = np.full(feat.n_frames, 57.0)
    song = {
        "median_st": float(np.median(midi[voiced])) - 57.0 if voiced.sum() >= 5 else 0.0,
        "midi": midi,
        "vibrato": vibrato_cents(midi, voiced),
        "mode": mode_score(pitch_note_events(midi, voiced)),
    }
    out = []
    for a, b in phrases(act, feat.level_db):
        cues = phrase_cues(feat, act, a, b, song)
        v, ar = valence_arousal(cues)
        out.append(Phrase(int(a), int(b), cues, v, ar))
    return out


def va_curve(arc: list[Phrase], n_frames: int) -> np.ndarray:
    """(T, 2) valence-arousal per 100 Hz frame: each phrase's value held to the midpoint of the pauses around it,
    cross-faded over :data:`CROSSFADE_S`; (0, 0) without phrases."""
    out = np.zeros((n_frames, 2))
    if not arc or n_frames == 0:
        return out
    bounds = [0] + [(p.stop + q.start) // 2 for p, q in zip(arc, arc[1:], strict=False)] + [n_frames]
    for p, a, b in zip(arc, bounds, bounds[1:], strict=False):
        out[a:b] = (p.valence, p.arousal)
    return uniform_filter1d(out, size=max(1, int(CROSSFADE_S * FRAME_RATE)), axis=0, mode="nearest")


def style_weights(va: np.ndarray, *, bias_style: str = "neutral") -> np.ndarray:
    """(T, S) weights over :data:`STYLE_VA`'s styles (rows sum to 1) for (T, 2) valence-arousal, after the bias.

    Read as a circumplex (Russell 1980): the direction of the point says which emotion (Gaussian weights, sigma
    :data:`STYLE_SIGMA`, over the emotional styles' points), its distance from the neutral origin how strong
    (``min(1, r / FULL_RADIUS)`` of the expression; the rest is the neutral style).
    """
    names = list(STYLE_VA)
    anchors = np.array([STYLE_VA[s] for s in names])
    point = np.clip(va + STYLE_BIAS * np.array(STYLE_VA[bias_style]), -1.0, 1.0)
    d2 = ((point[:, None, :] - anchors[None, :, :]) ** 2).sum(axis=2)
    emotional = np.array([s != "neutral" for s in names])
    w = np.where(emotional[None, :], np.exp(-0.5 * d2 / STYLE_SIGMA**2), 0.0)
    w /= w.sum(axis=1, keepdims=True)
    intensity = np.clip(np.hypot(point[:, 0], point[:, 1]) / FULL_RADIUS, 0.0, 1.0)
    w *= intensity[:, None]
    w[:, ~emotional] = 1.0 - intensity[:, None]
    return w


def mix_va(weights: np.ndarray) -> np.ndarray:
    """(T, 2) valence-arousal of a style mix: the weighted mean of the styles' points (the read-back check)."""
    return weights @ np.array([STYLE_VA[s] for s in STYLE_VA])
