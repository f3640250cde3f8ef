"""Rerun recording of a mirror run: the source frames, the read blendshapes, the commands and the latency.

Entity layout (timeline ``time`` = source seconds, ``frame`` = source frame number), next to
:mod:`singingbot.viz.rerun_log`'s names:

- ``source/frame``: each processed input frame (JPEG),
- ``blendshapes/<arkit name>``, ``head_pose/<name>`` (radians): what MediaPipe read (after the lost-face rule),
- ``motors/command/<motor>``: the command sent, in [0, 1],
- ``latency/ms``: frame arrival -> command sent.

The file is written under a temporary name in the same folder and renamed by :meth:`MirrorTrace.close`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from singingbot.mirror.runtime import FrameLog
from singingbot.motor_layout import default_layout
from singingbot.viz.rerun_log import APP_ID
from singingbot.viz.rerun_sdk import RrdFile, rr
from singingbot.vocabulary import ARKIT_NAMES, HEAD_POSE_NAMES


class MirrorTrace:
    """Log a mirror run to ``path`` (.rrd)."""

    def __init__(self, path: str | Path, *, jpeg_quality: int = 75):
        self.path = Path(path)
        self.rec = rr.RecordingStream(APP_ID)
        self._file = RrdFile(self.rec, self.path)
        self.jpeg_quality = jpeg_quality

    def log_frame(self, index: int, t: float, rgb: np.ndarray) -> None:
        """One processed source frame."""
        self.rec.set_time("frame", sequence=index)
        self.rec.set_time("time", duration=t)
        self.rec.log("source/frame", rr.Image(rgb).compress(jpeg_quality=self.jpeg_quality))

    def _columns(self, entity: str, times: np.ndarray, frames: np.ndarray, values: np.ndarray) -> None:
        idx = [rr.TimeColumn("time", duration=times), rr.TimeColumn("frame", sequence=frames)]
        self.rec.send_columns(entity, indexes=idx, columns=rr.Scalars.columns(scalars=values))

    def log_run(self, log: FrameLog) -> None:
        """The per-frame scalars of a finished run."""
        if not log.t:
            return
        t, frames = np.array(log.t), np.array(log.index)
        weights, pose, cmd = np.array(log.weights), np.array(log.head_pose), np.array(log.command)
        self._columns("latency/ms", t, frames, np.array(log.latency_s) * 1000.0)
        for j, name in enumerate(ARKIT_NAMES):
            self._columns(f"blendshapes/{name}", t, frames, weights[:, j])
        for j, name in enumerate(HEAD_POSE_NAMES):
            self._columns(f"head_pose/{name}", t, frames, pose[:, j])
        for j, name in enumerate(default_layout().motor_names):
            self._columns(f"motors/command/{name}", t, frames, cmd[:, j])

    def close(self, *, keep: bool = True) -> None:
        """Finish the file and rename it into place (``keep=False``: delete it)."""
        try:
            if keep:
                self._file.close()  # a full disk: OutputPathError, no file left
            else:
                self._file.abort()
        finally:
            self.rec.disconnect()
