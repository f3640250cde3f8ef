"""Two heads in one process: the motor layout is data each track, mapping and robot carries, never a global.

A second robot YAML with 3 motors (other names, other limits) is loaded next to Hobbs (32); tracks, mappings,
the clip + slew rule, song fitting, latency compensation and motor CSVs keep each head's own columns.
"""

import subprocess
import sys

import numpy as np
import pytest
import yaml

from singingbot.baselines import baseline_class
from singingbot.baselines.saved_model import load_baseline
from singingbot.dataset.pairs import PairedData, load_pairs, save_pairs
from singingbot.errors import ConfigError, InvalidTrackError, TrackFormatError
from singingbot.mapping import load_mapping_config
from singingbot.mapping.bs2action import BS2Action
from singingbot.mapping.latency import compensate_latency
from singingbot.mapping.slew import safe_commands
from singingbot.motor_layout import default_layout, load_motor_layout
from singingbot.sim.song_fit import fit_to_song
from singingbot.sim.tracking import tracking_report
from singingbot.tracks import BlendshapeTrack, MotorTrack, read_motor_csv, write_motor_csv
from singingbot.tracks.csv_io import motor_columns
from singingbot.vocabulary import ARKIT_INDEX, ARKIT_NAMES

FPS = 30.0
MINI = {
    "name": "mini",
    "slew_safety": 1.0,
    "latency_s": {"jaw": 0.1},
    "motors": [
        {"name": "mandible", "group": "face", "side": "center", "rest": 0.1, "range_deg": [0, 30],
         "max_speed_deg_s": 90, "servo_class": "jaw", "latency_group": "jaw"},
        {"name": "grin", "group": "face", "side": "center", "rest": 0.0, "range_deg": [0, 60],
         "max_speed_deg_s": 600, "servo_class": "lips", "latency_group": "lips"},
        {"name": "pan", "group": "neck", "side": "center", "rest": 0.5, "range_deg": [-45, 45],
         "max_speed_deg_s": 180, "servo_class": "neck", "latency_group": "neck"},
    ],
}  # fmt: skip


@pytest.fixture
def mini(tmp_path):
    path = tmp_path / "mini.yaml"
    path.write_text(yaml.safe_dump(MINI))
    return load_motor_layout(path, expect=())


@pytest.fixture
def mini_mapping(tmp_path, mini):
    """jawOpen -> mandible (1.0 at full), mouthSmile pair -> grin, head yaw -> pan; the rest excluded."""
    doc = {
        "robot": "mini.yaml",
        "units": "normalized",
        "blendshapes": {"jawOpen": [{"intensity": 1.0, "pose": {"mandible": 1.0}}]},
        "merged": {
            "smile": {
                "inputs": ["mouthSmileLeft", "mouthSmileRight"],
                "anchors": [{"intensity": 1.0, "pose": {"grin": 0.8}}],
            }
        },
        "excluded": {n: "not on this head" for n in ARKIT_NAMES if n not in ("jawOpen", "mouthSmileLeft", "mouthSmileRight")},
        "neck": {"pan": {"source": "head_yaw", "scale": 1.0, "limits": [0.0, 1.0]}},
    }  # fmt: skip
    path = tmp_path / "mini_mapping.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def _blendshapes(n: int = 60) -> BlendshapeTrack:
    weights = np.zeros((n, len(ARKIT_NAMES)))
    weights[:, ARKIT_INDEX["jawOpen"]] = np.where(np.arange(n) >= 10, 1.0, 0.0)  # a step: the slew limit shows
    weights[:, ARKIT_INDEX["mouthSmileLeft"]] = 0.5
    weights[:, ARKIT_INDEX["mouthSmileRight"]] = 0.5
    return BlendshapeTrack(weights, np.zeros((n, 3)), FPS)


def test_the_default_layout_is_not_read_at_import():
    code = (
        "import singingbot.motor_layout as m, singingbot.tracks, singingbot.mapping, singingbot.robots.factory;"
        "print(m.default_layout.cache_info().currsize)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "0"


def test_two_layouts_side_by_side(mini):
    hobbs = default_layout()
    assert (hobbs.n_motors, mini.n_motors) == (32, 3)
    assert mini.motor_names == ("mandible", "grin", "pan") and mini.neck_motors == ("pan",)
    assert mini.max_slew_per_s == pytest.approx([3.0, 10.0, 2.0])  # deg/s over range
    assert "jaw_open" in hobbs.motor_index and "jaw_open" not in mini.motor_index


def test_tracks_keep_their_own_layout(mini):
    hobbs_track = MotorTrack(np.full((5, 32), 0.5), FPS)
    mini_track = MotorTrack(np.full((5, 3), 0.25), FPS, layout=mini)
    assert hobbs_track.layout is default_layout() and mini_track.layout is mini
    assert mini_track.motor("grin").tolist() == [0.25] * 5
    assert mini_track.resampled(60.0).layout is mini
    with pytest.raises(InvalidTrackError, match=r"expected shape \(T, 32\), got \(5, 3\)"):
        MotorTrack(np.full((5, 3), 0.25), FPS)  # no layout: the default head's 32 columns
    with pytest.raises(InvalidTrackError, match="column 'pan' is outside"):
        MotorTrack(np.array([[0.1, 0.2, 1.5]]), FPS, layout=mini)


def test_each_head_maps_with_its_own_mapping(mini, mini_mapping):
    blend = _blendshapes()
    hobbs_motors = BS2Action(load_mapping_config()).map(blend)
    mapper = BS2Action(load_mapping_config(mini_mapping, layout=mini))
    mini_motors = mapper.map(blend)
    assert hobbs_motors.values.shape == (60, 32) and hobbs_motors.layout.motor_names == default_layout().motor_names
    assert mini_motors.values.shape == (60, 3) and mini_motors.layout is mini
    jaw = mini_motors.motor("mandible")
    # rest 0.1 until the step at frame 10, then up at 3.0 / 30 = 0.1 per frame (the slew limit) to 1.0
    assert jaw[:10] == pytest.approx(0.1)
    assert jaw[10:14] == pytest.approx([0.2, 0.3, 0.4, 0.5])
    assert jaw[19:] == pytest.approx(1.0)
    # the smile pair's mean 0.5 -> half of the 0.8 anchor, 0.4; from rest 0 at most 10/30 in the first frame
    assert mini_motors.motor("grin")[0] == pytest.approx(1 / 3) and mini_motors.motor("grin")[1:] == pytest.approx(0.4)
    assert mini_motors.motor("pan") == pytest.approx(0.5)


def test_the_mapping_reads_its_robot_key_by_default(mini_mapping, mini):
    config = load_mapping_config(mini_mapping, layout=mini)
    assert config.robot.motor_names == mini.motor_names and config.rest.tolist() == [0.1, 0.0, 0.5]


def test_clip_and_slew_use_each_heads_limits(mini):
    raw = np.array([[1.4, -0.2, 0.5], [1.4, 1.0, 0.5]])
    mini_safe = safe_commands(raw, FPS, mini.max_slew_per_s, mini.rest)
    np.testing.assert_allclose(mini_safe, [[0.2, 0.0, 0.5], [0.3, 1.0 / 3, 0.5]], atol=1e-12)
    hobbs = default_layout()
    hobbs_safe = safe_commands(np.ones((2, 32)), FPS, hobbs.max_slew_per_s, hobbs.rest)
    assert hobbs_safe.shape == (2, 32) and np.all(np.diff(hobbs_safe, axis=0) <= hobbs.max_slew_per_s / FPS + 1e-12)


def test_song_fit_and_latency_follow_the_track(mini):
    track = MotorTrack(np.tile([1.0, 1.0, 0.5], (30, 1)), FPS, layout=mini)
    fitted, note = fit_to_song(track, 2.0)
    assert note is not None and fitted.layout is mini and fitted.values.shape == (60, 3)
    assert fitted.values[-1] == pytest.approx(mini.rest)  # eased to this head's rest pose
    shifted = compensate_latency(track, mini)
    assert shifted.layout is mini and shifted.metadata["latency_compensated_s"] == {"jaw": 0.1}


def test_motor_csvs_of_both_heads_in_one_process(tmp_path, mini):
    hobbs_track = MotorTrack(np.linspace(0, 1, 32)[None].repeat(4, axis=0), FPS)
    mini_track = MotorTrack(np.array([[0.1, 0.2, 0.3]] * 4), FPS, layout=mini)
    write_motor_csv(hobbs_track, tmp_path / "hobbs.csv")
    write_motor_csv(mini_track, tmp_path / "mini.csv")
    assert (tmp_path / "mini.csv").read_text().splitlines()[0] == "time,mandible,grin,pan"
    assert (tmp_path / "hobbs.csv").read_text().splitlines()[0] == ",".join(motor_columns())
    back_mini = read_motor_csv(tmp_path / "mini.csv", layout=mini, quiet=True)
    back_hobbs = read_motor_csv(tmp_path / "hobbs.csv", quiet=True)
    assert back_mini.layout is mini
    np.testing.assert_allclose(back_mini.values, mini_track.values, atol=1e-6)  # 6 decimals in the file
    np.testing.assert_allclose(back_hobbs.values, hobbs_track.values, atol=1e-6)
    with pytest.raises(TrackFormatError, match="missing column"):
        read_motor_csv(tmp_path / "mini.csv", quiet=True)  # read as Hobbs: its 32 columns are not there
    with pytest.raises(TrackFormatError, match="unexpected column"):
        read_motor_csv(tmp_path / "hobbs.csv", layout=mini, quiet=True)


def test_reports_and_robots_name_their_own_motors(mini):

    command = np.tile(np.linspace(0, 1, 20)[:, None], (1, 3))
    report = tracking_report(command, command * 0.5, np.zeros_like(command, bool), motor_names=mini.motor_names)
    lines = report.format().splitlines()
    assert "(mandible)" in lines[0]  # equal errors: the first column is the worst
    assert [line.split()[0] for line in lines[2:]] == ["mandible", "grin", "pan"]

    from robot_stubs import NullRobot

    assert list(NullRobot(layout=mini).action_features) == ["mandible", "grin", "pan"]
    assert list(NullRobot().action_features) == list(default_layout().motor_names)


def test_the_sim_names_what_its_model_lacks_for_another_layout(mini):
    pytest.importorskip("mujoco")
    from singingbot.errors import MissingResourceError
    from singingbot.sim.hobbs import SimHobbs

    with pytest.raises(MissingResourceError, match="model lacks actuators mandible, grin, pan"):
        SimHobbs(render=False, layout=mini).connect()


def test_two_simulated_heads_in_one_process(tmp_path):
    """Hobbs and a variant whose jaw servo has half the horn range, built and stepped side by side."""
    pytest.importorskip("mujoco")
    from layout_variants import hobbs_variant

    from singingbot.sim.hobbs import SimHobbs
    from singingbot.sim.model.build import write_model

    def short_jaw(doc: dict) -> None:
        for motor in doc["motors"]:
            if motor["name"] == "jaw_open":
                motor["range_deg"] = [0, 45]
        doc.pop("maestro", None)

    variant_yaml = hobbs_variant(tmp_path, short_jaw, name="hobbs_short_jaw.yaml")
    variant_scene = write_model(tmp_path / "short_jaw", layout_file=variant_yaml)

    hobbs = SimHobbs(render=False)
    short = SimHobbs(render=False, model_path=variant_scene, layout_file=variant_yaml)
    with hobbs, short:
        assert hobbs.layout.motor("jaw_open").range_deg == (0.0, 90.0)
        assert short.layout.motor("jaw_open").range_deg == (0.0, 45.0)
        lengths = []
        for sim in (hobbs, short):
            cmd = sim.layout.rest.copy()
            cmd[sim.layout.motor_index["jaw_open"]] = 1.0
            sim.settle(cmd, seconds=1.0)
            act = sim.model.actuator("jaw_open").id
            lengths.append(float(sim.data.actuator_length[act]))
            assert sim.warnings() == {}
    # the same full command turns the short-range horn half as far (radians at the servo)
    assert lengths[1] == pytest.approx(lengths[0] / 2, rel=0.05)
    assert lengths[0] == pytest.approx(np.radians(90), rel=0.05)


def _mini_pairs(mini, n: int = 40) -> PairedData:
    rng = np.random.default_rng(0)
    motors = rng.uniform(0.0, 1.0, size=(n, mini.n_motors))
    weights = np.zeros((n, len(ARKIT_NAMES)))
    weights[:, ARKIT_INDEX["jawOpen"]] = motors[:, 0]  # mandible follows jawOpen exactly
    return PairedData(motors, weights, np.zeros((n, 3)), np.ones(n, bool), np.ones(n), layout=mini)


def test_paired_data_keep_their_heads_columns(tmp_path, mini):
    data = _mini_pairs(mini)
    save_pairs(data, tmp_path / "mini_pairs.npz")
    back = load_pairs(tmp_path / "mini_pairs.npz", layout=mini)
    assert back.layout.motor_names == ("mandible", "grin", "pan")
    np.testing.assert_array_equal(back.motors, data.motors)
    assert PairedData.concatenate([back, back]).layout is mini
    with pytest.raises(TrackFormatError) as err:
        load_pairs(tmp_path / "mini_pairs.npz")
    assert str(err.value) == (
        f"{tmp_path / 'mini_pairs.npz'}: the pairs are for a head with motors mandible, grin, pan (3), not this "
        "layout's brow_inner_up_l, brow_inner_up_r, brow_outer_up_l ... (32); load them with that head's layout"
    )


@pytest.mark.parametrize("kind", ["rt", "nnr", "zhu"])
def test_a_baseline_drives_the_head_it_was_trained_on(tmp_path, mini, kind):
    options = {"epochs": 5} if kind == "zhu" else {}
    model = baseline_class(kind)(**options)
    report = model.fit(_mini_pairs(mini))
    if kind == "zhu":
        assert sorted(report["val_rmse_per_motor"]) == ["grin", "mandible", "pan"]
    track = model.map(_blendshapes(), smooth=False)
    assert track.layout is mini and track.values.shape == (60, 3)
    # the mini head's own slew limit: mandible 90 deg/s over 30 deg of range = 3 per second, 0.1 a frame at 30 fps
    assert np.abs(np.diff(track.values[:, 0])).max() <= 0.1 + 1e-9
    path = model.save(tmp_path / f"{kind}.npz")
    again = load_baseline(path, layout=mini)
    np.testing.assert_array_equal(again.map(_blendshapes(), smooth=False).values, track.values)
    with pytest.raises(ConfigError) as err:
        load_baseline(path)
    assert str(err.value) == (
        f"{path}: the model drives a head with 3 motors (mandible, grin, pan ...), not this layout's 32 "
        "(brow_inner_up_l, brow_inner_up_r, brow_outer_up_l ...); load it with that head's layout"
    )
