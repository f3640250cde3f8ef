"""``--robot sim``: the MuJoCo head, stepped in real time in its own thread (for ``perform``).

:meth:`RealtimeSim.send_action` only stores the command (microseconds), so the sender is never held up
by physics. A physics thread advances the model one frame (1/fps s) per frame of wall-clock time with
the latest command, catching up without sleeping if it fell behind, and logs the achieved state.
``--viewer`` shows MuJoCo's passive viewer, synced from that thread (needs a display; works under Xvfb).
``--record`` renders the audience's view *after* the run from the logged states (off the send
path, so a starved machine still sends on time) and muxes the song; ``--achieved-out`` writes the
achieved positions. With ``RobotOptions(realtime=False)`` the factory returns the stepped
:class:`~singingbot.sim.hobbs.SimHobbs` instead (``play``, ``calibrate``, ``latency``, ``dataset``).
"""

import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

from singingbot.robots.base import Robot
from singingbot.robots.options import RobotOptions


def make_sim(options: RobotOptions) -> Robot:
    """The ``sim`` backend: :class:`RealtimeSim` if ``options.realtime`` else a stepped ``SimHobbs``."""
    if options.realtime:
        return RealtimeSim(options)
    from singingbot.sim.hobbs import SimHobbs

    return SimHobbs.from_options(options)


class RealtimeSim(Robot):
    """The simulated head in real time.

    Attributes (after :meth:`disconnect`)
    ----------
    achieved : (F, n_motors) achieved positions, one row per physics frame
    commands : (F, n_motors) the command each physics frame ran with
    late_frames : wall-clock frame slots the physics missed (it fell behind; the log repeats the state)
    """

    name = "sim"

    def __init__(self, options: RobotOptions | None = None):
        super().__init__(options)
        from singingbot.sim.hobbs import SimHobbs

        self.sim = SimHobbs(
            self.options.size, self.options.fps, self.options.seed, render=False, robot_config=self.options.robot_config
        )
        self._lock = threading.Lock()  # guards self._command
        self._state_lock = threading.Lock()  # guards the MuJoCo data
        self._command = self.layout.rest.copy()
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()
        self._qpos: list[np.ndarray] = []
        self._achieved: list[np.ndarray] = []
        self._commands: list[np.ndarray] = []
        self.late_frames = 0
        self.song_start_frame = 0
        self.viewer: Any = None
        self._viewer_threads: set[threading.Thread] = set()
        self.error: BaseException | None = None

    @property
    def is_connected(self) -> bool:
        return self._thread is not None

    def connect(self) -> None:
        """Load and settle the model at rest, open the viewer if asked, start the physics thread."""
        self.sim.connect()
        if self.options.viewer:
            import mujoco
            import mujoco.viewer

            before = set(threading.enumerate())
            self.viewer = mujoco.viewer.launch_passive(
                self.sim.model, self.sim.data, show_left_ui=False, show_right_ui=False
            )
            self._viewer_threads = set(threading.enumerate()) - before
            front = mujoco.mj_name2id(self.sim.model, mujoco.mjtObj.mjOBJ_CAMERA, "front")
            with self.viewer.lock():
                if front >= 0:  # the audience's view, as --record renders it
                    self.viewer.cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
                    self.viewer.cam.fixedcamid = front
            self.viewer.sync()
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, name="singingbot-sim-physics", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        """One physics frame per 1/fps of wall-clock time, logged per wall-clock frame slot.

        If stepping falls behind (a starved machine), the sim runs in slow motion and the slots it
        missed repeat the latest state, so the log (and the recording) stays on the wall clock.
        """
        period = 1.0 / self.options.fps
        t0 = time.monotonic()
        filled = 0
        try:
            while not self._stop.is_set():
                delay = t0 + filled * period - time.monotonic()
                if delay > 0 and self._stop.wait(delay):
                    break
                with self._lock:
                    command = self._command.copy()
                with self._state_lock:
                    if self.viewer is not None:
                        with self.viewer.lock():
                            self.sim.send_action(command)
                    else:
                        self.sim.send_action(command)
                    slots = max(filled + 1, int((time.monotonic() - t0) / period) + 1)
                    qpos, achieved = self.sim.data.qpos.copy(), self.sim.motor_positions()
                    for _ in range(slots - filled):
                        self._qpos.append(qpos)
                        self._achieved.append(achieved)
                        self._commands.append(command)
                    self.late_frames += slots - filled - 1
                    filled = slots
                if self.viewer is not None and self.viewer.is_running():
                    self.viewer.sync()
        except BaseException as exc:  # reported by send_action / disconnect
            self.error = exc

    def send_action(self, command: np.ndarray) -> np.ndarray:
        """Set the command the physics runs with from the next physics frame on; returns it."""
        if self.error is not None:
            raise RuntimeError(f"sim physics thread failed: {self.error}") from self.error
        command = np.array(command, dtype=float)
        with self._lock:
            self._command = command
        return command

    def on_song_start(self) -> None:
        """Called by the runtime when the song starts: the recording and ``achieved_out`` begin here."""
        with self._state_lock:
            self.song_start_frame = len(self._qpos)

    def get_observation(self) -> dict[str, Any]:
        """``{"motor_positions": (n_motors,)}`` achieved now."""
        with self._state_lock:
            return {"motor_positions": self.sim.motor_positions()}

    @property
    def achieved(self) -> np.ndarray:
        """(F, n_motors) achieved positions from the song's start (all frames if it never started)."""
        return np.array(self._achieved[self.song_start_frame :]).reshape(-1, self.layout.n_motors)

    @property
    def commands(self) -> np.ndarray:
        """(F, n_motors) the command each physics frame ran with, from the song's start."""
        return np.array(self._commands[self.song_start_frame :]).reshape(-1, self.layout.n_motors)

    def disconnect(self) -> None:
        """Stop physics, close the viewer, then write ``achieved_out`` and render ``record`` from the log."""
        if self._thread is None:
            return
        self._stop.set()
        self._thread.join()
        self._thread = None
        if self.viewer is not None:
            self.viewer.close()
            for thread in self._viewer_threads:  # its last frame must be done before GLFW terminates at exit
                thread.join(timeout=5.0)
            self.viewer = None
        try:
            if self.options.achieved_out is not None:
                from singingbot.tracks import MotorTrack, write_motor_csv

                track = MotorTrack(self.achieved, self.options.fps, {"source": "RealtimeSim achieved positions"})
                write_motor_csv(track, self.options.achieved_out)
            if self.options.record is not None:
                self.render_log(self.options.record, audio=self.options.record_audio)
        finally:
            self.sim.disconnect()

    def render_log(self, out_mp4: str | Path, *, audio: str | Path | None = None) -> int:
        """Render the logged physics states to ``out_mp4`` (H.264, ``size`` px, ``fps``), with ``audio``.

        Returns the number of frames written. Runs after the performance, from ``qpos`` only (the
        skin's vertex bodies are part of ``qpos``, so ``mj_forward`` restores the face exactly).
        """
        import mujoco

        from singingbot.io.video import Mp4Writer
        from singingbot.sim.hobbs import load_model
        from singingbot.sim.render import OffscreenRenderer

        model = load_model(self.sim._model_path)
        data = mujoco.MjData(model)
        renderer = OffscreenRenderer(model, self.options.size)
        try:
            with Mp4Writer(out_mp4, self.options.fps, self.options.size, self.options.size, audio=audio) as writer:
                for qpos in self._qpos[self.song_start_frame :]:
                    data.qpos[:] = qpos
                    mujoco.mj_forward(model, data)
                    writer.write(renderer.render(data))
        finally:
            renderer.close()
        return len(self._qpos) - self.song_start_frame
