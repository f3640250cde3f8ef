"""The Maestro backend against a pseudo-terminal that decodes the Pololu protocol byte by byte.

The decoder here is written from the Maestro user's guide, independently of ``singingbot.robots.pololu``:
``0xAA, device, command & 0x7F, data...``; Set Target 0x04, Set Multiple Targets 0x1F, Get Position 0x10
(reply 2 bytes), Get Errors 0x21 (reply 2 bytes); 7-bit data bytes, quarter-microseconds.
"""

import os
import threading
from pathlib import Path

import numpy as np
import pytest
import yaml

from singingbot.cli import main
from singingbot.errors import RobotError
from singingbot.motor_layout import default_layout
from singingbot.paths import configs_dir
from singingbot.robots import MaestroConfig, SafeRobot, make_robot
from singingbot.tracks import MotorTrack, read_motor_csv, write_motor_csv

pytest.importorskip("serial")


class MaestroPty:
    """A chain of fake Maestros behind one pty: decodes every byte, answers queries, keeps the targets."""

    def __init__(
        self,
        devices: dict[int, int],
        errors: dict[int, int] | None = None,
        answer: bool = True,
        wired: set | None = None,
    ):
        self.master, slave = os.openpty()
        self.path = os.ttyname(slave)
        self._slave = slave  # kept open so the master never sees a hang-up before the robot opens it
        self.devices = devices  # device number -> channel count
        self.errors = errors or {}
        self.answer = answer
        self.targets: dict[tuple[int, int], int] = {(d, c): 6000 for d, n in devices.items() for c in range(n)}
        self.commands: list[tuple] = []  # decoded commands, in order
        self.bad: list[str] = []
        self.wired = wired or set(self.targets)  # a frame is complete when every wired channel was set once
        self._set_since: set[tuple[int, int]] = set()
        self.frames: list[dict[tuple[int, int], int]] = []  # the wired targets after each complete frame
        self._buf = bytearray()
        self._stop = False
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _byte(self) -> int | None:
        while not self._buf:
            try:
                chunk = os.read(self.master, 4096)
            except OSError:
                return None
            if not chunk:
                return None
            self._buf += chunk
        return self._buf.pop(0)

    def _data(self) -> int | None:
        b = self._byte()
        if b is not None and b > 0x7F:
            self.bad.append(f"data byte {b:#x} has its high bit set")
        return b

    def _reply(self, value: int) -> None:
        if self.answer:
            os.write(self.master, bytes([value & 0xFF, (value >> 8) & 0xFF]))

    def _run(self) -> None:
        while True:
            start = self._byte()
            if start is None:
                return
            if start != 0xAA:
                self.bad.append(f"expected 0xAA, got {start:#x}")
                continue
            device, cmd = self._byte(), self._byte()
            if device not in self.devices:
                self.bad.append(f"unknown device {device}")
                continue
            if cmd == 0x04:
                ch, lo, hi = self._data(), self._data(), self._data()
                self._set(device, ch, lo | (hi << 7))
                self.commands.append(("set_target", device, ch))
            elif cmd == 0x1F:
                n, first = self._data(), self._data()
                for k in range(n):
                    lo, hi = self._data(), self._data()
                    self._set(device, first + k, lo | (hi << 7))
                self.commands.append(("set_multiple", device, first, n))
            elif cmd == 0x10:
                ch = self._data()
                self.commands.append(("get_position", device, ch))
                self._reply(self.targets[device, ch])
            elif cmd == 0x21:
                self.commands.append(("get_errors", device))
                self._reply(self.errors.get(device, 0))
            else:
                self.bad.append(f"unknown command {cmd:#x}")
                continue

    def _set(self, device: int, channel: int, target: int) -> None:
        if (device, channel) in self._set_since:
            self.bad.append(f"device {device} channel {channel} set twice in one frame")
        self.targets[device, channel] = target
        self._set_since.add((device, channel))
        if self._set_since >= self.wired:
            self.frames.append({k: self.targets[k] for k in self.wired})
            self._set_since = set()

    def close(self) -> None:
        for fd in (self.master, self._slave):
            try:
                os.close(fd)
            except OSError:
                pass


def _table(tmp_path: Path) -> Path:
    """A robot config naming a channel table with reversed motors, odd ranges and a Micro Maestro (no 0x1F)."""
    channels = {}
    for i, name in enumerate(default_layout().motor_names):
        if i < 24:
            dev, ch = 12, i
        elif i < 29:
            dev, ch = 13, (i - 24) * 2  # every other channel: Set Multiple Targets cannot cover them
        else:
            dev, ch = 14, i - 29
        channels[name] = {
            "device": dev,
            "channel": ch,
            "min_us": 900 + i,
            "max_us": 2100 - 3 * i,
            "reversed": i % 3 == 0,
        }
    doc = {
        "devices": {
            12: {"channels": 24, "multiple_targets": True},
            13: {"channels": 12, "multiple_targets": True},
            14: {"channels": 6, "multiple_targets": False},
        },
        "motors": channels,
    }
    (tmp_path / "maestro.yaml").write_text(yaml.safe_dump(doc))
    robot = yaml.safe_load((configs_dir() / "hobbs.yaml").read_text())
    robot["maestro"] = "maestro.yaml"
    (tmp_path / "robot.yaml").write_text(yaml.safe_dump(robot))
    return tmp_path / "robot.yaml"


def expected_targets(command: np.ndarray, table: dict) -> dict[tuple[int, int], int]:
    """Command -> {(device, channel): quarter-us}, straight from the YAML (independent of the backend)."""
    out = {}
    for name, c in zip(default_layout().motor_names, command, strict=True):
        e = table[name]
        v = 1 - c if e["reversed"] else c
        out[e["device"], e["channel"]] = int(round(4 * (e["min_us"] + v * (e["max_us"] - e["min_us"]))))
    return out


@pytest.fixture
def rig(tmp_path):
    config = _table(tmp_path)
    table = yaml.safe_load((tmp_path / "maestro.yaml").read_text())["motors"]
    wired = {(e["device"], e["channel"]) for e in table.values()}
    pty = MaestroPty({12: 24, 13: 12, 14: 6}, errors={13: 0x0010}, wired=wired)
    yield pty, config, table
    pty.close()


def _track(n: int = 12) -> np.ndarray:
    t = np.arange(n)[:, None] / 30.0
    phase = np.arange(32)[None, :] / 5.0
    return np.clip(default_layout().rest + 0.03 * np.sin(2 * np.pi * 2 * t + phase) + 0.03, 0.0, 1.0)


def test_every_byte_decodes_and_targets_follow_the_channel_table(rig):
    pty, config, table = rig
    robot = make_robot("maestro", MaestroConfig(port=pty.path, layout_file=config))
    robot.connect()
    assert robot.errors == {12: 0, 13: 0x0010, 14: 0}
    # Get Position: the fake starts every channel at 6000 quarter-us = 1500 us
    start = robot.get_observation()["motor_positions"]
    for name, value in zip(default_layout().motor_names, start, strict=True):
        e = table[name]
        c = (1500 - e["min_us"]) / (e["max_us"] - e["min_us"])
        assert value == pytest.approx(1 - c if e["reversed"] else c)
    track = _track()
    sent = [robot.send_action(row) for row in track]
    robot.get_observation()  # a round trip: every frame written before it has been decoded
    robot.disconnect()
    assert pty.bad == []
    assert len(pty.frames) == len(track)
    for row, frame, back in zip(track, pty.frames, sent, strict=True):
        assert frame == expected_targets(row, table)
        assert back == pytest.approx(row, abs=1 / (4 * 600))  # quantized to a quarter-microsecond
    kinds = {c[0] for c in pty.commands}
    assert kinds == {"get_errors", "get_position", "set_multiple", "set_target"}
    # device 12: one Set Multiple Targets of 24 channels per frame; device 14 (no 0x1F): three Set Targets
    assert [c for c in pty.commands if c[0] == "set_multiple" and c[1] == 12][0] == ("set_multiple", 12, 0, 24)
    assert sum(c[:2] == ("set_target", 14) for c in pty.commands) == 3 * len(track)


def test_perform_streams_the_track_through_the_safety_layer(rig, tmp_path, capsys):
    pty, config, table = rig
    track = _track(30)
    write_motor_csv(MotorTrack(track, 30.0), tmp_path / "m.csv")
    from singingbot.io.audio import write_wav

    write_wav(tmp_path / "song.wav", np.zeros(16000), 16000)  # 1 s of silence
    args = ["perform", str(tmp_path / "song.wav"), "--motors", str(tmp_path / "m.csv"), "--robot", "maestro"]
    args += ["--port", pty.path, "--robot-config", str(config), "--audio-out", "none"]
    assert main(args) == 0
    assert pty.bad == []
    err = capsys.readouterr().err
    assert "0 frames slew-limited" in err
    frames = pty.frames
    wanted = [expected_targets(row, table) for row in read_motor_csv(tmp_path / "m.csv").values]
    dropped = int(err.split("dropped ")[1].split()[0])
    hits = [w for w in wanted if w in frames]
    assert len(hits) == len(track) - dropped  # every sent song frame arrived exactly as mapped
    assert frames[-1] == expected_targets(default_layout().rest, table)  # ramped back to rest


def test_unopenable_port_is_one_line(tmp_path, capsys):
    from singingbot.io.audio import write_wav

    write_wav(tmp_path / "song.wav", np.zeros(8000), 16000)
    write_motor_csv(MotorTrack(_track(15), 30.0), tmp_path / "m.csv")
    port = tmp_path / "ttyNONE"
    args = ["perform", str(tmp_path / "song.wav"), "--motors", str(tmp_path / "m.csv"), "--robot", "maestro"]
    assert main([*args, "--port", str(port), "--audio-out", "none"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith(f"singingbot perform: error: {port}: cannot open serial port (")


def test_unopenable_port_message(tmp_path):
    robot = make_robot("maestro", MaestroConfig(port=str(tmp_path / "ttyNONE")))
    with pytest.raises(RobotError, match=rf"^{tmp_path / 'ttyNONE'}: cannot open serial port \("):
        robot.connect()


def test_silent_device_is_one_line(tmp_path):
    pty = MaestroPty({12: 24, 13: 12}, answer=False)
    try:
        robot = make_robot("maestro", MaestroConfig(port=pty.path, timeout_s=0.2))
        with pytest.raises(RobotError) as err:
            robot.connect()
        assert str(err.value) == (
            f"{pty.path}: Maestro device 12 Get Errors: no reply within 0.2 s (check the device number, and that "
            "the Maestro's serial mode is USB Dual Port or USB Chained)"
        )
    finally:
        pty.close()


def test_lost_device_mid_song_is_a_robot_error(tmp_path):
    pty = MaestroPty({12: 24, 13: 12})
    robot = make_robot("maestro", MaestroConfig(port=pty.path))
    safe = SafeRobot(robot, fps=30.0, watchdog_s=None)
    safe.connect()
    safe.send_action(default_layout().rest)
    pty.close()  # unplugged
    with pytest.raises(RobotError, match=rf"^{pty.path}: serial device lost \("):
        for _ in range(50):
            safe.send_action(default_layout().rest)
    safe.close(ramp=False)
