"""The bilabial-closure detector's candidates and spans, and the expression styles' action units.

Synthetic cases with known answers: a vowel-murmur-vowel sequence whose level hardly dips (a sung m) is found
by the oral contrast, a fricative is not, a long murmur gives a long span; each style's bias performs its
emotion's EMFACS prototype.
"""

import numpy as np
import pytest
from scipy.signal import butter, sosfilt

from singingbot.metrics.action_units import arkit_to_aus, au_column
from singingbot.metrics.emfacs import PROTOTYPES
from singingbot.sources.audio_driver import closure_detector as cd
from singingbot.sources.audio_driver.features import FRAME_RATE, SR, analyze
from singingbot.sources.audio_driver.style import STYLES, bias_matrix, expression_presence
from singingbot.sources.audio_driver.visemes import activity, reference_level
from singingbot.vocabulary import ARKIT_INDEX


def pulse_vowel(seconds: float, f0: float = 200.0) -> np.ndarray:
    """A glottal-like pulse train through /a/ resonances (700, 1200, 2600 Hz)."""
    from scipy.signal import lfilter

    n = int(seconds * SR)
    src = np.zeros(n)
    src[:: int(SR / f0)] = 1.0
    x = lfilter([1.0], [1.0, -0.95], src)
    for f, bw in ((700, 110), (1200, 120), (2600, 160)):
        r = np.exp(-np.pi * bw / SR)
        x = lfilter([1 - r], [1, -2 * r * np.cos(2 * np.pi * f / SR), r * r], x)
    return x / np.abs(x).max()


def rms_db(x: np.ndarray) -> float:
    return 10 * np.log10(np.mean(x**2))


def vowel_murmur_vowel(murmur_s: float) -> tuple[np.ndarray, float, float]:
    """/a/ - murmur - /a/: the murmur is the same source band-passed to 100-350 Hz, only 2 dB quieter."""
    v = pulse_vowel(0.5)
    low = sosfilt(butter(4, [100, 350], "bandpass", fs=SR, output="sos"), pulse_vowel(murmur_s))
    low *= 10 ** ((rms_db(v) - 2.0 - rms_db(low[len(low) // 3 :])) / 20)  # past the filter's onset
    return np.concatenate([v, low, v]).astype(np.float32), 0.5, 0.5 + murmur_s


def test_a_murmur_is_found_by_the_oral_contrast_not_the_level():
    x, a, b = vowel_murmur_vowel(0.1)
    feat = analyze([x])
    inside = slice(int(a * FRAME_RATE) + 2, int(b * FRAME_RATE) - 2)
    vowel = slice(int(0.1 * FRAME_RATE), int(0.4 * FRAME_RATE))
    contrast = cd.oral_contrast(feat)
    assert np.median(feat.level_db[vowel]) - np.median(feat.level_db[inside]) < cd.CANDIDATE_DIP_DB
    assert np.median(contrast[vowel]) - np.median(contrast[inside]) > 2 * cd.CONTRAST_DIP_DB
    idx, *_ = cd.candidate_dips(feat, activity(feat, reference_level(feat)))
    assert len(idx) == 1 and a - 0.03 <= idx[0] / FRAME_RATE <= b + 0.03
    assert cd.descriptors(feat, idx, feat.level_db[idx]).shape == (1, cd.N_DESCRIPTOR)


def test_a_fricative_gap_is_no_candidate():
    v = pulse_vowel(0.5)
    hiss = np.random.default_rng(0).standard_normal(int(0.1 * SR))
    s = sosfilt(butter(4, 4500, "highpass", fs=SR, output="sos"), hiss) * 0.3
    feat = analyze([np.concatenate([v, s, v]).astype(np.float32)])
    idx, *_ = cd.candidate_dips(feat, activity(feat, reference_level(feat)))
    assert len(idx) == 0


@pytest.mark.parametrize("murmur_s", [0.06, 0.16])
def test_the_closure_span_follows_the_murmur(murmur_s):
    x, a, b = vowel_murmur_vowel(murmur_s)
    feat = analyze([x])
    idx, *_ = cd.candidate_dips(feat, activity(feat, reference_level(feat)))
    first, last = cd.closure_spans(feat, idx)
    length = (last[0] - first[0] + 1) / FRAME_RATE
    assert murmur_s / 2 <= length <= min(murmur_s + 0.03, 2 * cd.MAX_SPAN_FRAMES / FRAME_RATE + 0.01)
    assert first[0] / FRAME_RATE >= a - 0.03 and last[0] / FRAME_RATE <= b + 0.03


def test_empty_and_tiny_inputs():
    feat = analyze([np.zeros(100, np.float32)])
    idx, depth, peak, around = cd.candidate_dips(feat, np.zeros(feat.n_frames))
    assert len(idx) == len(depth) == len(peak) == len(around) == 0
    assert cd.descriptors(feat, idx, peak).shape == (0, cd.N_DESCRIPTOR)
    assert [len(s) for s in cd.closure_spans(feat, idx)] == [0, 0]


STYLE_EMOTION = {"happy": "happy", "sad": "sad", "powerful": "angry"}
LEFT_TO_THE_MOUTH = {23, 24, 26}


@pytest.mark.parametrize("style", sorted(STYLE_EMOTION))
def test_each_style_performs_its_emfacs_prototype(style):
    aus = arkit_to_aus(bias_matrix()[list(STYLES).index(style)])
    proto = {au: v for au, v in PROTOTYPES[STYLE_EMOTION[style]].items() if au not in LEFT_TO_THE_MOUTH}
    for au, value in proto.items():
        assert aus[au_column(au)] == pytest.approx(value)
    others = [k for k in range(len(aus)) if k not in {au_column(au) for au in proto}]
    assert np.all(aus[others] == 0.0)


def test_tender_is_half_of_happy_and_neutral_is_nothing():
    happy, tender = (STYLES[k].bias for k in ("happy", "tender"))
    for name in ("mouthSmileLeft", "cheekSquintRight"):
        assert tender[name] == pytest.approx(happy[name] / 2)
    assert not STYLES["neutral"].bias and "browInnerUp" in tender
    assert set(STYLES["sad"].bias) <= set(ARKIT_INDEX)


def test_expression_presence_holds_over_phrases():
    rate = 100.0
    act = np.concatenate([np.ones(100), np.zeros(50), np.ones(100), np.zeros(400)])
    p = expression_presence(act, rate)
    assert p[29] == pytest.approx(1 - np.exp(-30 / 30), abs=0.02)  # attack 0.3 s
    assert p[149] == pytest.approx(p[99] * np.exp(-50 / 100), abs=0.02)  # release 1 s: a 0.5 s pause keeps 60 %
    assert p[149] > 0.55 and p[-1] < 0.05
    assert np.all((p >= 0) & (p <= 1)) and expression_presence(np.zeros(0), rate).shape == (0,)
