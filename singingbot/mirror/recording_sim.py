"""The stepped simulated head of a lockstep run, recording one rendered frame per command.

In lockstep (``--lockstep``) one command is sent per source frame and the stepped
:class:`~singingbot.sim.hobbs.SimHobbs` advances exactly one frame (1/fps s) of physics per command, so
frame k of the recording is the head after the command of source frame k (the ramp to rest follows).
The mp4 is written under a temporary name in the same folder and renamed when the run completes.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from singingbot.robots.base import Robot
from singingbot.robots.options import RobotOptions


class RecordingSim(Robot):
    """A stepped SimHobbs that renders and encodes a frame after each command (``options.record``, optional)."""

    name = "sim"

    def __init__(self, options: RobotOptions):
        super().__init__(options)
        from singingbot.sim.hobbs import SimHobbs

        self.sim = SimHobbs.from_options(options, render=options.record is not None)
        self._writer: Any = None
        self._tmp: Path | None = None
        self.keep_recording = True

    @property
    def is_connected(self) -> bool:
        return self.sim.is_connected

    def connect(self) -> None:
        self.sim.connect()
        record = self.options.record
        if record is not None:
            from singingbot.io.video import Mp4Writer

            self._tmp = record.with_name(f".{record.stem}.partial-{os.getpid()}{record.suffix}")
            size = self.options.size
            self._writer = Mp4Writer(self._tmp, self.options.fps, size, size, audio=self.options.record_audio)

    def send_action(self, command: np.ndarray) -> np.ndarray:
        sent = self.sim.send_action(command)
        if self._writer is not None:
            self._writer.write(self.sim.render())
        return sent

    def get_observation(self) -> dict[str, Any]:
        return {"motor_positions": self.sim.motor_positions()}

    def disconnect(self) -> None:
        try:
            if self._writer is not None:
                writer, self._writer = self._writer, None
                writer.close()
                if self.keep_recording:
                    os.replace(self._tmp, self.options.record)
        finally:
            if self._tmp is not None and self._tmp.exists():
                self._tmp.unlink()
            self.sim.disconnect()
