from dataclasses import replace

import numpy as np
import pytest

from singingbot.calibration import (
    CameraPerception,
    Reading,
    anchor_targets,
    calibrate,
    summarize_anchor_errors,
    write_report,
)
from singingbot.errors import NoFaceError
from singingbot.mapping import load_mapping_config
from singingbot.mapping.writer import write_mapping_config
from singingbot.motor_layout import default_layout
from singingbot.vocabulary import ARKIT_INDEX

J, LL, LR = (
    default_layout().motor_index["jaw_open"],
    default_layout().motor_index["lower_lip_depress_l"],
    default_layout().motor_index["lower_lip_depress_r"],
)


class LinearFace:
    """A face whose reading is a known function of the command: jaw reads at 0.6 gain, and the
    lower-lip motors leak into jawOpen (0.2) and mouthFunnel (0.5) - a side effect to avoid."""

    def __init__(self, face_at_rest: bool = True):
        self.calls = 0
        self.face_at_rest = face_at_rest

    def observe(self, command):
        self.calls += 1
        if not self.face_at_rest and command[J] < 0.01:
            return None
        w = np.zeros(52)
        lip = (command[LL] + command[LR]) / 2
        w[ARKIT_INDEX["jawOpen"]] = 0.6 * command[J] + 0.2 * lip
        w[ARKIT_INDEX["mouthFunnel"]] = 0.5 * lip
        return Reading(np.clip(w, 0, 1), np.zeros((8, 8, 3), np.uint8))


def test_targets_cover_every_anchor_and_move_only_semantic_motors():
    cfg = load_mapping_config()
    singles = anchor_targets(cfg, pair_sides=False)
    assert len(singles) == sum(len(f.function.intensities) for f in cfg.functions)
    targets = anchor_targets(cfg)
    covered = [(name, t.anchor) for t in targets for name in t.functions]
    assert sorted(covered) == sorted((f.name, k) for f in cfg.functions for k in range(len(f.function.intensities)))
    jaw = [t for t in targets if t.functions == ("jawOpen",)]
    assert [t.intensity for t in jaw] == [0.15, 0.5, 1.0]
    assert J in jaw[0].motors and default_layout().motor_index["brow_down_l"] not in jaw[0].motors
    assert jaw[1].start[J] == pytest.approx(0.55)


def test_left_right_pairs_are_calibrated_together_and_split_back():
    from singingbot.calibration.anchor_calibration import AnchorResult, apply_results

    cfg = load_mapping_config()
    (smile,) = [t for t in anchor_targets(cfg, functions=["mouthSmile"]) if t.anchor == 1]
    assert smile.key == "mouthSmile[L+R]@1" and smile.inputs == ("mouthSmileLeft", "mouthSmileRight")
    pull_l, pull_r = (
        default_layout().motor_index["mouth_corner_pull_l"],
        default_layout().motor_index["mouth_corner_pull_r"],
    )
    assert {pull_l, pull_r} <= set(smile.motors.tolist())
    assert smile.start[pull_l] == smile.start[pull_r] == pytest.approx(1.0)
    pose = {default_layout().motor_names[m]: 0.6 for m in smile.motors}
    result = AnchorResult(smile.key, smile.functions, 1, 1.0, 0.4, 0.7, 0.1, 0.1, {}, pose)
    out = {f.name: f.function for f in apply_results(cfg, [smile], [result]).functions}
    assert out["mouthSmileLeft"].deltas[1, pull_l] == pytest.approx(0.6 - cfg.rest[pull_l])
    assert out["mouthSmileLeft"].deltas[1, pull_r] == 0.0
    assert out["mouthSmileRight"].deltas[1, pull_r] == pytest.approx(0.6 - cfg.rest[pull_r])
    np.testing.assert_allclose(
        out["mouthSmileLeft"].deltas[0], next(f for f in cfg.functions if f.name == "mouthSmileLeft").function.deltas[0]
    )


def test_calibration_reaches_the_target_and_reduces_side_effects(tmp_path):
    cfg = load_mapping_config()
    face = LinearFace()
    calibrated, results = calibrate(cfg, face, tmp_path, budget=40, functions=["jawOpen"], quiet=True)
    by_key = {r.key: r for r in results}
    mid = by_key["jawOpen@0.5"]
    assert mid.achieved_before == pytest.approx(0.6 * 0.55 + 0.2 * 0.15, abs=1e-4)
    assert mid.error_after < 0.02 < mid.error_before
    assert mid.side_effect_after <= mid.side_effect_before
    # optimum: the jaw does all the work (0.6 x 0.833 = 0.5) and the leaking lips go to 0
    assert mid.pose_after["jaw_open"] == pytest.approx(0.5 / 0.6, abs=0.03)
    assert mid.pose_after["lower_lip_depress_l"] == mid.pose_after["lower_lip_depress_r"] < 0.05
    # jawOpen = 1.0 is out of reach (0.8 at most, and only with the lips' side effect): closer, not there.
    top = by_key["jawOpen@1"]
    assert top.achieved_before < top.achieved_after < 0.8
    s = summarize_anchor_errors(results)
    assert s["mae_after"] < s["mae_before"]
    # The calibrated anchor is in the returned config and survives a write/read round trip.
    jaw_fn = next(f for f in calibrated.functions if f.name == "jawOpen").function
    np.testing.assert_allclose(jaw_fn.intensities[:2], [0.15, 0.5])  # reached: unchanged
    assert jaw_fn.intensities[2] == pytest.approx(top.achieved_after)  # unreachable: moved to what it reads
    out = write_mapping_config(calibrated, tmp_path / "calibrated.yaml", "test")
    back = load_mapping_config(out)
    fn = next(f for f in back.functions if f.name == "jawOpen").function
    assert back.rest[J] + fn.deltas[1, J] == pytest.approx(mid.pose_after["jaw_open"], abs=1e-4)
    write_report(results, tmp_path / "report.md")
    assert "| jawOpen@0.5 | 0.50 |" in (tmp_path / "report.md").read_text()
    assert (tmp_path / "images" / "jawOpen@0.5_after.png").exists()


def test_calibration_resumes_without_searching_again(tmp_path):
    cfg = load_mapping_config()
    first = LinearFace()
    _, results = calibrate(cfg, first, tmp_path, budget=20, functions=["jawOpen"], quiet=True)
    again = LinearFace()
    _, resumed = calibrate(cfg, again, tmp_path, budget=20, functions=["jawOpen"], quiet=True)
    assert again.calls == 3  # only the rest pose is read again (3 readings to let a tracker settle)
    assert resumed == results
    assert first.calls > 3 * 3


def test_no_face_at_rest_is_a_clear_error(tmp_path):
    with pytest.raises(NoFaceError, match="calibration: no face found at the rest pose"):
        calibrate(load_mapping_config(), LinearFace(face_at_rest=False), tmp_path, quiet=True)


def test_camera_perception_moves_in_safe_steps_and_reads_the_camera():
    sent, slept = [], []

    class Robot:
        def send_action(self, command):
            sent.append(np.array(command))

    class Camera:
        def read(self):
            return np.full((4, 4, 3), 7, np.uint8)

    class Extractor:
        def __init__(self):
            self.stamps = []

        def detect(self, rgb, timestamp_ms):
            self.stamps.append(timestamp_ms)
            return type("Obs", (), {"weights": np.full(52, rgb[0, 0, 0] / 100)})()

    extractor = Extractor()
    cam = CameraPerception(Robot(), Camera(), extractor, settle_s=0.5, max_step=0.1, sleep=slept.append)
    first = cam.observe(np.zeros(32))
    target = np.zeros(32)
    target[J] = 0.35
    reading = cam.observe(target)
    assert reading.weights[0] == pytest.approx(0.07) and first is not None
    moves = np.array(sent[1:])
    assert len(moves) == 4 and np.all(np.abs(np.diff(np.vstack([np.zeros(32), moves]), axis=0)) <= 0.1 + 1e-12)
    np.testing.assert_allclose(moves[-1], target)
    assert slept.count(0.5) == 2 and extractor.stamps == sorted(set(extractor.stamps))


def test_compass_search_finds_a_bounded_quadratic_minimum():
    from singingbot.calibration.search import compass_search

    calls = []

    def cost(x):
        calls.append(x)
        return float((x[0] - 0.3) ** 2 + (x[1] - 1.4) ** 2)  # x[1]'s optimum lies outside [0, 1]

    x, fx = compass_search(cost, np.array([0.9, 0.2]), budget=200)
    np.testing.assert_allclose(x, [0.3, 1.0], atol=0.01)
    assert fx == pytest.approx(0.16, abs=1e-3)
    assert len(calls) <= 200 and all(np.all((c >= 0) & (c <= 1)) for c in calls)
    _, _ = compass_search(cost, np.array([0.9, 0.2]), budget=5)
    assert len(calls) <= 205


@pytest.mark.parametrize("delay", [0, 2, 5])
def test_half_rise_lag_of_delayed_steps_and_ramps(delay):
    from singingbot.calibration.latency import half_rise_lag

    commanded = np.tile(np.r_[np.zeros(20), np.ones(20)], 3)
    delayed = np.r_[np.zeros(delay), commanded[: len(commanded) - delay]]
    assert half_rise_lag(commanded, 0.1 + 0.6 * delayed) == pytest.approx(delay)
    # a 4-frame linear ramp after the delay reaches half-way 1.5 frames later than a step would
    ramp = np.convolve(delayed, np.ones(4) / 4)[: len(delayed)]
    assert half_rise_lag(commanded, ramp) == pytest.approx(delay + 1.5)
    # measured against a reference that ramps the same way, only the delay remains
    reference = np.convolve(commanded, np.ones(4) / 4)[: len(commanded)]
    assert half_rise_lag(commanded, ramp, reference) == pytest.approx(delay)


def test_write_latency_keeps_comments(tmp_path):
    from singingbot.calibration.latency import write_latency
    from singingbot.motor_layout import load_motor_layout
    from singingbot.paths import configs_dir

    path = tmp_path / "hobbs.yaml"
    path.write_text((configs_dir() / "hobbs.yaml").read_text())
    write_latency(path, {"jaw": 0.05, "lips": 0.0667})
    write_latency(path, {"jaw": 0.04, "lids": 0.02})
    robot = load_motor_layout(path)
    assert robot.latency_s == {"jaw": 0.04, "lids": 0.02}
    assert robot.motor_latency_s[default_layout().motor_index["jaw_open"]] == pytest.approx(0.04)
    assert robot.motor_latency_s[default_layout().motor_index["brow_down_l"]] == 0.0
    assert path.read_text().count("latency_s:") == 1 and "# Hobbs:" in path.read_text()


def test_compensation_advances_commands_and_keeps_them_safe():
    from dataclasses import replace

    from singingbot.mapping.latency import compensate_latency
    from singingbot.motor_layout import load_motor_layout
    from singingbot.tracks import MotorTrack

    robot = replace(load_motor_layout(), latency_s={"jaw": 0.1})
    values = np.tile(robot.rest, (60, 1))
    values[:, J] = np.clip((np.arange(60) - 20) * 0.05, 0, 1)  # ramp starting at frame 20
    out = compensate_latency(MotorTrack(values, 30.0), robot)
    np.testing.assert_allclose(out.values[10:40, J], values[13:43, J], atol=1e-9)  # 0.1 s = 3 frames earlier
    np.testing.assert_allclose(np.delete(out.values, J, axis=1), np.delete(values, J, axis=1))
    steps = np.abs(np.diff(np.vstack([robot.rest, out.values]), axis=0))
    assert np.all(steps <= robot.max_slew_per_s / 30.0 + 1e-9)
    assert compensate_latency(MotorTrack(values, 30.0), load_motor_layout()).values is not None


def test_reanchor_moves_only_partly_reachable_anchors():
    from singingbot.calibration.anchor_calibration import AnchorResult, reanchor

    cfg = load_mapping_config()
    targets = [t for t in anchor_targets(cfg, functions=["jawOpen", "mouthPucker"])]
    reads = {"jawOpen@0.15": 0.16, "jawOpen@0.5": 0.3, "jawOpen@1": 0.62, "mouthPucker@1": 0.2}
    results = [
        AnchorResult(t.key, t.functions, t.anchor, t.intensity, None, reads[t.key], None, None, {}, {}) for t in targets
    ]
    out = {f.name: f.function.intensities for f in reanchor(cfg, targets, results).functions}
    np.testing.assert_allclose(out["jawOpen"], [0.15, 0.3, 0.62])  # 0.3 >= half of 0.5: moved
    np.testing.assert_allclose(out["mouthPucker"], [1.0])  # 0.2 < half of 1.0: the face cannot show it, kept


def test_pairs_are_searched_symmetrically():
    from singingbot.calibration.search import mirrored_groups

    cfg = load_mapping_config()
    (blink,) = [t for t in anchor_targets(cfg, functions=["eyeBlink"]) if t.anchor == 0]
    groups = mirrored_groups(blink)
    assert len(groups) == 1 and sorted(blink.motors[groups[0]].tolist()) == [
        default_layout().motor_index["upper_lid_l"],
        default_layout().motor_index["upper_lid_r"],
    ]

    class Lids:
        """Each eye reads 0.5 * its lid command; the right lid reads weaker (0.4)."""

        def observe(self, command):
            w = np.zeros(52)
            w[ARKIT_INDEX["eyeBlinkLeft"]] = 0.5 * command[default_layout().motor_index["upper_lid_l"]]
            w[ARKIT_INDEX["eyeBlinkRight"]] = 0.4 * command[default_layout().motor_index["upper_lid_r"]]
            return Reading(w, np.zeros((4, 4, 3), np.uint8))

    _, results = calibrate(cfg, Lids(), tmp_dir(), budget=40, functions=["eyeBlink"], quiet=True)
    pose = results[0].pose_after
    assert pose["upper_lid_l"] == pytest.approx(pose["upper_lid_r"])  # moved together, no lopsided blink
    assert results[0].achieved_after == pytest.approx(0.4, abs=0.03)


def tmp_dir():
    import tempfile

    return tempfile.mkdtemp()


def test_midline_channels_move_mirrored_motors_together_and_one_sided_ones_do_not():
    from singingbot.calibration.search import mirrored_groups

    cfg = load_mapping_config()
    (jaw,) = [t for t in anchor_targets(cfg, functions=["jawOpen"]) if t.anchor == 1]
    groups = [[default_layout().motor_names[jaw.motors[i]] for i in g] for g in mirrored_groups(jaw)]
    assert ["lower_lip_depress_l", "lower_lip_depress_r"] in groups and ["jaw_open"] in groups
    (left,) = [t for t in anchor_targets(cfg, functions=["mouthSmileLeft"], pair_sides=False) if t.anchor == 1]
    assert all(len(g) == 1 for g in mirrored_groups(left))


class DeadZoneFace:
    """jawOpen reads 0 until the jaw passes 0.6, then rises linearly to 1 at jaw 1: a hand-made lower
    anchor below the dead zone gives the compass search nothing to follow."""

    def observe(self, command):
        w = np.zeros(52)
        w[ARKIT_INDEX["jawOpen"]] = max(0.0, (command[J] - 0.6) / 0.4)
        return Reading(w, np.zeros((8, 8, 3), np.uint8))


def test_a_flat_start_is_replaced_by_the_strongest_pose_scaled_down():
    from singingbot.calibration.search import search_anchor
    from singingbot.calibration.targets import AnchorTarget

    cfg = load_mapping_config()
    (mid,) = [t for t in anchor_targets(cfg, functions=["jawOpen"]) if t.anchor == 1]
    assert mid.alternatives[0][J] == pytest.approx(cfg.rest[J] + 0.5 * (1.0 - cfg.rest[J]))
    flat, scaled = cfg.rest.copy(), cfg.rest.copy()
    flat[J], scaled[J] = 0.0, 0.75  # 0.0 +- 0.25 reads nothing: the compass search alone never moves
    jaw_only = AnchorTarget(("jawOpen",), ("jawOpen",), 1, 0.5, np.array([J]), (("jawOpen",),), flat)
    _, stuck = search_anchor(DeadZoneFace(), jaw_only, np.zeros(52), budget=30)
    assert stuck.achieved == 0.0
    before, after = search_anchor(DeadZoneFace(), replace(jaw_only, alternatives=(scaled,)), np.zeros(52), budget=30)
    assert before.achieved == 0.0
    assert after.command[J] == pytest.approx(0.8, abs=0.01) and after.achieved == pytest.approx(0.5, abs=0.03)


def test_the_motor_an_anchor_moves_most_is_searched_first():
    from singingbot.calibration.search import search_anchor

    cfg = load_mapping_config()
    (top,) = [t for t in anchor_targets(cfg, functions=["jawOpen"]) if t.anchor == 2]
    seen = []

    class Recorder(LinearFace):
        def observe(self, command):
            seen.append(command.copy())
            return super().observe(command)

    search_anchor(Recorder(), top, np.zeros(52), budget=4)
    # seen[0] and seen[1]: the start pose (read as "before", then as the search's origin; the top anchor has
    # no scaled alternative); seen[2]: the first step
    np.testing.assert_array_equal(seen[0], seen[1])
    first_step = seen[2] - seen[0]
    assert np.flatnonzero(np.abs(first_step) > 1e-9).tolist() == [J]


def test_an_unknown_function_name_is_a_clear_error():
    from singingbot.errors import ConfigError

    cfg = load_mapping_config()
    with pytest.raises(
        ConfigError, match=r"bs2action\.yaml: no mapping function 'mouthSmil' \(did you mean 'mouthSmile'\?\)$"
    ):
        anchor_targets(cfg, functions=["mouthSmil"])
    assert {t.functions for t in anchor_targets(cfg, functions=["mouthSmile"])} == {
        ("mouthSmileLeft", "mouthSmileRight")
    }


def test_resume_is_said_and_other_settings_are_refused(tmp_path, capsys):
    """A rerun with another --budget/--size must not reuse the old anchors silently."""
    from singingbot.errors import ConfigError

    cfg = load_mapping_config()
    calibrate(cfg, LinearFace(), tmp_path, budget=20, functions=["jawOpen"], settings={"size": 256, "settle": 0.4})
    capsys.readouterr()
    again = LinearFace()
    _, resumed = calibrate(
        cfg, again, tmp_path, budget=20, functions=["jawOpen"], settings={"size": 256, "settle": 0.4}
    )
    assert capsys.readouterr().err.splitlines()[0] == f"calibrate: resuming 3 of 3 anchors from {tmp_path}"
    assert again.calls == 3 and len(resumed) == 3
    for budget, size, differs in ((10, 256, "--budget 20; this run has --budget 10"),
                                  (20, 128, "--size 256; this run has --size 128")):  # fmt: skip
        face = LinearFace()
        with pytest.raises(ConfigError) as err:
            calibrate(cfg, face, tmp_path, budget=budget, functions=["jawOpen"], settings={"size": size, "settle": 0.4})
        assert str(err.value) == (
            f"{tmp_path}: its 3 calibrated anchor(s) were made with {differs}; rerun with those settings to "
            f"resume, or delete {tmp_path} (or pass another --work-dir) to start over"
        )
        assert face.calls == 0  # refused before any reading
    # another mapping (one anchor pose changed) is another calibration too
    jaw = next(f for f in cfg.functions if f.name == "jawOpen")
    deltas = jaw.function.deltas.copy()
    deltas[0, J] += 0.05
    other = replace(
        cfg,
        functions=tuple(
            replace(f, function=replace(f.function, deltas=deltas)) if f.name == "jawOpen" else f for f in cfg.functions
        ),
    )
    with pytest.raises(ConfigError, match=r"made with --config \(mapping [0-9a-f]{12}\); this run has --config"):
        calibrate(other, LinearFace(), tmp_path, budget=20, functions=["jawOpen"], quiet=True)


def test_an_unreadable_state_file_is_named(tmp_path):
    from singingbot.calibration.anchor_calibration import STATE_FILE
    from singingbot.errors import ConfigError

    (tmp_path / STATE_FILE).write_text("{not json")
    with pytest.raises(ConfigError, match=r"calibration_state.json: not a readable calibration state \(.*\); delete"):
        calibrate(load_mapping_config(), LinearFace(), tmp_path, quiet=True)


def test_calibrate_command_resumes_and_refuses_another_size(tmp_path, capsys, monkeypatch):
    """``singingbot calibrate`` end to end with the sim and extractor replaced by LinearFace."""
    pytest.importorskip("mujoco")
    import singingbot.calibration.perception as perception
    import singingbot.robots.backends.sim as sim_backend
    import singingbot.sources.face_extractor as face_extractor
    from singingbot.cli import main

    class NoSim:
        def __init__(self, size=256, **_):
            self.size = size

        def connect(self):
            pass

        def disconnect(self):
            pass

    class NoExtractor:
        def __enter__(self):
            return self

        def __exit__(self, *_):
            return None

    from singingbot.robots.backend import RobotBackend

    no_sim = RobotBackend(sim_backend.SimHeadConfig, lambda config: NoSim(size=config.size))
    monkeypatch.setattr(sim_backend, "PLUGIN", no_sim)  # the factory's "sim"
    monkeypatch.setattr(face_extractor, "FaceExtractor", NoExtractor)
    monkeypatch.setattr(perception, "SimPerception", lambda *_, **__: LinearFace())
    out = tmp_path / "cal.yaml"
    argv = ["calibrate", "-o", str(out), "--only", "jawOpen", "--budget", "20"]
    assert main(argv + ["--quiet"]) == 0 and out.exists()
    work = tmp_path / "cal.d"
    assert main(argv) == 0
    assert capsys.readouterr().err.splitlines()[0] == f"calibrate: resuming 3 of 3 anchors from {work}"
    assert main(argv + ["--size", "128"]) == 2
    assert capsys.readouterr().err == (
        f"singingbot calibrate: error: {work}: its 3 calibrated anchor(s) were made with --size 256; this run has "
        f"--size 128; rerun with those settings to resume, or delete {work} (or pass another --work-dir) to start over\n"
    )
