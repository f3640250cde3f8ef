import textwrap
from pathlib import Path

import numpy as np
import pytest

from singingbot.cli import main
from singingbot.errors import ConfigError
from singingbot.mapping import BS2Action, PiecewiseLinear, limit_slew, load_mapping, load_mapping_config
from singingbot.motor_layout import default_layout, load_motor_layout
from singingbot.paths import configs_dir
from singingbot.tracks import BlendshapeTrack, read_motor_csv, write_blendshape_csv
from singingbot.vocabulary import ARKIT_INDEX, ARKIT_NAMES

ROBOT = configs_dir() / "hobbs.yaml"


def write_config(tmp_path: Path, body: str, cover_rest: bool = True) -> Path:
    """A small mapping config; every ARKit name not used in ``body`` is excluded."""
    text = textwrap.dedent(body)
    if cover_rest:
        used = {n for n in ARKIT_NAMES if n in text}
        text += "\nexcluded:\n" + "".join(f"  {n}: test\n" for n in ARKIT_NAMES if n not in used)
    path = tmp_path / "map.yaml"
    path.write_text(f"robot: {ROBOT}\n" + text)
    return path


def track_of(**channels) -> BlendshapeTrack:
    n = len(next(iter(channels.values())))
    w = np.zeros((n, 52))
    for name, values in channels.items():
        w[:, ARKIT_INDEX[name]] = values
    return BlendshapeTrack(w, np.zeros((n, 3)), 30.0)


SPARSE_FPS = 0.01  # frames 100 s apart: the slew limit never binds in analytic tests


def slow(track: BlendshapeTrack) -> BlendshapeTrack:
    return BlendshapeTrack(track.weights, track.head_pose, SPARSE_FPS)


def test_one_segment_anchor_is_linear_from_rest(tmp_path):
    cfg = write_config(
        tmp_path,
        """
        blendshapes:
          browDownLeft:
            - {intensity: 1.0, pose: {brow_down_l: 0.8}}
        """,
    )
    m = load_mapping(cfg).map(slow(track_of(browDownLeft=[0.0, 0.25, 0.5, 1.0])))
    np.testing.assert_allclose(m.motor("brow_down_l"), [0.0, 0.2, 0.4, 0.8], atol=1e-12)
    others = np.delete(m.values, default_layout().motor_index["brow_down_l"], axis=1)
    np.testing.assert_allclose(
        others,
        np.delete(load_motor_layout().rest[None].repeat(4, 0), default_layout().motor_index["brow_down_l"], axis=1),
    )


def test_multi_segment_anchors_follow_eq3(tmp_path):
    cfg = write_config(
        tmp_path,
        """
        blendshapes:
          jawOpen:
            - {intensity: 0.2, pose: {jaw_open: 0.5}}
            - {intensity: 0.6, pose: {jaw_open: 0.7, lower_lip_depress_l: 0.4}}
        """,
    )
    beta = np.array([0.0, 0.1, 0.2, 0.4, 0.6, 0.9, 1.0])
    m = load_mapping(cfg).map(slow(track_of(jawOpen=beta)))
    np.testing.assert_allclose(m.motor("jaw_open"), [0.0, 0.25, 0.5, 0.6, 0.7, 0.7, 0.7], atol=1e-12)
    np.testing.assert_allclose(m.motor("lower_lip_depress_l"), [0, 0, 0, 0.2, 0.4, 0.4, 0.4], atol=1e-12)
    fn = load_mapping_config(cfg).functions[0].function
    w, c = fn.segments()
    j = default_layout().motor_index["jaw_open"]
    np.testing.assert_allclose(w[:, j], [2.5, 0.5])
    np.testing.assert_allclose(c[:, j], [0.0, 0.4])
    for b in beta[beta < 0.6]:  # Eq. 3 directly: w_k * beta + c_k on the segment holding beta
        k = int(np.searchsorted(fn.knots, b, side="right") - 1)
        assert fn(np.array([b]))[0, j] == pytest.approx(w[k, j] * b + c[k, j])


def test_symmetric_pair_is_averaged_exclusions_contribute_nothing_and_sum_clips(tmp_path):
    cfg = write_config(
        tmp_path,
        """
        blendshapes:
          mouthSmileLeft:
            - {intensity: 1.0, pose: {mouth_corner_pull_l: 0.7}}
          mouthDimpleLeft:
            - {intensity: 1.0, pose: {mouth_corner_pull_l: 0.6}}
        merged:
          noseSneer:
            inputs: [noseSneerLeft, noseSneerRight]
            anchors:
              - {intensity: 1.0, pose: {nose_sneer: 1.0}}
        """,
    )
    mapper = load_mapping(cfg)
    m = mapper.map(
        slow(
            track_of(
                noseSneerLeft=[1.0, 0.6],
                noseSneerRight=[0.0, 0.2],
                cheekPuff=[1.0, 1.0],
                mouthSmileLeft=[1.0, 0.5],
                mouthDimpleLeft=[1.0, 0.0],
            )
        )
    )
    np.testing.assert_allclose(m.motor("nose_sneer"), [0.5, 0.4])
    np.testing.assert_allclose(m.motor("mouth_corner_pull_l"), [1.0, 0.35])  # 0.7 + 0.6 clipped to 1
    assert "cheekPuff" in mapper.config.excluded
    rest = load_motor_layout().rest
    untouched = [
        i for i, n in enumerate(default_layout().motor_index) if n not in ("nose_sneer", "mouth_corner_pull_l")
    ]
    np.testing.assert_allclose(m.values[:, untouched], np.tile(rest[untouched], (2, 1)))


def test_neck_is_linear_with_limits(tmp_path):
    cfg = write_config(
        tmp_path,
        """
        neck:
          neck_yaw: {source: head_yaw, scale: 1.0, limits: [0.2, 0.8]}
        """,
    )
    yaw = np.radians([0.0, 12.0, -24.0, 90.0])
    track = BlendshapeTrack(np.zeros((4, 52)), np.c_[np.zeros(4), yaw, np.zeros(4)], SPARSE_FPS)
    m = load_mapping(cfg).map(track)
    # neck_yaw spans 120 degrees: 12 degrees of head yaw -> 0.1 of the range
    np.testing.assert_allclose(m.motor("neck_yaw"), [0.5, 0.6, 0.3, 0.8], atol=1e-12)


def test_slew_limit_analytic_ramp_and_catch_up():
    target = np.r_[np.zeros(2), np.ones(20), np.full(5, 0.95)][:, None]
    out = limit_slew(target, fps=10.0, max_slew_per_s=np.array([1.0]), start=np.array([0.0]))[:, 0]
    np.testing.assert_allclose(out[:12], [0, 0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0])
    np.testing.assert_allclose(out[12:22], 1.0)
    np.testing.assert_allclose(out[22:], 0.95)  # a small step after catching up passes unchanged
    first = limit_slew(np.array([[1.0]]), 10.0, np.array([2.0]), np.array([0.0]))
    assert first[0, 0] == pytest.approx(0.2)  # the head starts at rest, one frame before frame 0


def test_slew_limit_holds_on_random_commands():
    rng = np.random.default_rng(0)
    values = rng.random((500, 32))
    robot = load_motor_layout()
    out = limit_slew(values, 30.0, robot.max_slew_per_s, robot.rest)
    step = robot.max_slew_per_s / 30.0
    assert np.all(np.abs(np.diff(np.vstack([robot.rest, out]), axis=0)) <= step + 1e-9)
    assert out.min() >= 0 and out.max() <= 1


def test_shipped_config_covers_every_arkit_channel():
    cfg = load_mapping_config()
    mapped = {n for f in cfg.functions for n in f.inputs}
    assert mapped | set(cfg.excluded) == set(ARKIT_NAMES)
    assert not mapped & set(cfg.excluded)
    assert {"cheekPuff", "tongueOut"} <= set(cfg.excluded)
    assert any(f.inputs == ("noseSneerLeft", "noseSneerRight") for f in cfg.functions)
    assert cfg.rest[default_layout().motor_index["upper_lid_l"]] == pytest.approx(0.2)  # the robot config's rest pose


def test_jaw_ramp_through_the_cli(tmp_path, capsys):
    n = 90
    w = np.zeros((n, 52))
    w[:, ARKIT_INDEX["jawOpen"]] = np.linspace(0, 1, n)
    write_blendshape_csv(BlendshapeTrack(w, np.zeros((n, 3)), 30.0), tmp_path / "ramp.csv")
    assert main(["map", str(tmp_path / "ramp.csv"), "-o", str(tmp_path / "motors.csv"), "--quiet"]) == 0
    motors = read_motor_csv(tmp_path / "motors.csv")
    jaw = motors.motor("jaw_open")
    robot = load_motor_layout()
    assert jaw[0] == pytest.approx(robot.motor("jaw_open").rest, abs=0.01)
    assert np.all(np.diff(jaw) >= -1e-6) and jaw[-1] > 0.95
    assert motors.values.min() >= 0 and motors.values.max() <= 1
    steps = np.abs(np.diff(motors.values, axis=0))
    assert np.all(steps <= robot.max_slew_per_s / 30.0 + 2e-6)  # 6-decimal CSV rounding


def test_mapper_is_vectorized_and_deterministic():
    rng = np.random.default_rng(3)
    track = BlendshapeTrack(rng.random((200, 52)), rng.normal(0, 0.2, (200, 3)), 30.0)
    mapper = load_mapping()
    a, b = mapper.map(track), mapper.map(track)
    np.testing.assert_array_equal(a.values, b.values)
    single = BS2Action(mapper.config).unlimited(BlendshapeTrack(track.weights[7:8], track.head_pose[7:8], 30.0))
    np.testing.assert_allclose(mapper.unlimited(track)[7], single[0])


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("blendshapes: [oops\n", "malformed YAML at line 3, column 1: expected ',' or ']'"),
        (
            "blendshapes:\n  jawOpne:\n    - {intensity: 1.0, pose: {jaw_open: 1.0}}\n",
            "key 'blendshapes.jawOpne': unknown blendshape 'jawOpne' (did you mean 'jawOpen'?)",
        ),
        (
            "blendshapes:\n  jawOpen:\n    - {intensity: 1.0, pose: {jaw_opn: 1.0}}\n",
            "key 'blendshapes.jawOpen[0].pose.jaw_opn': unknown motor (did you mean 'jaw_open'?)",
        ),
        (
            "blendshapes:\n  jawOpen:\n    - {intensity: 0.6, pose: {jaw_open: 0.5}}\n    - {intensity: 0.4, pose: {jaw_open: 1.0}}\n",
            "key 'blendshapes.jawOpen[1].intensity': anchor intensities must increase, got 0.4 after 0.6",
        ),
        (
            "blendshapes:\n  jawOpen:\n    - {intensity: 1.0, pose: {jaw_open: 1.3}}\n",
            "key 'blendshapes.jawOpen[0].pose.jaw_open': 1.3 is outside the normalized range [0, 1]",
        ),
        (
            "units: degrees\nblendshapes:\n  jawOpen:\n    - {intensity: 1.0, pose: {jaw_open: 120}}\n",
            "key 'blendshapes.jawOpen[0].pose.jaw_open': 120.0 degrees is outside the motor range [0, 90]",
        ),
        (
            "blendshapes:\n  jawOpen:\n    - {intensity: 0, pose: {jaw_open: 0.1}}\n",
            "key 'blendshapes.jawOpen[0].intensity': expected a value in (0, 1], got 0.0",
        ),
        (
            "neck:\n  neck_yaw: {source: head_spin}\n",
            "key 'neck.neck_yaw.source': expected one of head_pitch, head_yaw, head_roll, got 'head_spin'",
        ),
    ],
)
def test_config_errors_name_file_and_key(tmp_path, body, message):
    cfg = write_config(tmp_path, body, cover_rest="oops" not in body)
    with pytest.raises(ConfigError) as err:
        load_mapping_config(cfg)
    assert str(err.value).startswith(f"{cfg}: ")
    assert message in str(err.value)


def test_coverage_errors(tmp_path):
    cfg = write_config(tmp_path, "excluded:\n  cheekPuff: x\n", cover_rest=False)
    with pytest.raises(ConfigError, match="blendshape\\(s\\) eyeBlinkLeft, .* not covered"):
        load_mapping_config(cfg)
    cfg = write_config(
        tmp_path,
        """
        blendshapes:
          cheekPuff:
            - {intensity: 1.0, pose: {nose_sneer: 1}}
        merged:
          puff:
            inputs: [cheekPuff, tongueOut]
            anchors:
              - {intensity: 1.0, pose: {nose_sneer: 1}}
        """,
    )
    with pytest.raises(
        ConfigError, match="key 'merged.puff': blendshape 'cheekPuff' is already covered by 'blendshapes.cheekPuff'"
    ):
        load_mapping_config(cfg)


def test_pose_file_in_degrees(tmp_path):
    (tmp_path / "pose.yaml").write_text("units: degrees\nservos:\n  jaw_open: 45\n")
    cfg = write_config(tmp_path, "blendshapes:\n  jawOpen:\n    - {intensity: 1.0, pose: pose.yaml}\n")
    m = load_mapping(cfg).map(slow(track_of(jawOpen=[1.0])))
    assert m.motor("jaw_open")[0] == pytest.approx(0.5)
    (tmp_path / "pose.yaml").write_text("units: degrees\nservos:\n  jaw_open: -5\n")
    with pytest.raises(
        ConfigError, match=r"pose.yaml: key 'servos.jaw_open': -5.0 degrees is outside the motor range \[0, 90\]"
    ):
        load_mapping_config(cfg)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("time,jawOpen\n0,0.5\n", "missing column(s) eyeBlinkLeft"),
        ("", "empty file; expected a header row and at least one data row"),
    ],
)
def test_cli_bad_csv_gives_exit_2_and_one_line(tmp_path, capsys, content, message):
    (tmp_path / "bad.csv").write_text(content)
    code = main(["map", str(tmp_path / "bad.csv"), "-o", str(tmp_path / "m.csv")])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and err.startswith(f"singingbot map: error: {tmp_path / 'bad.csv'}: ")
    assert message in err


def test_piecewise_linear_holds_past_last_anchor_and_clamps_below_zero():
    fn = PiecewiseLinear(np.array([0.5, 0.8]), np.array([[0.2, -0.1], [0.5, 0.3]]))
    got = fn(np.array([-0.2, 0.0, 0.25, 0.5, 0.65, 0.8, 1.0]))
    np.testing.assert_allclose(got[:, 0], [0.0, 0.0, 0.1, 0.2, 0.35, 0.5, 0.5])
    np.testing.assert_allclose(got[:, 1], [0.0, 0.0, -0.05, -0.1, 0.1, 0.3, 0.3])
    np.testing.assert_allclose(fn.basis(np.array([0.65])), [[0.0, 0.5, 0.5]])


@pytest.mark.parametrize("max_rounds", [64, 2])
def test_parallel_slew_solver_equals_the_sequential_recurrence(max_rounds):
    from singingbot.mapping.slew import sequential_limit

    rng = np.random.default_rng(7)
    values = np.vstack([rng.random((300, 4)), np.tile(np.sin(np.arange(200) / 2)[:, None] * 0.5 + 0.5, (1, 4))])
    steps = np.array([0.02, 0.05, 0.2, 2.0])
    start = np.array([0.0, 0.5, 1.0, 0.3])
    out = limit_slew(values, 1.0, steps, start, max_rounds=max_rounds)
    for m in range(4):
        np.testing.assert_allclose(out[:, m], sequential_limit(values[:, m], steps[m], start[m]), atol=1e-12)


def test_written_config_reads_back_identically(tmp_path):
    from singingbot.mapping.writer import write_mapping_config

    original = load_mapping_config()
    out = write_mapping_config(original, tmp_path / "sub" / "copy.yaml", "round trip")
    back = load_mapping_config(out)
    assert [f.name for f in back.functions] == [f.name for f in original.functions]
    assert [f.inputs for f in back.functions] == [f.inputs for f in original.functions]
    for a, b in zip(original.functions, back.functions, strict=True):
        np.testing.assert_allclose(b.function.intensities, a.function.intensities)
        np.testing.assert_allclose(b.function.deltas, a.function.deltas, atol=1e-4)
    np.testing.assert_allclose(back.rest, original.rest)
    assert back.excluded == original.excluded
    assert [(n.motor, n.source, n.limits) for n in back.neck] == [(n.motor, n.source, n.limits) for n in original.neck]
    np.testing.assert_allclose([n.gain_per_rad for n in back.neck], [n.gain_per_rad for n in original.neck])
    assert "{intensity: 0.5, pose: {" in out.read_text()
