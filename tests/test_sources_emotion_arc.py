"""The audio driver's emotional arc: phrases, cues, valence-arousal, the style mix, and the read-back.

Analytic checks of each step, then the claim itself on songs we sing with Festival: the same melody sung
soft-low-slow and loud-high-fast lands in different valence-arousal regions, read back from the driven
blendshapes (:mod:`singingbot.benchmarking.arc_readback`), not only from the numbers the driver logs.
"""

import shutil

import numpy as np
import pytest

from singingbot.io.audio import write_wav
from singingbot.sources import drive_audio
from singingbot.sources.audio_driver import emotion_arc as ea
from singingbot.sources.audio_driver.features import FRAME_RATE

MAJOR_SCALE = [60, 62, 64, 65, 67, 69, 71, 72]
MINOR_SCALE = [57, 59, 60, 62, 64, 65, 68, 69]  # A harmonic minor


def test_phrases_split_at_pauses_and_join_short_gaps():
    act = np.zeros(1000)
    act[100:300] = 0.8  # phrase 1: 1.0-3.0 s
    act[310:400] = 0.8  # 0.1 s gap: same phrase
    act[500:700] = 0.8  # 1.0 s pause: phrase 2
    got = ea.phrases(act, np.where(act > 0, -20.0, -80.0))
    assert len(got) == 2
    (a1, b1), (a2, b2) = got
    assert abs(a1 - 100) <= 3 and abs(b1 - 400) <= 3 and abs(a2 - 500) <= 3 and abs(b2 - 700) <= 3


def test_long_phrase_is_split_at_its_quietest_point():
    n = int(10 * FRAME_RATE)
    act = np.full(n, 0.8)
    level = np.full(n, -20.0)
    level[420:440] = -35.0  # a loudness valley at 4.2-4.4 s inside a 10 s phrase
    got = ea.phrases(act, level)
    assert len(got) == 2 and abs(got[0][1] - 430) <= 10


def test_mode_score_tells_major_from_minor():
    major = ea.mode_score([(m, 0.5) for m in MAJOR_SCALE + [64, 67, 60]])
    minor = ea.mode_score([(m, 0.5) for m in MINOR_SCALE + [60, 64, 57]])
    assert major > 0.2 and minor < -0.2
    assert ea.mode_score([(60, 1.0), (60, 1.0)]) == 0.0  # too few pitch classes to tell


def test_vibrato_cents_ignores_note_steps():
    t = np.arange(int(4 * FRAME_RATE)) / FRAME_RATE
    steps = 60.0 + 2.0 * (t // 0.5)  # a new note every 0.5 s
    voiced = np.ones(len(t), bool)
    assert np.median(ea.vibrato_cents(steps, voiced)) < 5.0
    vib = steps + 0.5 * np.sin(2 * np.pi * 5.5 * t)  # +-50 cents at 5.5 Hz
    assert np.median(ea.vibrato_cents(vib, voiced)) == pytest.approx(50.0, abs=10.0)  # measured 53


def test_valence_arousal_directions():
    zero = dict.fromkeys(ea.CUES, 0.0)
    assert ea.valence_arousal(zero) == (0.0, 0.0)
    v, a = ea.valence_arousal({**zero, "loudness": 1.0, "tempo": 1.0})
    assert a > 0.5 and v > 0.0
    v, a = ea.valence_arousal({**zero, "loudness": -1.0, "tempo": -1.0, "pitch_height": -1.0})
    assert a < -0.5 and v < -0.3
    v, _ = ea.valence_arousal({**zero, "mode": -1.0})
    assert v < -0.3
    v_loud, _ = ea.valence_arousal({**zero, "loudness": 2.0, "brightness": 2.0})
    v_mid, _ = ea.valence_arousal({**zero, "loudness": 1.0, "brightness": 1.0})
    assert v_loud < v_mid  # harsh and loud reads less positive (anger shares those cues)


def test_style_weights_are_continuous_and_biased():
    names = list(ea.STYLE_VA)
    for k, name in enumerate(names):
        w = ea.style_weights(np.array([ea.STYLE_VA[name]]))
        assert w.sum() == pytest.approx(1.0) and int(np.argmax(w[0])) == k
    path = np.linspace([-0.6, -0.3], [0.8, 0.5], 50)  # sad -> happy
    w = ea.style_weights(path)
    assert np.abs(np.diff(w, axis=0)).max() < 0.1  # no jumps along a smooth path
    base = ea.style_weights(np.zeros((1, 2)))[0]
    happy = ea.style_weights(np.zeros((1, 2)), bias_style="happy")[0]
    assert happy[names.index("happy")] > base[names.index("happy")] + 0.2
    assert np.allclose(ea.mix_va(np.eye(len(names))), [ea.STYLE_VA[n] for n in names])


def test_style_strength_is_the_distance_from_neutral():
    names = list(ea.STYLE_VA)
    neutral = names.index("neutral")
    sad = np.array(ea.STYLE_VA["sad"])
    for r in (0.0, 0.1, 0.25, 0.4):
        w = ea.style_weights((r * sad / np.linalg.norm(sad))[None, :])[0]
        assert w[neutral] == pytest.approx(1 - r / ea.FULL_RADIUS)
        assert int(np.argmax(np.delete(w, neutral))) == names.index("sad") - 1 or r == 0.0
    full = ea.style_weights(np.array([ea.STYLE_VA["sad"], [0.0, 0.9]]))
    assert np.all(full[:, neutral] == 0.0) and full[0, names.index("sad")] > 0.8


def test_silence_is_still_the_rest_face(tmp_path):
    path = write_wav(tmp_path / "quiet.wav", np.zeros(32000, np.float32), 16000) or tmp_path / "quiet.wav"
    track = drive_audio(path, quiet=True)
    assert track.metadata["silent"] is True
    assert not track.weights.any() and not track.head_pose.any()


LYRICS = "the moon is bright and the night is long we sing a song of home"
MELODY = "C4:1 D4:1 E4:1 G4:2 E4:1 D4:1 C4:2 R:1 E4:1 G4:1 A4:1 G4:1 E4:1 D4:1 E4:1 C4:3"


@pytest.fixture(scope="module")
def two_performances(tmp_path_factory):
    if shutil.which("text2wave") is None:
        pytest.skip("Festival is not installed")
    from singingbot.songs.melody import Melody
    from singingbot.songs.styles import SingingStyle
    from singingbot.songs.synth import synthesize

    out = tmp_path_factory.mktemp("arc")
    melody = Melody.parse(MELODY, bpm=100)
    songs = {}
    for name, style in {
        "soft_low_slow": SingingStyle("soft_low_slow", 0.7, -28.0, 0.8, -5.0, 0.0, 5.0, "major"),
        "loud_high_fast": SingingStyle("loud_high_fast", 1.4, -12.0, 1.2, 5.0, 0.0, 5.0, "major"),
    }.items():
        x, sr = synthesize(LYRICS, melody, style=style, engine="festival")
        write_wav(out / f"{name}.wav", x, sr)
        songs[name] = out / f"{name}.wav"
    return songs


def test_same_melody_soft_low_slow_vs_loud_high_fast(two_performances):
    from singingbot.benchmarking.arc_readback import drive_and_read_back

    got = {k: drive_and_read_back(p) for k, p in two_performances.items()}
    for k, g in got.items():
        print(k, "logged", np.round(g["logged_va"], 2), "read back", np.round(g["readback_va"], 2))
    soft, loud = got["soft_low_slow"], got["loud_high_fast"]
    # measured: logged (-0.36, -0.23) vs (0.67, 0.48); read back (-0.31, -0.20) vs (0.55, 0.39)
    for key in ("logged_va", "readback_va"):
        assert soft[key][1] < -0.12 and loud[key][1] > 0.25
        assert loud[key][0] - soft[key][0] > 0.6
    assert np.allclose(soft["readback_va"], soft["logged_va"], atol=0.15)
    assert np.allclose(loud["readback_va"], loud["logged_va"], atol=0.15)  # the [0, 1] clip shaves the read-back
    assert all(p["arousal"] < 0 for p in soft["phrases"]) and all(p["arousal"] > 0 for p in loud["phrases"])
