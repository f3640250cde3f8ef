"""Named test poses of Hobbs (motor commands), used by the golden-image and MediaPipe tests and the demo.

Each pose is the rest command with a few motors changed (normalized values in [0, 1]).
"""

import numpy as np

from singingbot.motor_layout import MotorLayout, default_layout

POSES: dict[str, dict[str, float]] = {
    "rest": {},
    "jaw_open": {"jaw_open": 0.8, "lower_lip_depress_l": 0.3, "lower_lip_depress_r": 0.3},
    "smile": {"mouth_corner_pull_l": 1.0, "mouth_corner_pull_r": 1.0, "cheek_raise_l": 0.7, "cheek_raise_r": 0.7},
    "blink": {"upper_lid_l": 1.0, "upper_lid_r": 1.0, "lower_lid_l": 0.3, "lower_lid_r": 0.3},
    "brow_raise": {"brow_inner_up_l": 1.0, "brow_inner_up_r": 1.0, "brow_outer_up_l": 0.8, "brow_outer_up_r": 0.8},
    "stretch": {"mouth_stretch_l": 1.0, "mouth_stretch_r": 1.0, "lower_lip_depress_l": 0.2, "lower_lip_depress_r": 0.2},
    "brow_down": {"brow_down_l": 1.0, "brow_down_r": 1.0},
    "neck_turn": {"neck_yaw": 0.8},
}
"""Pose name -> {motor: command}; unspecified motors stay at rest."""


def pose_command(name: str, *, robot: MotorLayout | None = None) -> np.ndarray:
    """The (n_motors,) command of a named pose on ``robot`` (default: the default head's layout)."""
    if name not in POSES:
        raise KeyError(f"unknown pose {name!r}; expected one of {', '.join(POSES)}")
    robot = robot or default_layout()
    cmd = robot.rest.copy()
    for motor, value in POSES[name].items():
        cmd[robot.motor_index[motor]] = value
    return cmd
