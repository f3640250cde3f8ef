"""`play` drives only what it is given: a fake robot, writer, recorder and companion (no physics, no files)."""

from concurrent.futures import Future

import numpy as np

from singingbot.motor_layout import default_layout
from singingbot.sim.playback import play
from singingbot.tracks import MotorTrack

N_MOTORS = default_layout().n_motors

FPS = 10.0


class FakeRobot:
    """Achieves half of each command; its frame i shows the frame index as its colour."""

    def __init__(self):
        self.calls: list[tuple] = []
        self.position = np.zeros(N_MOTORS)
        self.frames_drawn = 0

    def settle(self, cmd, seconds=0.5):
        self.calls.append(("settle", tuple(cmd), seconds))

    def send_action(self, cmd):
        self.calls.append(("send", tuple(cmd)))
        self.position = 0.5 * np.asarray(cmd)
        return cmd

    def motor_positions(self):
        return self.position.copy()

    def torque_saturated(self):
        return self.position > 0.4

    def begin_render(self):
        value = self.frames_drawn
        self.frames_drawn += 1
        return lambda: np.full((4, 4, 3), value, dtype=np.uint8)


class FakeWriter:
    def __init__(self):
        self.frames: list[np.ndarray] = []

    def write(self, rgb):
        self.frames.append(rgb)


class FakeRecorder:
    def __init__(self):
        self.frames: list[tuple[int, float, int]] = []
        self.tracks: dict[str, MotorTrack] = {}

    def log_frame(self, index, t, rgb):
        self.frames.append((index, t, int(rgb[0, 0, 0])))

    def log_motors(self, kind, track):
        self.tracks[kind] = track


class FakeCompanion:
    busy_seconds = 1.25

    def submit(self, i):
        future = Future()
        future.set_result(np.full((4, 4, 3), 200 + i, dtype=np.uint8))
        return future


def _track(n=5):
    values = np.linspace(0.0, 1.0, n * N_MOTORS).reshape(n, N_MOTORS)
    return MotorTrack(values, FPS)


def test_play_steps_renders_and_writes_each_frame_in_order():
    robot, writer, recorder, motors = FakeRobot(), FakeWriter(), FakeRecorder(), _track()
    result = play(robot, motors, writer, recorder=recorder, settle_seconds=0.2, quiet=True)
    assert robot.calls[0] == ("settle", tuple(motors.values[0]), 0.2)
    assert [c[1] for c in robot.calls[1:]] == [tuple(v) for v in motors.values]
    assert [int(f[0, 0, 0]) for f in writer.frames] == [0, 1, 2, 3, 4]
    assert recorder.frames == [(i, i / FPS, i) for i in range(5)]
    assert result.n_frames == 5
    np.testing.assert_allclose(result.achieved.values, 0.5 * motors.values)
    assert result.achieved.fps == FPS
    assert recorder.tracks["command"] is motors
    np.testing.assert_allclose(recorder.tracks["achieved"].values, 0.5 * motors.values)
    assert set(result.seconds) == {"physics", "render", "encode", "log", "total"}


def test_the_tracking_report_compares_achieved_with_command():
    motors = _track()
    result = play(FakeRobot(), motors, FakeWriter(), quiet=True)
    # achieved = command / 2 row for row: the error is half the command; saturated where achieved > 0.4
    np.testing.assert_allclose(result.report.rms_error, np.sqrt(((0.5 * motors.values) ** 2).mean(axis=0)))
    np.testing.assert_allclose(result.report.saturation, (0.5 * motors.values > 0.4).mean(axis=0))


def test_a_companion_frame_goes_left_of_the_robot_frame():
    writer = FakeWriter()
    result = play(FakeRobot(), _track(3), writer, companion=FakeCompanion(), quiet=True)
    assert [f.shape for f in writer.frames] == [(4, 8, 3)] * 3
    assert [(int(f[0, 0, 0]), int(f[0, -1, 0])) for f in writer.frames] == [(200, 0), (201, 1), (202, 2)]
    assert result.seconds["avatar"] == 1.25
