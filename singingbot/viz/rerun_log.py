"""Write a rerun recording (.rrd) of a robot run: motor traces, frames, audio and blendshapes on one timeline.

Entity layout (timeline ``time`` in seconds, plus ``frame`` as a sequence):

- ``motors/command/<motor>`` and ``motors/achieved/<motor>``: scalars in [0, 1],
- ``blendshapes/<arkit name>`` and ``head_pose/<name>`` (radians), when a BlendshapeTrack drove the run,
- ``robot/frame``: the rendered frames (JPEG-compressed),
- ``audio/song``: the song as an audio asset starting at t = 0 (rerun-sdk 0.24-0.26 have no audio asset: skipped with one line),
  and ``audio/envelope`` (RMS per frame).
"""

import os
import sys
from pathlib import Path

import numpy as np

from singingbot.io.audio import load_audio
from singingbot.tracks import BlendshapeTrack, MotorTrack
from singingbot.viz.rerun_sdk import RrdFile, rr
from singingbot.vocabulary import ARKIT_NAMES, HEAD_POSE_NAMES

APP_ID = "singingbot"


def display_available() -> bool:
    """True if a graphical display seems to exist (X11 or Wayland)."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class RerunRecorder:
    """Accumulate one run and write it to ``path`` (and optionally a spawned viewer).

    Parameters
    ----------
    path : Path or None
        Output ``.rrd`` file.
    spawn : bool
        Also open the rerun viewer; only where a display exists (otherwise one stderr line saying what
        is still written: the ``.rrd`` if ``path`` is given, else nothing).
    jpeg_quality : int
        Quality of the logged frames.
    """

    def __init__(self, path: str | Path | None, spawn: bool = False, jpeg_quality: int = 80):
        self.path = Path(path) if path is not None else None
        viewer = spawn and display_available()
        if spawn and not viewer:
            kept = f"writing {self.path} only" if self.path is not None else "nothing is recorded (add --rrd FILE)"
            print(f"rerun: --spawn needs a display (DISPLAY/WAYLAND_DISPLAY unset); {kept}", file=sys.stderr)
        # with neither a file nor a viewer, a disabled stream drops the logs instead of buffering them
        self.rec = rr.RecordingStream(APP_ID, default_enabled=viewer or self.path is not None)
        self.jpeg_quality = jpeg_quality
        if viewer:
            self.rec.spawn()
        # streamed to a temporary name; renamed onto ``path`` by close()
        self._file = RrdFile(self.rec, self.path) if self.path is not None else None

    def log_frame(self, index: int, t: float, rgb: np.ndarray) -> None:
        """One rendered frame at time ``t`` seconds."""
        self.rec.set_time("frame", sequence=index)
        self.rec.set_time("time", duration=t)
        self.rec.log("robot/frame", rr.Image(rgb).compress(jpeg_quality=self.jpeg_quality))

    def _columns(self, entity: str, times: np.ndarray, values: np.ndarray) -> None:
        idx = [rr.TimeColumn("time", duration=times), rr.TimeColumn("frame", sequence=np.arange(len(times)))]
        self.rec.send_columns(entity, indexes=idx, columns=rr.Scalars.columns(scalars=values))

    def log_motors(self, kind: str, track: MotorTrack) -> None:
        """Every motor's trace of ``track`` (Hobbs: 32) under ``motors/<kind>/``, named by the track's layout."""
        for j, name in enumerate(track.layout.motor_names):
            self._columns(f"motors/{kind}/{name}", track.times, track.values[:, j])

    def log_blendshapes(self, track: BlendshapeTrack) -> None:
        """The 52 ARKit weights and head pose of the driving track."""
        for j, name in enumerate(ARKIT_NAMES):
            self._columns(f"blendshapes/{name}", track.times, track.weights[:, j])
        for j, name in enumerate(HEAD_POSE_NAMES):
            self._columns(f"head_pose/{name}", track.times, track.head_pose[:, j])

    def log_audio(self, song: str | Path, fps: float) -> None:
        """The song file (playable in the viewer) and its per-frame RMS envelope."""
        song = Path(song)
        self.rec.set_time("time", duration=0.0)
        self.rec.set_time("frame", sequence=0)
        if hasattr(rr, "AssetAudio"):
            self.rec.log("audio/song", rr.AssetAudio(path=song), static=False)
        else:  # rerun-sdk 0.24-0.26 (LeRobot 0.4 allows <0.27) has no audio asset; the rest is recorded
            print(
                f"rerun: rerun-sdk {rr.__version__} has no audio asset (rr.AssetAudio); "
                f"{self.path or 'the recording'} has the song's envelope but not its audio",
                file=sys.stderr,
            )
        sr = 16000
        x = load_audio(song, sample_rate=sr)
        hop = max(1, int(round(sr / fps)))
        n = len(x) // hop
        if n:
            env = np.sqrt((x[: n * hop].reshape(n, hop).astype(np.float64) ** 2).mean(axis=1))
            self._columns("audio/envelope", np.arange(n) / fps, env)

    def close(self) -> None:
        """Flush and finish the recording, then rename it onto ``path``."""
        try:
            if self._file is not None:
                self._file.close()  # a full disk: OutputPathError, no file left
            self.rec.disconnect()
        except BaseException:
            self.abort()
            raise

    def abort(self) -> None:
        """Stop recording and remove the temporary file: ``path`` keeps its old content or stays absent."""
        try:
            self.rec.disconnect()
        except Exception:  # already disconnected or broken: the temporary file is removed anyway
            pass
        if self._file is not None:
            self._file.abort()
