"""The robot interface: layout as data, factory, plug-ins, and the safety layer (clip, slew, ramps, watchdog)."""

import io
import time

import numpy as np
import pytest
import yaml
from layout_variants import hobbs_variant

from singingbot.errors import ConfigError, RobotError
from singingbot.mapping.slew import limit_slew, limit_step, safe_commands
from singingbot.motor_layout import default_layout, load_motor_layout
from singingbot.paths import configs_dir
from singingbot.robots import MaestroConfig, Robot, SafeRobot, SimHeadConfig, make_robot
from singingbot.robots.plugin import PluginRobot

FPS = 30.0


class RecordingRobot(Robot):
    """A backend that records every command with its time; reports a pose it was given."""

    name = "recording"

    def __init__(self, options=None, pose=None):
        super().__init__(options)
        self.sent: list[tuple[float, np.ndarray]] = []
        self.connected = False
        self.pose = pose

    @property
    def is_connected(self):
        return self.connected

    def connect(self):
        self.connected = True

    def send_action(self, command):
        self.sent.append((time.monotonic(), np.array(command)))
        return np.array(command)

    def get_observation(self):
        return {} if self.pose is None else {"motor_positions": self.pose}

    def disconnect(self):
        self.connected = False


# ---------------------------------------------------------------------------------------------- layout as data
def test_default_layout_is_the_default_yaml_read_once():
    doc = yaml.safe_load((configs_dir() / "hobbs.yaml").read_text())
    layout = default_layout()
    assert layout.motor_names == tuple(m["name"] for m in doc["motors"])
    assert layout.n_motors == 32 and layout.motor_index["jaw_open"] == 26
    assert layout.neck_motors == tuple(m["name"] for m in doc["motors"] if m["group"] == "neck")
    assert default_layout() is layout  # cached: one read per process


def test_servo_class_and_latency_group_come_from_the_yaml(tmp_path):
    robot = load_motor_layout()
    assert robot.motor("mouth_stretch_l").servo_class == "lips" and robot.motor("jaw_open").servo_class == "jaw"
    assert robot.motor("upper_lid_l").latency_group == "lids" and robot.motor("nose_sneer").latency_group == "lips"
    # moving a motor to another latency group in the YAML moves its lag: no name rule decides it
    path = hobbs_variant(
        tmp_path, lambda d: d["motors"][default_layout().motor_index["nose_sneer"]].update(latency_group="jaw")
    )
    moved = load_motor_layout(path)
    assert moved.motor_latency_s[default_layout().motor_index["nose_sneer"]] == pytest.approx(robot.latency_s["jaw"])
    assert robot.motor_latency_s[default_layout().motor_index["nose_sneer"]] == pytest.approx(robot.latency_s["lips"])


def test_servo_class_changes_the_generated_model(tmp_path):
    from singingbot.sim.model.servos import SERVOS, servo_class

    robot = load_motor_layout()
    assert servo_class(robot.motor("brow_down_l")) == SERVOS["face"]
    path = hobbs_variant(
        tmp_path, lambda d: d["motors"][default_layout().motor_index["brow_down_l"]].update(servo_class="neck")
    )
    assert servo_class(load_motor_layout(path).motor("brow_down_l")) == SERVOS["neck"]


def test_bad_servo_class_is_named(tmp_path):
    path = hobbs_variant(tmp_path, lambda d: d["motors"][0].update(servo_class="huge"))
    with pytest.raises(ConfigError) as err:
        load_motor_layout(path)
    assert str(err.value) == (
        f"{path}: key 'motors.brow_inner_up_l.servo_class': expected one of face, lips, jaw, neck, got 'huge'"
    )


def test_another_layout_loads_as_data(tmp_path):
    def three_motors(d):
        d["motors"] = d["motors"][26:29]

    layout = load_motor_layout(hobbs_variant(tmp_path, three_motors), expect=())
    assert layout.motor_names == ("jaw_open", "jaw_lateral", "jaw_forward") and layout.n_motors == 3
    assert layout.rest.tolist() == [0.0, 0.5, 0.0]
    assert layout.neck_motors == ()


def test_one_rest_pose():
    """The mapping's rest pose is the robot config's (singingbot/data/configs/poses/rest.yaml is gone)."""
    from singingbot.mapping.config import load_mapping_config

    assert not (configs_dir() / "poses" / "rest.yaml").exists()
    assert np.array_equal(load_mapping_config().rest, default_layout().rest)


def test_one_list_of_expression_style_names():
    from singingbot.sources.audio_driver.style import STYLES
    from singingbot.sources.cli import STYLE_CHOICES
    from singingbot.vocabulary import EXPRESSION_STYLES

    assert tuple(STYLES) == EXPRESSION_STYLES and STYLE_CHOICES is EXPRESSION_STYLES


# ---------------------------------------------------------------------------------------------- one clip + slew
def test_safe_commands_clips_then_limits_and_limit_step_is_its_one_frame_form():
    step = default_layout().max_slew_per_s / FPS
    values = np.tile(default_layout().rest, (6, 1))
    values[:, 0] = [1.5, 1.5, 1.5, 1.5, -0.2, -0.2]  # brow_inner_up_l: 9 units/s -> 0.3 per frame
    out = safe_commands(values, FPS, default_layout().max_slew_per_s, default_layout().rest)
    assert out[:, 0] == pytest.approx([0.3, 0.6, 0.9, 1.0, 0.7, 0.4])
    prev, rows = default_layout().rest, []
    for row in values:
        prev = limit_step(prev, row, step)
        rows.append(prev)
    assert np.allclose(rows, out)
    assert np.allclose(
        out, limit_slew(np.clip(values, 0, 1), FPS, default_layout().max_slew_per_s, default_layout().rest)
    )


# ---------------------------------------------------------------------------------------------- factory, plug-ins
def test_unknown_robot_is_one_line():
    with pytest.raises(RobotError) as err:
        make_robot("nosuch")
    assert str(err.value) == "--robot 'nosuch': unknown robot; expected sim, maestro or MODULE:CLASS"


def test_factory_makes_the_builtin_backends():
    from singingbot.robots.maestro import MaestroRobot
    from singingbot.robots.sim_head import RealtimeSim
    from singingbot.sim.hobbs import SimHobbs

    assert isinstance(make_robot("sim"), RealtimeSim)
    stepped = make_robot("sim", SimHeadConfig(realtime=False, size=64, fps=25.0))
    assert isinstance(stepped, SimHobbs) and stepped.size == 64 and stepped.fps == 25.0
    assert isinstance(make_robot("maestro", MaestroConfig(port="/dev/null")), MaestroRobot)
    assert list(make_robot("sim").action_features) == list(default_layout().motor_names)


PLUGIN = '''
import numpy as np

class VectorHead:
    def __init__(self):
        self.sent = []
    def connect(self):
        self.is_connected = True
    def send_action(self, action):
        self.sent.append(action)
        return action
    def get_observation(self):
        return {}
    def disconnect(self):
        self.is_connected = False

class LeRobotLike:
    """action_features as a LeRobot robot has them: {"<motor>.pos": float}."""
    def __init__(self, config):
        self.config = config
        self.sent = []
    @property
    def action_features(self):
        return {f"m{i}.pos": float for i in range(32)}
    def connect(self):
        pass
    def send_action(self, action):
        self.sent.append(action)
        return {k: round(v, 2) for k, v in action.items()}
    def get_observation(self):
        return {f"m{i}.pos": 0.25 for i in range(32)}
    def disconnect(self):
        pass

class NoSend:
    def connect(self): pass
    def get_observation(self): return {}
    def disconnect(self): pass
'''


@pytest.fixture
def plugin_module(tmp_path, monkeypatch):
    (tmp_path / "toy_heads.py").write_text(PLUGIN)
    monkeypatch.syspath_prepend(str(tmp_path))
    return "toy_heads"


def test_plugin_with_vector_actions(plugin_module):
    robot = make_robot(f"{plugin_module}:VectorHead")
    assert isinstance(robot, PluginRobot)
    robot.connect()
    cmd = np.linspace(0, 1, 32)
    assert np.array_equal(robot.send_action(cmd), cmd)
    assert np.array_equal(robot.inner.sent[0], cmd)


def test_plugin_with_lerobot_style_dict_actions(plugin_module):
    """32 '.pos' features no motor is named after: taken in order, in LeRobot's default unit [-100, 100]."""
    from singingbot.robots.plugin import PluginConfig

    config = PluginConfig(port="X")
    robot = make_robot(f"{plugin_module}:LeRobotLike", config)
    assert robot.inner.config is config  # no config_class: constructed with our config
    cmd = np.linspace(0, 1, 32)
    sent = robot.send_action(cmd)
    assert robot.inner.sent[0] == pytest.approx({f"m{i}.pos": 200 * cmd[i] - 100 for i in range(32)}, abs=1e-12)
    assert np.allclose(sent, (np.round(200 * cmd - 100, 2) + 100) / 200, atol=1e-12)  # its reply, read back
    assert np.allclose(robot.get_observation()["motor_positions"], np.full(32, 100.25 / 200))


def test_plugin_without_send_action_is_one_line(plugin_module):
    with pytest.raises(RobotError) as err:
        make_robot(f"{plugin_module}:NoSend")
    assert str(err.value) == (
        f"--robot {plugin_module}:NoSend: class NoSend has no send_action(); "
        "a robot needs connect, send_action, get_observation, disconnect"
    )


def test_plugin_import_errors_are_one_line():
    with pytest.raises(
        RobotError, match=r"^--robot no_such_module_xyz:Head: cannot import module 'no_such_module_xyz'"
    ):
        make_robot("no_such_module_xyz:Head")
    with pytest.raises(RobotError) as err:
        make_robot("numpy:NoSuchHead")
    assert str(err.value) == "--robot numpy:NoSuchHead: module 'numpy' has no class 'NoSuchHead'"


# ---------------------------------------------------------------------------------------------- safety layer
def test_wire_clips_and_limits_and_counts():
    robot = RecordingRobot()
    safe = SafeRobot(robot, fps=FPS, watchdog_s=None)
    safe.connect()
    rest = default_layout().rest
    jump = rest.copy()
    jump[default_layout().motor_index["jaw_open"]] = 1.0  # 400 deg/s over 90 deg x 0.9 = 4 units/s -> 0.1333 per frame
    sent = safe.send_action(jump)
    assert sent[default_layout().motor_index["jaw_open"]] == pytest.approx(4.0 / FPS)
    wild = rest.copy()
    wild[default_layout().motor_index["eye_yaw"]] = 1.7
    sent = safe.send_action(wild)
    assert sent[default_layout().motor_index["eye_yaw"]] == pytest.approx(
        0.5 + 9.0 / FPS
    )  # clipped to 1, then slew-limited
    assert safe.counts.slew_limited == 2 and safe.counts.range_clipped == 1
    assert all(np.all((c >= 0) & (c <= 1)) for _, c in robot.sent)


def test_ramp_in_from_the_reported_pose_and_out_to_rest_within_the_slew_limit():
    start = default_layout().rest.copy()
    start[default_layout().motor_index["neck_yaw"]] = 0.9  # 240 / 120 x 0.9 = 1.8 units/s -> 0.06 per frame
    robot = RecordingRobot(pose=start)
    safe = SafeRobot(robot, fps=FPS, watchdog_s=None)
    assert np.array_equal(safe.connect(), start)
    first = default_layout().rest.copy()
    first[default_layout().motor_index["jaw_open"]] = 0.5
    n = safe.ramp_to(first, sleep=lambda s: None)
    assert n == 7  # neck 0.4 / 0.06 -> 7 frames (jaw 0.5 / 0.133 -> 4)
    safe.close()
    cmds = np.array([start] + [c for _, c in robot.sent])
    assert np.all(np.abs(np.diff(cmds, axis=0)) <= default_layout().max_slew_per_s / FPS + 1e-12)
    assert np.array_equal(cmds[7], first) and np.array_equal(cmds[-1], default_layout().rest)
    assert not robot.connected and safe.counts.slew_limited == 0


def test_dry_run_prints_and_never_touches_the_backend():
    robot = RecordingRobot()
    out = io.StringIO()
    safe = SafeRobot(robot, fps=FPS, watchdog_s=None, dry_run=True, out=out)
    safe.connect()
    cmd = default_layout().rest.copy()
    cmd[0] = 0.25
    safe.send_action(cmd)
    safe.close(hold_s=0.1)  # one ramp frame to rest, then rest held 3 frames
    lines = out.getvalue().splitlines()
    assert len(lines) == 5 and not robot.sent and not robot.connected
    assert [float(v) for v in lines[0].split()[1:]] == pytest.approx(cmd, abs=5e-5)
    assert [float(v) for v in lines[1].split()[1:]] == pytest.approx(default_layout().rest, abs=5e-5)


def test_watchdog_returns_a_stalled_head_to_rest():
    robot = RecordingRobot()
    safe = SafeRobot(robot, fps=FPS)  # watchdog 0.25 s
    safe.connect()
    pose = default_layout().rest.copy()
    pose[default_layout().motor_index["jaw_open"]] = 0.2
    pose[default_layout().motor_index["mouth_corner_pull_l"]] = 0.3
    for _ in range(10):  # the sender reaches the pose, then stalls
        safe.send_action(pose)
        time.sleep(1 / FPS)
    last_sender = robot.sent[-1][0]
    n_sender = len(robot.sent)
    deadline = time.monotonic() + 3.0
    while time.monotonic() < deadline and not np.array_equal(robot.sent[-1][1], default_layout().rest):
        time.sleep(0.01)
    watchdog = robot.sent[n_sender:]
    assert watchdog, "the watchdog sent nothing"
    first_after = watchdog[0][0] - last_sender
    assert 0.25 <= first_after <= 0.3
    assert np.array_equal(watchdog[-1][1], default_layout().rest)
    cmds = np.array([pose] + [c for _, c in watchdog])
    assert np.all(np.abs(np.diff(cmds, axis=0)) <= default_layout().max_slew_per_s / FPS + 1e-12)
    # jaw 0.2 at 0.1333 per frame -> 2 commands to rest; the watchdog trips once
    assert len(watchdog) == 2 and safe.counts.watchdog_trips == 1
    # once the sender is back, the watchdog is quiet again
    safe.send_action(default_layout().rest)
    n = len(robot.sent)
    time.sleep(0.1)
    assert len(robot.sent) == n
    safe.close()


def test_watchdog_waits_for_the_first_command_then_guards():
    """A head found away from rest holds that pose through start-up work (no trip), and is guarded once
    commands have begun: the first stall after them trips the watchdog."""
    found = default_layout().rest.copy()
    found[default_layout().motor_index["jaw_open"]] = 0.2
    robot = RecordingRobot(pose=found)
    safe = SafeRobot(robot, fps=FPS)
    assert np.array_equal(safe.connect(), found)
    time.sleep(0.5)  # twice the timeout, e.g. MediaPipe building its graphs
    assert robot.sent == [] and safe.counts.watchdog_trips == 0
    safe.send_action(found)
    deadline = time.monotonic() + 3.0
    while time.monotonic() < deadline and not np.array_equal(robot.sent[-1][1], default_layout().rest):
        time.sleep(0.01)
    assert safe.counts.watchdog_trips == 1 and np.array_equal(robot.sent[-1][1], default_layout().rest)
    assert 0.25 <= robot.sent[1][0] - robot.sent[0][0] <= 0.3
    safe.close(ramp=False)


def test_watchdog_is_quiet_while_commands_flow():
    robot = RecordingRobot()
    safe = SafeRobot(robot, fps=FPS)
    safe.connect()
    pose = default_layout().rest.copy()
    pose[0] = 0.3
    for _ in range(20):
        safe.send_action(pose)
        time.sleep(0.1)  # slower than the frame rate but under the 0.25 s timeout
    safe.close(ramp=False)
    assert safe.counts.watchdog_trips == 0 and len(robot.sent) == 20
