"""The offline ``facs`` emotion backend, its AU table, the EMFACS prototypes and the known-answer ladder.

Readings here are synthetic ARKit weights fed as if MediaPipe had read them (no rendering): the
backend's arithmetic is checked analytically, and short ladder rungs check its behaviour end to end.
"""

import numpy as np
import pytest

from singingbot.errors import ConfigError
from singingbot.metrics.action_units import AU_NUMBERS, arkit_to_aus, au_column, aus_to_arkit
from singingbot.metrics.edr_math import emotion_dynamic_range
from singingbot.metrics.emfacs import EMOTIONS, PROTOTYPES
from singingbot.metrics.emotion_benchmark import RungReading, held_segments, quadrant, score_face
from singingbot.metrics.emotion_ladder import RUNGS, LadderTiming, build_ladder
from singingbot.metrics.emotion_recognition.backends import facs
from singingbot.metrics.emotion_recognition.backends.facs import FacsEmotion, _steadiness
from singingbot.metrics.emotion_recognition.registry import backend_name, open_backend
from singingbot.vocabulary import ARKIT_INDEX

FPS = 30.0
SHORT = LadderTiming(still=1.0, lips=2.0, twitch=3.0, ramp=0.3, hold=1.0, gap=0.5, sweep=3.0)


def _clip(weights):
    weights = np.asarray(weights, dtype=np.float64)
    return FacsEmotion().predict_clip(weights, np.arange(len(weights)) / FPS)


def _va(frames):
    return np.array([(f.valence, f.arousal) for f in frames])


# -- action units -------------------------------------------------------------------------------------------------
def test_every_au_round_trips_through_its_arkit_shapes():
    for au in AU_NUMBERS:
        aus = arkit_to_aus(aus_to_arkit({au: 0.7}))
        expected = np.zeros(len(AU_NUMBERS))
        expected[AU_NUMBERS.index(au)] = 0.7
        np.testing.assert_allclose(aus, expected, atol=1e-12)


def test_aus_without_a_shape_use_their_stand_ins():
    w = aus_to_arkit({23: 0.8, 25: 0.3})
    assert w[ARKIT_INDEX["mouthPressLeft"]] == w[ARKIT_INDEX["mouthPressRight"]] == 0.8
    assert w[ARKIT_INDEX["jawOpen"]] == 0.3 and w.sum() == pytest.approx(1.9)
    with pytest.raises(KeyError, match=r"AU 11 has no ARKit shape; known AUs: \[1, 2, 4, 5, 6, 7, 9, 10, 12"):
        au_column(11)


def test_split_aus_read_as_the_mean_of_their_halves():
    w = np.zeros(52)
    w[ARKIT_INDEX["mouthSmileLeft"]] = 0.9
    w[ARKIT_INDEX["mouthSmileRight"]] = 0.3
    assert arkit_to_aus(w)[AU_NUMBERS.index(12)] == pytest.approx(0.6)


# -- the backend's arithmetic -------------------------------------------------------------------------------------
def test_a_still_face_is_neutral_at_the_origin():
    frames = _clip(np.zeros((30, 52)))
    assert {f.label for f in frames} == {"neutral"}
    assert np.abs(_va(frames)).max() == 0.0


def test_a_held_smile_after_a_neutral_second_reads_happy_on_the_happy_ray():
    w = np.zeros((90, 52))
    w[30:, ARKIT_INDEX["mouthSmileLeft"]] = w[30:, ARKIT_INDEX["mouthSmileRight"]] = 0.5
    va = _va(_clip(w))
    # resting face 0 (the neutral second), evidence 0.5 - 0.02 = 0.48 against happy's expected reading 0.8 * 0.80:
    # the share shown is 0.48 / 0.64 = 0.75, P(emotional) = 0.75^2 / (0.75^2 + 0.3^2)
    p = 0.75**2 / (0.75**2 + 0.3**2)
    np.testing.assert_allclose(va[60:], np.tile([p * 0.81, p * 0.51], (30, 1)), atol=1e-9)
    np.testing.assert_allclose(va[:15], 0.0, atol=1e-12)


def test_a_face_that_never_relaxes_loses_the_capped_baseline():
    w = np.zeros((60, 52))
    w[:, ARKIT_INDEX["mouthSmileLeft"]] = w[:, ARKIT_INDEX["mouthSmileRight"]] = 0.5
    va = _va(_clip(w))
    # resting face min(0.5, 0.3) = 0.3: evidence 0.5 - 0.3 - 0.02 = 0.18, a share 0.18 / 0.64 of happy's reading
    m = 0.18 / 0.64
    p = m**2 / (m**2 + 0.3**2)
    np.testing.assert_allclose(va, np.tile([p * 0.81, p * 0.51], (60, 1)), atol=1e-9)


READABLE_DISGUST = {10: 0.8, 17: 0.5}
"""EMFACS's other disgust prototype (10+17): 9+15+16's shapes are not among the AUs MediaPipe reads on ICT."""


def test_each_prototype_held_reads_as_itself_in_its_quadrant():
    for emotion in EMOTIONS:
        w = np.zeros((90, 52))
        w[30:] = aus_to_arkit(READABLE_DISGUST if emotion == "disgust" else PROTOTYPES[emotion])
        frames = _clip(w)
        assert {f.label for f in frames[60:]} == {emotion}, emotion
        v, a = _va(frames[60:]).mean(axis=0)
        assert quadrant(v, a) == quadrant(*facs.VA_COORDINATES[emotion]), emotion
        assert np.hypot(v, a) > 0.5, emotion


def _held(shapes: dict[str, float]) -> np.ndarray:
    """A neutral second, then ``{ARKit shape: weight}`` held for two."""
    w = np.zeros((90, 52))
    for name, value in shapes.items():
        w[30:, ARKIT_INDEX[name]] = value
    return w


def test_a_chin_raise_alone_reads_as_sadness_by_its_emfacs_variant():
    """MediaPipe reads some faces' sadness as a chin raise (AU 17): EMFACS's 11+17 (AU 11 has no ARKit shape)."""
    frames = _clip(_held({"mouthShrugLower": 0.2}))
    assert {f.label for f in frames[60:]} == {"sad"}
    v, a = _va(frames[60:]).mean(axis=0)
    assert quadrant(v, a) == "-V-A"
    # evidence 0.18 on AU 17; 11+17's expected reading 0.6 * 0.75 = 0.45: a share 0.4 of it shown. Softmax of
    # 20 * (cos^2 + explained): sad 2.0, angry's 4+5+7+17+23 1.896, disgust's 9+17 1.846 -> p 0.850 / 0.106 / 0.039
    logits = 20 * np.array([2.0, 1.0 + 0.45**2 / (0.45**2 + 0.153**2), 1.0 + 0.45**2 / (0.45**2 + 0.192**2)])
    p = np.exp(logits - logits.max()) / np.exp(logits - logits.max()).sum()
    shares = 0.18 * 0.45 / np.array([0.45**2, 0.45**2 + 0.153**2, 0.45**2 + 0.192**2])
    m = p @ shares
    emotional = m**2 / (m**2 + 0.3**2)
    expected = emotional * p @ np.array([(-0.63, -0.27), (-0.51, 0.59), (-0.60, 0.35)])
    np.testing.assert_allclose((v, a), expected, atol=0.01)  # the other categories' shares are below 1e-3


def test_a_brow_lowerer_with_a_chin_raise_reads_as_anger():
    frames = _clip(_held({"browDownLeft": 0.5, "browDownRight": 0.5, "mouthShrugLower": 0.2}))
    assert {f.label for f in frames[60:]} == {"angry"}
    assert quadrant(*_va(frames[60:]).mean(axis=0)) == "-V+A"


def test_every_emotion_has_its_prototype_first_and_every_combination_reads_on_some_au():
    from singingbot.metrics.emfacs import COMBINATIONS

    assert all(COMBINATIONS[e][0] == PROTOTYPES[e] for e in EMOTIONS)
    assert len(facs.COMBINATION_TEMPLATES) == sum(len(c) for c in COMBINATIONS.values()) + 1  # + sleepy
    assert (np.abs(facs.COMBINATION_TEMPLATES).sum(axis=1) > 0).all()
    # 11+17 reads as AU 17 alone: 0.6 * READ_GAIN[17]
    sad_17 = facs.COMBINATION_TEMPLATES[facs.COMBINATION_CATEGORY == EMOTIONS.index("sad")][2]
    assert sad_17[facs.EVIDENCE_AUS.index(17)] == pytest.approx(0.45) and sad_17.sum() == pytest.approx(0.45)


def test_a_blink_is_not_drowsiness_but_drooping_lids_are():
    blink = np.zeros((90, 52))
    blink[40:46, ARKIT_INDEX["eyeBlinkLeft"]] = blink[40:46, ARKIT_INDEX["eyeBlinkRight"]] = 1.0  # 0.2 s
    assert {f.label for f in _clip(blink)} == {"neutral"}
    droop = np.zeros((90, 52))
    droop[30:, ARKIT_INDEX["eyeBlinkLeft"]] = droop[30:, ARKIT_INDEX["eyeBlinkRight"]] = 0.6
    frames = _clip(droop)
    assert {f.label for f in frames[60:]} == {"sleepy"}
    assert _va(frames[60:]).mean(axis=0)[1] < -0.4


def test_steadiness_is_one_for_holds_and_ramps_and_low_for_twitching():
    t = np.arange(30) / FPS
    hold = np.full((30, 3), 0.5)
    ramp = np.linspace(0, 1, 30)[:, None] * np.array([[0.2, 0.5, 0.9]])
    twitch = np.tile(np.repeat(np.array([[0.9, 0.0, 0.9], [0.0, 0.9, 0.0]]), 3, axis=0), (5, 1))
    np.testing.assert_allclose(_steadiness(t, hold), 1.0, atol=1e-12)
    np.testing.assert_allclose(_steadiness(t, ramp)[8:-8], 1.0, atol=1e-9)
    # on/off every 0.1 s: residual variance 0.45^2 of a mean square 0.405 -> 1 - 0.5 (window edges shift it a little)
    np.testing.assert_allclose(_steadiness(t, twitch)[8:-8], 0.5, atol=0.06)


def test_a_constant_droop_or_offset_on_every_frame_leaves_the_reading_unchanged():
    """The resting face absorbs what a face shows all the time (drooping lids, a brow's build): same VA, same EDR."""
    w = build_ladder(fps=FPS, seed=0, timing=SHORT)["expressions"].track.weights
    offset = np.zeros(52)
    offset[[ARKIT_INDEX["eyeBlinkLeft"], ARKIT_INDEX["eyeBlinkRight"]]] = 0.25  # lids half-way to sleepy
    offset[ARKIT_INDEX["browInnerUp"]] = 0.15  # the inner-brow raise drooping lids read as on some faces
    assert (w + offset).max() <= 1.0  # nothing clipped: the offset is exactly constant
    plain, drooped = _va(_clip(w)), _va(_clip(w + offset))
    np.testing.assert_allclose(drooped, plain, atol=1e-12)
    assert emotion_dynamic_range(drooped).area == pytest.approx(emotion_dynamic_range(plain).area, abs=1e-12)
    assert emotion_dynamic_range(plain).area > 0.4


def test_the_resting_face_is_where_the_face_returns_not_where_it_reads_least():
    # AU A (a brow lowerer) rests at 0.14 and AU B (a brow raiser) at 0.02. B's expression is held twice as long
    # as any rest and lowers A's reading to 0 (an antagonist), so its frames are the least active ones; the face
    # returns to rest three times.
    t = np.arange(225) / FPS
    smooth = np.tile([0.14, 0.02], (225, 1))
    smooth[15:45] = [0.4, 0.02]  # A's own expression, 1 s
    smooth[60:150] = [0.0, 0.15]  # B's, 3 s: summed reading 0.15 above the clip minimum, rest 0.14
    smooth[165:210] = [0.4, 0.02]
    np.testing.assert_allclose(facs.resting_face(smooth, t), [0.14, 0.02], atol=1e-12)
    # the 20 % least active frames (the previous rule) are B's: it would read every resting frame as A at 0.14
    quiet = np.argsort((smooth - smooth.min(axis=0)).sum(axis=1), kind="stable")[:45]
    assert set(quiet) <= set(range(60, 150))


def test_without_returns_the_densest_quiet_configuration_is_the_rest():
    # one pass, no return: rest 1 s, then a 2 s configuration that reads slightly lower (an antagonist), then
    # a 1 s expression. Among the less active half the rest's frames are the most within reach of each other.
    t = np.arange(120) / FPS
    smooth = np.tile([0.14, 0.02], (120, 1))
    smooth[30:50] = [0.05, 0.02]  # 0.7 s of a lower reading
    smooth[50:90] = np.linspace([0.05, 0.02], [0.4, 0.3], 40)  # a ramp into an expression
    smooth[90:] = [0.4, 0.3]
    np.testing.assert_allclose(facs.resting_face(smooth, t), [0.14, 0.02], atol=1e-12)


def test_explained_share_is_summed_over_the_window_around_the_frame():
    smile, dimple = facs.EVIDENCE_AUS.index(12), facs.EVIDENCE_AUS.index(14)
    t = np.arange(91) / FPS
    x = np.zeros((91, facs.N_EVIDENCE))
    x[:, smile] = 0.4
    x[:, dimple] = 0.2  # contempt's dimpler: no category or compound pair explains it
    np.testing.assert_allclose(facs.windowed_explained_share(t, x), 0.16 / (0.16 + 0.04), atol=1e-12)
    # a pure smile in one frame amid dimpling: the frame alone is fully explained, its 1.5 s window is not
    x[:, smile] = 0.0
    x[45, smile], x[45, dimple] = 0.4, 0.0
    share = facs.windowed_explained_share(t, x)
    in_window = int(np.sum(np.abs(t - t[45]) <= facs.EXPLAINED_SECONDS / 2 + 1e-9))  # 45 frames
    assert in_window == 45
    assert share[45] == pytest.approx(0.16 / (0.16 + (in_window - 1) * 0.04), abs=1e-12)
    assert facs.windowed_explained_share(t, np.zeros_like(x)).tolist() == [1.0] * 91  # nothing moves: nothing stray


def test_a_face_lost_for_part_of_the_clip_only_joins_frames_close_in_time():
    """The window is in seconds: movement after a 2 s gap without a face does not discount what came before."""
    smile, dimple = facs.EVIDENCE_AUS.index(12), facs.EVIDENCE_AUS.index(14)
    t = np.concatenate([np.arange(30), np.arange(90, 120)]) / FPS  # a face at 0-1 s and 3-4 s
    x = np.zeros((60, facs.N_EVIDENCE))
    x[:30, smile] = 0.4
    x[30:, dimple] = 0.4
    share = facs.windowed_explained_share(t, x)
    np.testing.assert_allclose(share[:30], 1.0, atol=1e-12)
    np.testing.assert_allclose(share[30:], 0.0, atol=1e-12)
    # the same frames with their indices as times (no gap): the smile's last frames see the dimpling
    assert facs.windowed_explained_share(np.arange(60) / FPS, x)[29] < 0.6


def test_predict_frame_by_frame_says_the_backend_reads_a_whole_clip():
    with pytest.raises(TypeError) as exc:
        FacsEmotion().predict(np.zeros((8, 8, 3), np.uint8), np.zeros((478, 3)))
    assert str(exc.value) == (
        "facs-emfacs-blendshapes+RussellMehrabian1977-VA reads MediaPipe's blendshapes of a whole clip: "
        "call predict_clip(weights, times)"
    )


@pytest.mark.parametrize("period", [0.3, 0.4])
def test_twitching_every_third_of_a_second_reads_near_neutral(period):
    """Readings equal to the driving weights: random twitches with 0.3-0.4 s holds, against the expression cycle."""
    for seed in (0, 3):
        ladder = build_ladder(fps=FPS, seed=seed, timing=LadderTiming(twitch=6.0, twitch_period=period))
        frames = _clip(ladder["twitch"].track.weights)
        assert {f.label for f in frames} == {"neutral"}, seed
        assert np.abs(_va(frames)).max() < 0.2, seed
        twitch = emotion_dynamic_range(_va(frames)).area
        expressions = emotion_dynamic_range(_va(_clip(ladder["expressions"].track.weights))).area
        assert twitch < 0.005 and expressions > 0.5, seed


def test_backend_costs_well_under_a_millisecond_per_frame_of_arithmetic():
    ladder = build_ladder(fps=FPS, seed=0, timing=SHORT)
    w = ladder["twitch"].track.weights
    frames = _clip(w)
    assert len(frames) == len(w)  # cost itself is measured in benchmarks/bench_emotion.py, not asserted here


# -- the ladder ---------------------------------------------------------------------------------------------------
def test_ladder_rungs_have_the_planned_lengths_and_labels():
    ladder = build_ladder(fps=FPS, seed=0, timing=SHORT)
    assert tuple(ladder) == RUNGS
    n = {k: r.track.n_frames for k, r in ladder.items()}
    # expressions: 6 x (gap 15 + ramp 9 + hold 30 + ramp 9) + a final gap of 15
    assert n == {"still": 30, "lips": 60, "twitch": 90, "expressions": 393, "valence": 90, "arousal": 90}
    held = held_segments(ladder["expressions"].labels)
    assert [e for e, _ in held] == list(EMOTIONS) and all(len(idx) == 30 for _, idx in held)
    np.testing.assert_array_equal(ladder["expressions"].track.weights[held[0][1][0]], aus_to_arkit(PROTOTYPES["happy"]))
    assert ladder["valence"].sweep[0] == -1.0 and ladder["valence"].sweep[-1] == 1.0


def test_lips_rung_moves_only_the_lips_and_twitch_moves_everything_but_the_tongue():
    ladder = build_ladder(fps=FPS, seed=3, timing=SHORT)
    moved = {name for name, i in ARKIT_INDEX.items() if np.ptp(ladder["lips"].track.weights[:, i]) > 0}
    assert moved == {"jawOpen", "mouthFunnel", "mouthPucker", "mouthClose"}
    tw = ladder["twitch"].track.weights
    assert {name for name, i in ARKIT_INDEX.items() if np.ptp(tw[:, i]) == 0} == {"tongueOut"}
    # a new value every 0.2 s = 6 frames: frames 8..11 of each period sit on the key
    np.testing.assert_array_equal(tw[8], tw[11])
    assert not np.array_equal(tw[11], tw[17])


def test_ladder_is_deterministic_per_seed():
    a, b, c = (build_ladder(fps=FPS, seed=s, timing=SHORT) for s in (1, 1, 2))
    np.testing.assert_array_equal(a["twitch"].track.weights, b["twitch"].track.weights)
    assert not np.array_equal(a["twitch"].track.weights, c["twitch"].track.weights)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_short_ladder_read_perfectly_meets_the_targets(seed):
    """Readings equal to the driving weights (a perfect reader): the ladder's known answers come out."""
    ladder = build_ladder(fps=FPS, seed=seed, timing=SHORT)
    readings = {k: RungReading(r.track.weights, np.ones(r.track.n_frames, bool), fps=FPS) for k, r in ladder.items()}
    s = score_face(ladder, readings, FacsEmotion(), "facs")
    e = s["edr"]
    assert e["still"] == 0.0 and e["lips"] == 0.0
    assert e["twitch"] < 0.05 and e["expressions"] > 0.45
    assert e["expressions"] >= 10 * e["twitch"]
    # disgust's 9+15+16 are AUs the backend does not read (not carried by MediaPipe on ICT): neutral
    assert s["held"]["disgust"]["label"] == "neutral"
    assert s["held_label_correct"] == 5 and s["held_quadrant_correct"] == 5
    assert s["rho_valence"] > 0.95 and s["rho_arousal"] > 0.9


def test_twitch_edr_is_a_fraction_of_the_expression_cycle_edr_across_seeds():
    ratios = []
    for seed in range(5):
        ladder = build_ladder(fps=FPS, seed=seed, timing=SHORT)
        tw = emotion_dynamic_range(_va(_clip(ladder["twitch"].track.weights))).area
        ex = emotion_dynamic_range(_va(_clip(ladder["expressions"].track.weights))).area
        ratios.append(ex / max(tw, 1e-6))
    assert min(ratios) > 10


# -- the registry -------------------------------------------------------------------------------------------------
def test_backend_names_resolve_as_documented(monkeypatch, tmp_path):
    monkeypatch.delenv("SINGINGBOT_EMOTION_BACKEND", raising=False)
    monkeypatch.delenv("SINGINGBOT_HSEMOTION_MODEL", raising=False)
    assert backend_name() == "facs"
    assert backend_name(model=tmp_path / "m.onnx") == "hsemotion"
    assert backend_name("fer", model=tmp_path / "m.onnx") == "fer"
    monkeypatch.setenv("SINGINGBOT_EMOTION_BACKEND", "fer")
    assert backend_name() == "fer"
    with pytest.raises(ConfigError) as exc:
        backend_name("affectnet")
    assert str(exc.value) == "unknown emotion backend 'affectnet'; expected one of facs, fer, hsemotion"


def test_hsemotion_without_a_model_is_unavailable_with_where_to_get_it(monkeypatch):
    monkeypatch.delenv("SINGINGBOT_HSEMOTION_MODEL", raising=False)
    why = open_backend("hsemotion")
    assert isinstance(why, str) and why.startswith("no emotion model: the hsemotion backend needs an HSEmotion")
    assert why.endswith("pass it with --emotion-model or set SINGINGBOT_HSEMOTION_MODEL")
    assert open_backend("facs").name == "facs-emfacs-blendshapes+RussellMehrabian1977-VA"


LABELS = np.array(["neutral"] * 30 + [e for e in EMOTIONS for _ in range(30)])


def _held_sad(shapes: dict[str, float]) -> RungReading:
    """30 neutral frames, then each emotion held 30 frames; only the 'sad' frames move (ARKit name -> weight)."""
    weights = np.zeros((len(LABELS), len(ARKIT_INDEX)))
    for name, value in shapes.items():
        weights[LABELS == "sad", ARKIT_INDEX[name]] = value
    return RungReading(weights, np.ones(len(LABELS), bool))


def test_robot_formability_takes_the_avatars_consensus_not_the_first_identity():
    from singingbot.metrics.emotion_benchmark import robot_formability
    from singingbot.metrics.emotion_ladder import Rung
    from singingbot.tracks import BlendshapeTrack

    n = len(LABELS)
    rung = Rung("expressions", BlendshapeTrack(np.zeros((n, 52)), np.zeros((n, 3)), FPS), LABELS, np.full(n, np.nan))
    sad = {"browInnerUp": 0.6, "mouthFrownLeft": 0.6, "mouthFrownRight": 0.6}
    misread = {"mouthShrugLower": 0.6}  # one identity's sadness read as a chin raise
    avatars = [{"expressions": _held_sad(misread)}, {"expressions": _held_sad(sad)}, {"expressions": _held_sad(sad)}]
    robot = {"expressions": _held_sad(sad)}
    report = robot_formability(robot, {"expressions": rung}, avatars)["expressions"]["sad"]
    assert report["aus_showing_on_avatar"] == [1, 15]  # shows on 2 of 3 identities; AU17 on 1 of 3 only
    assert report["formed"] and report["aus_not_showing_on_robot"] == []
    # a robot that forms only the misreading does not count as forming sadness
    report = robot_formability({"expressions": _held_sad(misread)}, {"expressions": rung}, avatars)["expressions"][
        "sad"
    ]
    assert not report["formed"] and report["aus_not_showing_on_robot"] == [1, 15]
