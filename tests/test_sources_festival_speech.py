"""Audio driver on Festival-synthesized speech, whose phone boundaries are known exactly.

Six sentences (41 bilabials) are synthesized with Festival's default voice and its segment times saved
(``utt.save.segs``). Measures, over all of them: the share of jawOpen peaks (prominence >= 0.1) inside
vowels, bilabial recall (mouthPress > 0.3 within the phone +-30 ms) and closure precision (mouthPress
peaks > 0.3 that fall on a bilabial), audio only and with the sentence as ``lyrics``.
"""

import shutil

import pytest
from scipy.signal import find_peaks

from singingbot.benchmarking.lipsync_truth import BILABIALS, SPEECH_DEV, SPEECH_SENTENCES, VOWELS, say_festival
from singingbot.sources import drive_audio

pytestmark = pytest.mark.skipif(shutil.which("festival") is None, reason="Festival is not installed")


@pytest.fixture(scope="module")
def corpus(tmp_path_factory):
    """``(wav, sentence, [(start, end, phone), ...])`` of the dev sentences, said by Festival's default voice."""
    out = tmp_path_factory.mktemp("festival")
    clips = [say_festival(text, out, str(i)) for i, text in enumerate(SPEECH_SENTENCES[:SPEECH_DEV])]
    return [(clip.wav, clip.text, [(p.start, p.end, p.name) for p in clip.phones]) for clip in clips]


def score(corpus, lyrics: bool) -> dict:
    n = dict(peaks=0, peaks_in_vowel=0, bilabials=0, bilabials_closed=0, closures=0, closures_on_bilabial=0)
    for wav, text, segs in corpus:
        track = drive_audio(wav, fps=100, lyrics=text if lyrics else None, quiet=True)
        t, jaw, press = track.times, track.channel("jawOpen"), track.channel("mouthPressLeft")
        peaks, _ = find_peaks(jaw, prominence=0.1)
        n["peaks"] += len(peaks)
        n["peaks_in_vowel"] += sum(any(a <= t[p] < b and ph in VOWELS for a, b, ph in segs) for p in peaks)
        bil = [(a - 0.03, b + 0.03) for a, b, ph in segs if ph in BILABIALS]
        n["bilabials"] += len(bil)
        n["bilabials_closed"] += sum(bool(press[(t >= a) & (t < b)].max() > 0.3) for a, b in bil)
        closures, _ = find_peaks(press, height=0.3)
        n["closures"] += len(closures)
        n["closures_on_bilabial"] += sum(any(a <= t[c] < b for a, b in bil) for c in closures)
    return n


def test_audio_only(corpus):
    n = score(corpus, lyrics=False)
    print("audio only", n)
    assert n["bilabials"] == 41
    assert n["peaks_in_vowel"] / n["peaks"] >= 0.65  # measured 73/96 = 76 %; vowels are 42 % of speech time
    assert n["bilabials_closed"] / n["bilabials"] >= 0.4  # measured 23/41


def test_with_lyrics(corpus):
    pytest.importorskip("pocketsphinx", reason="pip install pocketsphinx==5.1.1 for --lyrics")
    n = score(corpus, lyrics=True)
    print("with lyrics", n)
    assert n["peaks_in_vowel"] / n["peaks"] >= 0.65  # measured 71/90 = 79 %
    assert n["bilabials_closed"] / n["bilabials"] >= 0.9  # measured 41/41
    assert n["closures_on_bilabial"] / n["closures"] >= 0.8  # measured 33/35
