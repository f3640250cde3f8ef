"""``--robot MODULE:CLASS`` with LeRobot-style robots: built from their ``config_class``, motors mapped onto their
action features by the robot config's table (else by name, else in order), values in LeRobot's units.

Two robots: a stand-in written to LeRobot's convention (runs everywhere), and a subclass of lerobot's real
``Robot`` ABC with a fake motor bus (runs where ``lerobot`` imports; the ``lerobot`` extra).
"""

import sys

import numpy as np
import pytest

from singingbot.cli import main
from singingbot.errors import ConfigError, RobotError
from singingbot.io.audio import write_wav
from singingbot.motor_layout import default_layout
from singingbot.paths import configs_dir
from singingbot.robots import RobotConfig, SafeRobot, make_robot
from singingbot.robots.units import NormMode, from_robot, to_robot
from singingbot.tracks import MotorTrack, write_motor_csv

FPS = 30.0
JAW, CORNER, NECK = (default_layout().motor(n) for n in ("jaw_open", "mouth_corner_pull_l", "neck_yaw"))

STANDIN = '''
from dataclasses import dataclass, field
from pathlib import Path


@dataclass
class FakeMotor:
    id: int
    model: str
    norm_mode: str


class FakeBus:
    def __init__(self, motors):
        self.motors = motors


@dataclass(kw_only=True)
class StandInConfig:
    id: str | None = None
    calibration_dir: Path | None = None
    port: str = "/dev/null"


class StandInHead:
    """LeRobot's convention: config_class, name, action_features {"<motor>.pos": float}, a bus of motors."""

    config_class = StandInConfig
    name = "standin_head"
    log = []  # every action received, across instances (the CLI builds its own)

    def __init__(self, config: StandInConfig):
        self.config = config
        self.id = config.id
        self.bus = FakeBus({"jaw": FakeMotor(1, "sts3215", "range_m100_100"), "head_pan": FakeMotor(2, "sts3215", "degrees")})
        self._connected = False
        self.present = {}

    @property
    def action_features(self):
        return {"jaw.pos": float, "mouth_corner_pull_l.pos": float, "head_pan.pos": float}

    @property
    def observation_features(self):
        return dict(self.action_features)

    @property
    def is_connected(self):
        return self._connected

    def connect(self, calibrate=True):
        if self._connected:
            raise RuntimeError("already connected")
        self._connected = True

    def send_action(self, action):
        if not self._connected:
            raise RuntimeError("not connected")
        StandInHead.log.append(dict(action))
        self.present = dict(action)
        return dict(action)

    def get_observation(self):
        if not self._connected:
            raise RuntimeError("not connected")
        return dict(self.present)

    def disconnect(self):
        if not self._connected:
            raise RuntimeError("not connected")
        self._connected = False
'''

TABLE = """
lerobot:
  config: {id: head1, port: /dev/ttyFAKE, calibration_dir: calib}
  features:
    jaw_open: jaw.pos
    mouth_corner_pull_l: {feature: mouth_corner_pull_l.pos, norm_mode: RANGE_0_100}
    neck_yaw: head_pan.pos
"""


@pytest.fixture
def standin(tmp_path, monkeypatch):
    (tmp_path / "standin_heads.py").write_text(STANDIN)
    monkeypatch.syspath_prepend(str(tmp_path))
    yield "standin_heads:StandInHead"
    sys.modules.pop("standin_heads", None)


def robot_yaml(tmp_path, section: str = TABLE, name: str = "head.yaml"):
    path = tmp_path / name
    path.write_text((configs_dir() / "hobbs.yaml").read_text() + section)
    return path


def test_units_are_lerobots_and_invert_exactly():
    assert to_robot(0.25, JAW, NormMode.RANGE_M100_100) == -50.0
    assert to_robot(0.25, JAW, NormMode.RANGE_0_100) == 25.0
    assert to_robot(0.75, NECK, NormMode.DEGREES) == pytest.approx(30.0)  # range [-60, 60]: 30 deg from the middle
    assert to_robot(0.0, JAW, NormMode.DEGREES) == -45.0  # range [0, 90]: the middle is 45
    for mode in NormMode:
        for c in (0.0, 0.3, 1.0):
            assert from_robot(to_robot(c, NECK, mode), NECK, mode) == pytest.approx(c, abs=1e-12)
    assert NormMode.parse("range_0_100") is NormMode.RANGE_0_100 and NormMode.parse("DEGREES") is NormMode.DEGREES


def test_built_from_its_config_class_with_the_fields_of_the_robot_config(standin, tmp_path):
    robot = make_robot(standin, RobotConfig(layout_file=robot_yaml(tmp_path)))
    config = robot.inner.config
    assert (config.id, config.port, config.calibration_dir) == ("head1", "/dev/ttyFAKE", tmp_path / "calib")
    links = {k.feature: (default_layout().motor_names[k.index], k.mode, k.how) for k in robot.feature_map.links}
    assert links == {
        "jaw.pos": ("jaw_open", NormMode.RANGE_M100_100, "table"),  # the bus says range_m100_100
        "mouth_corner_pull_l.pos": ("mouth_corner_pull_l", NormMode.RANGE_0_100, "table"),  # the table's unit
        "head_pan.pos": ("neck_yaw", NormMode.DEGREES, "table"),  # the bus says degrees
    }
    assert len(robot.feature_map.unsent_motors) == 29


def test_commands_go_out_in_its_units_and_come_back_in_ours(standin, tmp_path):
    robot = make_robot(standin, RobotConfig(layout_file=robot_yaml(tmp_path)))
    robot.connect()
    cmd = default_layout().rest.copy()
    cmd[
        [
            default_layout().motor_index["jaw_open"],
            default_layout().motor_index["mouth_corner_pull_l"],
            default_layout().motor_index["neck_yaw"],
        ]
    ] = (0.25, 0.5, 0.75)
    sent = robot.send_action(cmd)
    assert robot.inner.log[-1] == pytest.approx(
        {"jaw.pos": -50.0, "mouth_corner_pull_l.pos": 50.0, "head_pan.pos": 30.0}
    )
    assert np.allclose(sent, cmd, atol=1e-12)
    assert np.allclose(robot.get_observation()["motor_positions"], cmd, atol=1e-12)
    robot.disconnect()
    robot.disconnect()  # LeRobot robots raise on a second disconnect; ours does not


def test_values_sent_are_clipped_and_slew_limited_before_conversion(standin, tmp_path):
    robot = make_robot(standin, RobotConfig(layout_file=robot_yaml(tmp_path)))
    safe = SafeRobot(robot, fps=FPS, watchdog_s=None)
    safe.connect()
    robot.inner.log.clear()
    wild = default_layout().rest.copy()
    wild[default_layout().motor_index["jaw_open"]] = 1.7  # outside [0, 1]
    wild[default_layout().motor_index["neck_yaw"]] = -3.0
    for _ in range(20):
        safe.send_action(wild)
    jaw = np.array([a["jaw.pos"] for a in robot.inner.log])
    pan = np.array([a["head_pan.pos"] for a in robot.inner.log])
    jaw_step = (
        default_layout().max_slew_per_s[default_layout().motor_index["jaw_open"]] / FPS
    )  # 4/30 normalized per frame
    pan_step = default_layout().max_slew_per_s[default_layout().motor_index["neck_yaw"]] / FPS
    assert jaw[0] == pytest.approx(200 * jaw_step - 100)
    assert jaw.max() == pytest.approx(100.0) and jaw.min() >= -100.0  # reaches 1, never beyond
    assert np.abs(np.diff(jaw)).max() <= 200 * jaw_step + 1e-9
    assert pan.min() == pytest.approx(-60.0) and np.abs(np.diff(pan)).max() <= 120 * pan_step + 1e-9
    safe.close(ramp=False)


def test_names_match_without_a_table_and_a_feature_left_over_is_an_error(standin, tmp_path):
    """``mouth_corner_pull_l.pos`` is named after our motor; the order fallback needs as many motors as features
    left (tests/test_robots.py has one: 32 features, 32 motors), so two features and 31 motors are an error."""
    section = "lerobot:\n  features: {jaw_open: jaw.pos, neck_yaw: head_pan.pos}\n"
    robot = make_robot(standin, RobotConfig(layout_file=robot_yaml(tmp_path, section)))
    link = robot.feature_map.links[1]
    assert (link.feature, default_layout().motor_names[link.index], link.how) == (
        "mouth_corner_pull_l.pos",
        "mouth_corner_pull_l",
        "name",
    )
    assert link.mode is NormMode.RANGE_M100_100  # the default unit of .pos (the bus does not list it)
    with pytest.raises(RobotError) as err:
        make_robot(standin, RobotConfig(layout_file=robot_yaml(tmp_path, "")))
    assert str(err.value) == (
        f"--robot {standin}: action features jaw.pos, head_pan.pos have no motor (31 of our motors are left); "
        f"map them under 'lerobot.features' (motor: feature) in {tmp_path / 'head.yaml'}"
    )


@pytest.mark.parametrize(
    ("section", "error", "message"),
    [
        ("lerobot:\n  features: {jaw_open: chin.pos}\n", RobotError,
         "maps jaw_open to 'chin.pos', which is not among its action features (jaw.pos, mouth_corner_pull_l.pos, "
         "head_pan.pos)"),
        ("lerobot:\n  features: {chin: jaw.pos}\n", ConfigError,
         "key 'lerobot.features.chin': no motor 'chin' in this robot config"),
        ("lerobot:\n  norm_mode: percent\n", ConfigError,
         "key 'lerobot.norm_mode': expected one of RANGE_M100_100, RANGE_0_100, DEGREES, NORMALIZED, got 'percent'"),
        ("lerobot:\n  config: {baud: 9600}\n", RobotError,
         "StandInConfig(baud) failed (TypeError: StandInConfig.__init__() got an unexpected keyword argument 'baud')"),
        ("lerobot:\n  conifg: {}\n", ConfigError, "key 'lerobot.conifg': unknown; expected config, norm_mode, features"),
    ],
)  # fmt: skip
def test_bad_tables_are_one_line_errors_naming_the_file(standin, tmp_path, section, error, message):
    path = robot_yaml(tmp_path, section)
    with pytest.raises(error) as err:
        make_robot(standin, RobotConfig(layout_file=path))
    assert message in str(err.value) and "\n" not in str(err.value)
    assert str(path) in str(err.value)


def test_perform_drives_it_from_the_command_line(standin, tmp_path, capsys):
    sr, n = 16000, int(FPS)
    write_wav(tmp_path / "song.wav", 0.1 * np.sin(2 * np.pi * 220 * np.arange(sr) / sr), sr)
    values = np.repeat(default_layout().rest[None], n, axis=0)
    values[:, default_layout().motor_index["jaw_open"]] = np.linspace(0, 1, n)
    write_motor_csv(MotorTrack(values, FPS), tmp_path / "m.csv")
    argv = ["perform", str(tmp_path / "song.wav"), "--motors", str(tmp_path / "m.csv"), "--robot", standin,
            "--robot-config", str(robot_yaml(tmp_path)), "--audio-out", "none", "--quiet"]  # fmt: skip
    sys.modules.pop("standin_heads", None)
    assert main(argv) == 0, capsys.readouterr().err
    log = sys.modules["standin_heads"].StandInHead.log
    jaw = np.array([a["jaw.pos"] for a in log])
    assert len(log) >= n and jaw.min() >= -100 and jaw.max() == pytest.approx(100.0, abs=1e-6)
    assert jaw[-1] == pytest.approx(-100.0)  # back at rest (0 -> -100) at the end


# ------------------------------------------------------------------------------------ lerobot's own Robot ABC
REAL = """
from dataclasses import dataclass

from lerobot.motors import Motor, MotorNormMode
from lerobot.robots import Robot, RobotConfig


@RobotConfig.register_subclass("singingbot_test_head")
@dataclass(kw_only=True)
class FakeHeadConfig(RobotConfig):
    port: str = "/dev/null"


class FakeBus:
    def __init__(self, port):
        self.port = port
        self.motors = {
            "jaw": Motor(1, "sts3215", MotorNormMode.RANGE_M100_100),
            "mouth": Motor(2, "sts3215", MotorNormMode.RANGE_0_100),
            "head_pan": Motor(3, "sts3215", MotorNormMode.DEGREES),
        }
        self.is_connected = False
        self.goal = {}


class FakeHead(Robot):
    config_class = FakeHeadConfig
    name = "singingbot_test_head"
    sent = []

    def __init__(self, config):
        super().__init__(config)
        self.config = config
        self.bus = FakeBus(config.port)

    @property
    def action_features(self):
        return {f"{m}.pos": float for m in self.bus.motors}

    @property
    def observation_features(self):
        return {f"{m}.pos": float for m in self.bus.motors}

    @property
    def is_connected(self):
        return self.bus.is_connected

    def connect(self, calibrate=True):
        self.bus.is_connected = True

    @property
    def is_calibrated(self):
        return True

    def calibrate(self):
        pass

    def configure(self):
        pass

    def get_observation(self):
        return dict(self.bus.goal)

    def send_action(self, action):
        FakeHead.sent.append(dict(action))
        self.bus.goal = dict(action)
        return dict(action)

    def disconnect(self):
        if not self.bus.is_connected:
            raise RuntimeError("FakeHead is not connected")
        self.bus.is_connected = False
"""


def test_a_subclass_of_lerobots_robot_abc(tmp_path, monkeypatch):
    pytest.importorskip("lerobot.robots", reason="lerobot is not installed (pip install 'singingbot[lerobot]')")
    (tmp_path / "real_heads.py").write_text(REAL)
    monkeypatch.syspath_prepend(str(tmp_path))
    path = robot_yaml(
        tmp_path,
        "lerobot:\n  config: {id: h1, port: /dev/ttyFAKE, calibration_dir: calib}\n"
        "  features: {jaw_open: jaw.pos, mouth_corner_pull_l: mouth.pos, neck_yaw: head_pan.pos}\n",
    )
    robot = make_robot("real_heads:FakeHead", RobotConfig(layout_file=path))
    import lerobot.robots

    assert isinstance(robot.inner, lerobot.robots.Robot)
    assert (robot.inner.id, robot.inner.bus.port, robot.inner.calibration_dir) == (
        "h1",
        "/dev/ttyFAKE",
        tmp_path / "calib",
    )
    safe = SafeRobot(robot, fps=FPS, watchdog_s=None)
    safe.connect()
    target = default_layout().rest.copy()
    target[
        [
            default_layout().motor_index["jaw_open"],
            default_layout().motor_index["mouth_corner_pull_l"],
            default_layout().motor_index["neck_yaw"],
        ]
    ] = (0.1, 0.02, 0.55)
    safe.send_action(target)
    # units from the bus's MotorNormMode: RANGE_M100_100, RANGE_0_100, DEGREES
    assert robot.inner.sent[-1] == pytest.approx({"jaw.pos": -80.0, "mouth.pos": 2.0, "head_pan.pos": 6.0})
    assert np.allclose(safe.current_pose(), target, atol=1e-12)
    safe.close(ramp=False)
    assert not robot.inner.is_connected
