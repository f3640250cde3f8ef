"""Robots as registry plug-ins: backends are files in ``singingbot/robots/backends``, configs are per backend."""

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from singingbot.errors import RobotError
from singingbot.registry import Registry
from singingbot.robots import MaestroConfig, RobotConfig, SimHeadConfig, factory, make_config, make_robot
from singingbot.robots.plugin import PluginConfig


def test_backends_come_from_the_registry_with_their_help():
    assert factory.robot_choices() == ("sim", "maestro")
    assert factory.robot_help() == (
        "sim: the simulated MuJoCo head; maestro: Pololu Maestro servo controllers (needs --port); "
        "or MODULE:CLASS, a class with connect, send_action, get_observation, disconnect"
    )


def test_perform_help_lists_the_registry():
    from singingbot.cli import build_parser

    text = " ".join(build_parser()._subparsers._group_actions[0].choices["perform"].format_help().split())
    assert "sim: the simulated MuJoCo head; maestro: Pololu Maestro servo controllers (needs --port)" in text


def test_each_backend_config_holds_only_its_fields():
    assert set(SimHeadConfig.field_names()) - set(RobotConfig.field_names()) == {
        "size", "seed", "realtime", "viewer", "record", "record_audio", "achieved_out", "physics_nice",
        "physics_realtime_priority",
    }  # fmt: skip
    assert set(MaestroConfig.field_names()) - set(RobotConfig.field_names()) == {"port", "baud", "timeout_s"}
    fields = {"layout_file": None, "fps": 25.0, "port": "/dev/ttyX", "size": 64, "record": None}
    assert make_config("sim", **fields) == SimHeadConfig(fps=25.0, size=64)
    assert make_config("maestro", **fields) == MaestroConfig(fps=25.0, port="/dev/ttyX")
    assert make_config("pkg.mod:Head", **fields) == PluginConfig(fps=25.0, port="/dev/ttyX")
    with pytest.raises(TypeError):
        SimHeadConfig(25.0)  # keyword-only, as LeRobot's configs


def test_another_config_is_converted_to_the_backends_own():
    robot = make_robot("sim", RobotConfig(fps=25.0))
    assert isinstance(robot.config, SimHeadConfig) and robot.config.fps == 25.0 and robot.config.realtime


def test_unknown_robot_is_one_line():
    with pytest.raises(RobotError) as err:
        make_config("nosuch")
    assert str(err.value) == "--robot 'nosuch': unknown robot; expected sim, maestro or MODULE:CLASS"


def test_a_new_backend_is_one_file(tmp_path, monkeypatch):
    package = tmp_path / "more_heads"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "echo.py").write_text(
        textwrap.dedent('''
        """a head that echoes every command"""
        from dataclasses import dataclass

        from singingbot.robots.backend import RobotBackend
        from singingbot.robot_interface.robot import Robot
        from singingbot.robot_interface.config import RobotConfig


        @dataclass(kw_only=True)
        class EchoConfig(RobotConfig):
            loud: bool = False


        class Echo(Robot):
            name = "echo"
            config_class = EchoConfig
            is_connected = False

            def connect(self):
                pass

            def send_action(self, command):
                return command

            def get_observation(self):
                return {}

            def disconnect(self):
                pass


        PLUGIN = RobotBackend(config_class=EchoConfig, make=Echo)
        ''')
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(factory, "ROBOTS", Registry("robot", "more_heads", group=""))
    assert factory.robot_help().startswith("echo: a head that echoes every command; or MODULE:CLASS")
    robot = make_robot("echo", loud=True, port="ignored")
    assert type(robot).__name__ == "Echo" and robot.config.loud is True
    sys.modules.pop("more_heads.echo", None)
    sys.modules.pop("more_heads", None)


def test_the_runtime_hooks_have_defaults_on_the_base():
    from robot_stubs import NullRobot

    robot = NullRobot()
    assert robot.on_song_start() is None and robot.late_frames == 0 and robot.keep_outputs is True
    assert isinstance(robot.config, RobotConfig)


# ---------------------------------------------------------------------------------- the physics child's signals
ROOT = Path(__file__).resolve().parents[1]

CHILD = """
import signal

BLOCKED = signal.pthread_sigmask(signal.SIG_BLOCK, set())  # while the child imports this module (unpickling)


def report(path):
    with open(path, "w") as f:
        f.write(",".join(sorted(s.name for s in BLOCKED if s in (signal.SIGINT, signal.SIGTERM))))
"""


def test_the_physics_child_starts_with_stop_signals_blocked(tmp_path, monkeypatch):
    """A Ctrl-C (or SIGTERM) reaching the group while the child imports stays pending until it ignores it."""
    import multiprocessing

    from singingbot.robots.sim_head import start_holding_stop_signals

    (tmp_path / "child_probe.py").write_text(CHILD)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv("PYTHONPATH", str(tmp_path))
    import child_probe

    out = tmp_path / "blocked.txt"
    process = multiprocessing.get_context("spawn").Process(target=child_probe.report, args=(str(out),))
    start_holding_stop_signals(process)
    process.join(timeout=120)
    assert process.exitcode == 0
    assert out.read_text() == "SIGINT,SIGTERM"
    assert not {signal.SIGINT, signal.SIGTERM} & signal.pthread_sigmask(signal.SIG_BLOCK, set())  # ours unblocked
    sys.modules.pop("child_probe", None)


def test_a_stop_signal_during_the_start_is_held_for_the_parent():
    from singingbot.robots.sim_head import start_holding_stop_signals

    class Start:
        started = False

        def start(self):
            os.kill(os.getpid(), signal.SIGINT)
            self.started = True

    process = Start()
    with pytest.raises(KeyboardInterrupt):
        start_holding_stop_signals(process)
    assert process.started


CTRL_C_AT_START = """
import os, signal, sys
import multiprocessing.context as ctx

from singingbot.robots import SimHeadConfig, make_robot


def main(record):
    start = ctx.SpawnProcess.start

    def start_then_ctrl_c(self):
        start(self)
        os.kill(os.getpid(), signal.SIGINT)  # lands while the physics child is being started

    ctx.SpawnProcess.start = start_then_ctrl_c
    robot = make_robot("sim", SimHeadConfig(size=64, record=record, achieved_out=record + ".csv"))
    try:
        robot.connect()
        print("connected")
    except KeyboardInterrupt:
        print("interrupted", robot.is_connected)
    robot.keep_outputs = False
    robot.disconnect()
    print("disconnected")


if __name__ == "__main__":
    main(sys.argv[1])
"""


@pytest.mark.slow
def test_ctrl_c_while_the_physics_child_starts_stops_it_without_a_traceback(tmp_path):
    """Was: connect raised before it kept the pipe, disconnect failed on it and the child died on a broken pipe."""
    pytest.importorskip("mujoco")
    script = tmp_path / "ctrl_c_at_start.py"
    script.write_text(CTRL_C_AT_START)
    record = tmp_path / "live.mp4"
    env = dict(os.environ, PYTHONPATH=str(ROOT), MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    done = subprocess.run(
        [sys.executable, str(script), str(record)], capture_output=True, text=True, env=env, timeout=300
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == ["interrupted False", "disconnected"]
    assert "Traceback" not in done.stderr, done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ctrl_c_at_start.py"]  # no output, no temporary file


SIGTERM_WHILE_WAITING = """
import os, signal, sys

from singingbot.robots import SimHeadConfig, make_robot
from singingbot.robots.sim_head import RealtimeSim
from singingbot.signals import sigterm_as_interrupt

receive = RealtimeSim._receive


def terminate_then_receive(self, timeout, what):
    if what == "starting":
        os.kill(os.getpid(), signal.SIGTERM)  # the child is still importing and unpickling its locks
    return receive(self, timeout, what)


def main():
    RealtimeSim._receive = terminate_then_receive
    robot = make_robot("sim", SimHeadConfig(size=64))
    with sigterm_as_interrupt():
        try:
            robot.connect()
            print("connected")
        except BaseException as exc:  # the CLI leaves here without disconnect: nothing may be left running
            print("stopped by", type(exc).__name__, "child left:", robot._process is not None)
    sys.exit(143)


if __name__ == "__main__":
    main()
"""


def test_a_stop_signal_while_the_child_unpickles_kills_it_before_the_parent_exits(tmp_path):
    """Was: the parent left connect on SIGTERM, exited and freed its semaphores; the child, still unpickling them,
    printed a FileNotFoundError traceback."""
    pytest.importorskip("mujoco")
    script = tmp_path / "sigterm_while_waiting.py"
    script.write_text(SIGTERM_WHILE_WAITING)
    env = dict(os.environ, PYTHONPATH=str(ROOT), MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, env=env, timeout=300)
    assert done.returncode == 143, done.stderr
    assert done.stdout.splitlines() == ["stopped by Terminated child left: False"], done.stdout
    assert "Traceback" not in done.stderr, done.stderr
