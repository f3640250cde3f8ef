"""The stepped simulated head of a lockstep run, recording one rendered frame per command.

In lockstep (``--lockstep``) one command is sent per source frame and the stepped
:class:`~singingbot.sim.hobbs.SimHobbs` advances exactly one frame (1/fps s) of physics per command, so
frame k of the recording is the head after the command of source frame k (the ramp to rest follows).
The mp4 is written by :class:`~singingbot.io.video.Mp4Writer` under a temporary name in the same folder and
renamed when the run completes (discarded when ``keep_outputs`` was cleared: a failed run).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from singingbot.robot_interface.robot import Robot
from singingbot.sim.head_config import SimHeadConfig


class RecordingSim(Robot):
    """A stepped SimHobbs that renders and encodes a frame after each command (``config.record``, optional)."""

    name = "sim"
    config_class = SimHeadConfig
    config: SimHeadConfig

    def __init__(self, config: SimHeadConfig):
        super().__init__(config)
        from singingbot.sim.hobbs import SimHobbs

        self.sim = SimHobbs.from_config(config, render=config.record is not None)
        self._writer: Any = None

    @property
    def is_connected(self) -> bool:
        return self.sim.is_connected

    def connect(self) -> None:
        self.sim.connect()
        record = self.config.record
        if record is not None:
            from singingbot.io.video import Mp4Writer

            size = self.config.size
            self._writer = Mp4Writer(record, self.config.fps, size, size, audio=self.config.record_audio)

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
                if self.keep_outputs:
                    writer.close()
                else:
                    writer.abort()
        finally:
            self.sim.disconnect()
