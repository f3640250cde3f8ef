import numpy as np
import pytest
from layout_variants import hobbs_variant

from singingbot.errors import ConfigError
from singingbot.motor_layout import default_layout, load_motor_layout


def test_hobbs_has_29_face_and_3_neck_motors_in_csv_order():
    robot = load_motor_layout()
    assert [m.name for m in robot.motors] == list(default_layout().motor_names)
    assert default_layout().n_motors == 32
    assert sum(m.group == "face" for m in robot.motors) == 29
    assert [m.name for m in robot.motors if m.group == "neck"] == ["neck_yaw", "neck_pitch", "neck_roll"]
    assert robot.motor("nose_sneer").side == "center" and robot.motor("brow_down_l").side == "left"


def test_rest_and_slew_are_derived_from_servo_specs():
    robot = load_motor_layout()
    assert robot.motor("eye_yaw").rest == 0.5 and robot.motor("jaw_open").rest == 0.0
    # 600 deg/s over a 60 deg range, 0.9 safety -> 9 command units per second
    assert robot.max_slew_per_s[default_layout().motor_names.index("brow_inner_up_l")] == pytest.approx(9.0)
    jaw = robot.motor("jaw_open")
    assert jaw.to_degrees(jaw.to_normalized(45.0)) == pytest.approx(45.0)
    assert np.all((robot.rest >= 0) & (robot.rest <= 1))


def test_missing_motor_is_named(tmp_path):
    path = hobbs_variant(tmp_path, lambda d: d["motors"].pop(3))
    with pytest.raises(ConfigError) as err:
        load_motor_layout(path)
    assert (
        str(err.value)
        == f"{path}: key 'motors': expected the 32 Hobbs motors in column order (missing brow_outer_up_r)"
    )


def test_bad_range_and_rest_are_named(tmp_path):
    path = hobbs_variant(tmp_path, lambda d: d["motors"][0].update(range_deg=[10, 5]))
    with pytest.raises(
        ConfigError, match=r"key 'motors.brow_inner_up_l.range_deg': expected min < max, got \[10.0, 5.0\]"
    ):
        load_motor_layout(path)
    path = hobbs_variant(tmp_path, lambda d: d["motors"][1].update(rest=1.5))
    with pytest.raises(ConfigError, match=r"key 'motors.brow_inner_up_r.rest': expected a value in \[0, 1\], got 1.5"):
        load_motor_layout(path)


def test_unknown_motor_is_named(tmp_path):
    path = hobbs_variant(tmp_path, lambda d: d["motors"][0].update(name="brow_iner_up_l"))
    with pytest.raises(ConfigError, match="unknown motor 'brow_iner_up_l'"):
        load_motor_layout(path)
