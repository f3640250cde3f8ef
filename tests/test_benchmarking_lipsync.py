"""The lip-sync benchmark's parts (benchmarks/bench_driver.py): truth parsing, metrics on analytic cases, the
loudness-follower peer, the closure discriminant's fit, and a short run on one Festival sentence and one song."""

import shutil

import numpy as np
import pytest

from singingbot.benchmarking.lipsync_metrics import phone_jaw_target, pool, score_clip
from singingbot.benchmarking.lipsync_peers import RATE, energy_follower, level_db, ours, read_clip
from singingbot.benchmarking.lipsync_truth import Phone, parse_festival_segs, parse_htk_lab
from singingbot.sources.audio_driver import closure_detector as cd


def test_parse_festival_segs_drops_zero_length_phones():
    text = "#\n0.0000 100 pau\n0.0800 100 m\n0.4200 100 ay\n0.4200 100 n\n0.5000 100 b\n"
    assert parse_festival_segs(text) == [Phone("m", 0.0, 0.08), Phone("ay", 0.08, 0.42), Phone("b", 0.42, 0.5)]


def test_parse_htk_lab_reads_the_centre_phone():
    text = "0 500000 x^x-sil+hh=iy@x\n500000 1250000 x^sil-hh+iy=t@1\n"
    assert parse_htk_lab(text) == [Phone("sil", 0.0, 0.05), Phone("hh", 0.05, 0.125)]


# pau 0-0.2, m 0.2-0.3, aa 0.3-0.6, t 0.6-0.7, iy 0.7-1.0, b 1.0-1.1, eh 1.1-1.4, pau 1.4-1.6
PHONES = [
    Phone(n, a, b)
    for n, a, b in [
        ("pau", 0.0, 0.2), ("m", 0.2, 0.3), ("aa", 0.3, 0.6), ("t", 0.6, 0.7), ("iy", 0.7, 1.0),
        ("b", 1.0, 1.1), ("eh", 1.1, 1.4), ("pau", 1.4, 1.6),
    ]
]  # fmt: skip
TIMES = np.arange(160) / RATE


def _ideal(t_closed_extra: tuple[float, float] | None = None):
    target = phone_jaw_target(TIMES, PHONES)
    lip = np.zeros(len(TIMES))
    for p in PHONES:
        if p.name in ("m", "b"):
            lip[(TIMES >= p.start) & (TIMES < p.end)] = 1.0
    if t_closed_extra:
        lip[(TIMES >= t_closed_extra[0]) & (TIMES < t_closed_extra[1])] = 1.0
    return target, lip


def test_a_method_that_follows_the_phones_scores_perfectly():
    jaw, lip = _ideal()
    s = score_clip(TIMES, jaw, lip, PHONES, np.full(len(TIMES), -20.0))
    assert s["bilabials"] == 2 and s["bilabial_recall"] == 1.0 and s["bilabial_precision"] == 1.0
    assert s["jaw_peaks_in_vowels"] == 1.0 and s["jaw_peaks"] == 3
    assert s["vowel_ordering"] == 1.0  # aa > eh > iy, 3 pairs
    assert s["vowel_pairs"] == 3 and s["closed_in_vowels"] == 0.0
    assert s["jaw_target_r"] == pytest.approx(1.0)


def test_a_closure_on_t_halves_precision_and_a_shut_mouth_is_caught():
    jaw, lip = _ideal((0.62, 0.68))
    s = score_clip(TIMES, jaw, lip, PHONES, np.zeros(len(TIMES)))
    # the m closure runs on from the leading pause (a pause run is not an event): events are b and the t
    assert s["closure_events"] == 2 and s["closure_events_on_bilabial"] == 1 and s["bilabial_precision"] == 0.5
    shut = score_clip(TIMES, np.zeros(len(TIMES)), np.ones(len(TIMES)), PHONES, np.zeros(len(TIMES)))
    assert shut["bilabial_recall"] == 1.0 and shut["closed_in_vowels"] == 1.0  # the guard
    reversed_jaw = score_clip(TIMES, 1.0 - jaw, lip, PHONES, np.zeros(len(TIMES)))
    assert reversed_jaw["vowel_ordering"] == 0.0


def test_pool_sums_counts_before_the_rates():
    jaw, lip = _ideal()
    a = score_clip(TIMES, jaw, lip, PHONES, np.zeros(len(TIMES)))
    b = score_clip(TIMES, jaw, np.zeros(len(TIMES)), PHONES, np.zeros(len(TIMES)))
    p = pool([a, b])
    assert p["bilabials"] == 4 and p["clips"] == 2
    assert p["bilabial_recall"] == pytest.approx((a["bilabials_closed"] + b["bilabials_closed"]) / 4)


def test_energy_follower_is_bounded_silent_and_follows_loudness():
    sr = 16000
    assert not energy_follower(np.zeros(sr)).__getitem__(0).any()
    t = np.arange(sr) / sr
    x = np.where((t > 0.3) & (t < 0.6), 0.3 * np.sin(2 * np.pi * 220 * t), 0.0).astype(np.float32)
    jaw, lip = energy_follower(x)
    assert len(jaw) == 100 and not lip.any()
    assert jaw.min() >= 0.0 and jaw.max() <= 1.0
    assert jaw[45] > 0.9 and jaw[20] == 0.0 and jaw[75] < 0.2  # on, off before, released after 150 ms
    assert level_db(x)[45] == pytest.approx(20 * np.log10(0.3 / np.sqrt(2)), abs=0.5)


def test_fit_discriminant_separates_two_classes():
    rng = np.random.default_rng(0)
    x = np.vstack([rng.normal(0, 1, (200, 4)), rng.normal(0, 1, (200, 4)) + [2, 0, 0, 0]])
    y = np.arange(400) >= 200
    m = cd.fit_discriminant(x, y)
    z = (x - np.array(m["mean"])) / np.array(m["scale"])
    score = z @ np.array(m["weights"]) + m["bias"]
    assert ((score > 0) == y).mean() > 0.8
    shipped = cd.load_closure_model()
    assert shipped["weights"].shape == (cd.N_DESCRIPTOR,) == shipped["mean"].shape


@pytest.mark.skipif(shutil.which("festival") is None, reason="Festival is not installed")
def test_short_benchmark_run(tmp_path):
    from singingbot.benchmarking.lipsync_truth import build_truth_corpus

    clips = build_truth_corpus(tmp_path, n_speech=1, n_songs=1, arctic=False, other_voices=False)
    assert [c.kind for c in clips] == ["speech", "singing"]
    speech, song = clips
    assert sum(p.name in ("p", "b", "m") for p in speech.phones) == 15  # "Bob might buy the map, ..."
    assert len(song.notes) == 9 and song.phones[-1].end == pytest.approx(len(read_clip(song.wav)) / 16000, abs=0.3)
    scores = []
    for clip in clips:
        jaw, lip = ours(clip.wav)
        level = level_db(read_clip(clip.wav))
        n = min(len(jaw), len(level))
        scores.append(score_clip(np.arange(n) / RATE, jaw[:n], lip[:n], clip.phones, level[:n]))
    p = pool(scores)
    print({k: round(p[k], 2) for k in ("bilabial_recall", "bilabial_precision", "jaw_peaks_in_vowels")})
    assert p["bilabial_recall"] >= 0.8 and p["jaw_peaks_in_vowels"] >= 0.8  # dev clips: measured 1.0 and 0.9


def test_the_written_splits_share_no_sentence_song_or_melody_seed_with_any_other_list():
    from itertools import combinations

    from singingbot.benchmarking import lipsync_truth as lt

    written = {
        "fresh": (lt.FRESH_SENTENCES, lt.FRESH_SONG_LYRICS, lt.FRESH_MELODY_SEED),
        "check": (lt.CHECK_SENTENCES, lt.CHECK_SONG_LYRICS, lt.CHECK_MELODY_SEED),
        "blind": (lt.BLIND_SENTENCES, lt.BLIND_SONG_LYRICS, lt.BLIND_MELODY_SEED),
        "sealed": (lt.SEALED_SENTENCES, lt.SEALED_SONG_LYRICS, lt.SEALED_MELODY_SEED),
    }
    for sentences, lyrics, _ in written.values():
        assert len(set(sentences)) == 8 and len({s for s, _ in lyrics}) == 6
    sentences = {"speech": lt.SPEECH_SENTENCES, "train": lt.TRAIN_SENTENCES, **{k: v[0] for k, v in written.items()}}
    lyrics = {
        "songs": [s for s, *_ in lt.SONGS],
        "train": [s for s, *_ in (*lt.TRAIN_SONGS, *lt.TRAIN_SONG_LYRICS)],
        **{k: [s for s, _ in v[1]] for k, v in written.items()},
    }
    seeds = {
        "train": range(len(lt.TRAIN_SONG_LYRICS)),
        **{k: range(seed, seed + len(songs)) for k, (_, songs, seed) in written.items()},
    }
    for lists in (sentences, lyrics, seeds):
        for (a, xs), (b, ys) in combinations(lists.items(), 2):
            assert not set(xs) & set(ys), (a, b)


@pytest.mark.skipif(shutil.which("festival") is None, reason="Festival is not installed")
def test_hts_voice_jaw_peaks_fall_in_vowels(tmp_path):
    """The female HTS voice's vowels are short and its loudness keeps rising into the next consonant: a lagging
    jaw peaked after the vowel (14 of 25 peaks in vowels on these two sentences before the jaw was centred)."""
    from singingbot.benchmarking.lipsync_truth import FRESH_SENTENCES, say_festival, voice_available

    if not voice_available("cmu_us_slt_arctic_hts"):
        pytest.skip("Festival voice cmu_us_slt_arctic_hts (Debian festvox-us-slt-hts) is not installed")
    scores = []
    for i in (3, 4):
        clip = say_festival(FRESH_SENTENCES[i], tmp_path, f"slt_{i}", voice="cmu_us_slt_arctic_hts")
        jaw, lip = ours(clip.wav)
        level = level_db(read_clip(clip.wav))
        n = min(len(jaw), len(level))
        scores.append(score_clip(np.arange(n) / RATE, jaw[:n], lip[:n], clip.phones, level[:n]))
    p = pool(scores)
    assert p["jaw_peaks"] >= 20 and p["jaw_peaks_in_vowels"] >= 0.7  # measured 18/24 = 0.75
