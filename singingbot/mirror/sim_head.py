"""The simulated head stepped on the run's clock on its own thread, optionally recording what the audience sees.

Interim: this stands in for the perform branch's real-time ``sim`` robot backend until it is merged.

A servo controller holds its last target between commands; so does this head: :meth:`send_action` only
stores the target with its clock time (it returns at once), and a thread advances the physics one frame
(1/fps s) per tick, tick k using the last target sent before ``k / fps`` on the clock. With ``record`` every
tick is rendered and encoded (H.264, with the given audio from clock 0), so frame k of the recording is
the head at ``k / fps`` s. When the machine is too slow for physics + rendering in real time the thread
falls behind but stays correct (it replays the targets by their times), and :meth:`disconnect` waits until
it has simulated up to the moment of the last command; the wait is reported as :attr:`catch_up_s`.
"""

from __future__ import annotations

import bisect
import os
import threading
import time
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

import numpy as np

from singingbot.robot import N_MOTORS, RobotConfig, load_robot_config

MAX_SLEEP_S = 0.005


class RealtimeSimHead:
    """MuJoCo Hobbs with a LeRobot-like interface, advancing in real time.

    Parameters
    ----------
    fps : float
        Physics frames (and recorded frames) per second.
    size : int
        Rendered frame size (even).
    record : Path, optional
        Write an mp4 of the run here (via a temporary name in the same folder, renamed when complete).
    audio : Path, optional
        Audio muxed into the recording, starting at clock 0.
    seed : int
        SimHobbs seed.
    robot_config : Path, optional
        Robot YAML (default ``configs/hobbs.yaml``).
    viewer : bool
        Also show the head in MuJoCo's passive viewer window (needs a display).
    """

    def __init__(
        self,
        fps: float,
        *,
        size: int = 256,
        record: str | Path | None = None,
        audio: str | Path | None = None,
        seed: int = 0,
        robot_config: str | Path | None = None,
        viewer: bool = False,
    ):
        self.fps, self.size, self.seed = float(fps), int(size), int(seed)
        self.record = Path(record) if record is not None else None
        self.audio = Path(audio) if audio is not None else None
        self.config: RobotConfig = load_robot_config(robot_config)
        self._robot_config = robot_config
        self.viewer = viewer
        self._times: list[float] = []
        self._targets: list[np.ndarray] = []
        self._end_time: float | None = None
        self._lock = threading.Lock()
        self._ready = threading.Event()
        self._thread: threading.Thread | None = None
        self._error: BaseException | None = None
        self._clock: Callable[[], float] | None = None
        self._start_evt = threading.Event()
        self._positions = self.config.rest.copy()
        self._keep_recording = True
        self.frames_stepped = 0
        self.catch_up_s = 0.0

    @property
    def action_features(self) -> dict[str, type]:
        return {m.name: float for m in self.config.motors}

    # ------------------------------------------------------------------ lifecycle
    def connect(self) -> None:
        """Load the model (and renderer) on the physics thread and settle at rest; raises what loading raised."""
        self._thread = threading.Thread(target=self._run, name="singingbot-sim", daemon=True)
        self._thread.start()
        self._ready.wait()
        if self._error is not None:
            self._thread.join()
            raise self._error

    def start(self, clock: Callable[[], float]) -> None:
        """Begin ticking: tick k runs when ``clock()`` reaches ``k / fps``."""
        self._clock = clock
        self._start_evt.set()

    def send_action(self, command: np.ndarray) -> np.ndarray:
        """Set the target all servos move to from the next tick on; returns it."""
        cmd = np.array(command, dtype=np.float64)
        if cmd.shape != (N_MOTORS,):
            raise ValueError(f"expected {N_MOTORS} commands, got shape {cmd.shape}")
        now = self._clock() if self._clock is not None else 0.0
        with self._lock:
            self._times.append(now)
            self._targets.append(cmd)
        return cmd

    def _target_at(self, t: float) -> np.ndarray:
        with self._lock:
            i = bisect.bisect_right(self._times, t) - 1
            return self._targets[i] if i >= 0 else self.config.rest

    def get_observation(self) -> dict[str, np.ndarray]:
        """``{"motor_positions": (32,)}``: achieved positions after the latest tick."""
        with self._lock:
            return {"motor_positions": self._positions.copy()}

    def discard_recording(self) -> None:
        """The run failed: delete the recording at :meth:`disconnect` instead of renaming it into place."""
        self._keep_recording = False

    def disconnect(self) -> None:
        """Simulate up to the last command, finish the recording (rename into place), release the model."""
        t0 = time.perf_counter()
        with self._lock:
            self._end_time = max(self._times[-1] if self._times else 0.0, self._clock() if self._clock else 0.0)
        self._start_evt.set()
        if self._thread is not None:
            self._thread.join()
            self._thread = None
        self.catch_up_s = time.perf_counter() - t0
        if self._error is not None:
            error, self._error = self._error, None
            raise error

    # ------------------------------------------------------------------ physics thread
    def _run(self) -> None:
        from singingbot.sim.hobbs import SimHobbs

        # What the audience sees may lag (it catches up); the frame -> command path must not wait for it.
        try:
            os.setpriority(os.PRIO_PROCESS, threading.get_native_id(), min(19, os.getpriority(os.PRIO_PROCESS, 0) + 5))
        except OSError:
            pass
        try:
            sim = SimHobbs(size=self.size, fps=self.fps, seed=self.seed, render=self.record is not None,
                           robot_config=self._robot_config)  # fmt: skip
            sim.connect()
        except BaseException as exc:  # noqa: BLE001 - re-raised by connect()
            self._error = exc
            self._ready.set()
            return
        self._ready.set()
        try:
            self._tick_loop(sim)
        except BaseException as exc:  # noqa: BLE001 - re-raised by disconnect()
            self._error = exc
        finally:
            sim.disconnect()

    def _tick_loop(self, sim: object) -> None:
        from singingbot.io.video import Mp4Writer

        self._start_evt.wait()
        if self._clock is None:  # disconnected before start
            return
        writer = None
        tmp = None
        if self.record is not None:
            tmp = self.record.with_name(f".{self.record.stem}.partial-{os.getpid()}{self.record.suffix}")
            writer = Mp4Writer(tmp, self.fps, self.size, self.size, audio=self.audio)
        window = None
        if self.viewer:
            import mujoco.viewer

            window = mujoco.viewer.launch_passive(sim.model, sim.data, show_left_ui=False, show_right_ui=False)
        pool = ThreadPoolExecutor(max_workers=1)
        encoding: Future | None = None
        period = 1.0 / self.fps
        k = 0
        try:
            while True:
                due = k * period
                with self._lock:
                    end = self._end_time
                if end is not None and due > end:
                    break
                wait = due - self._clock()
                if wait > 0 and end is None:
                    time.sleep(min(wait, MAX_SLEEP_S))
                    continue
                sim.send_action(self._target_at(due))
                positions = sim.motor_positions()
                with self._lock:
                    self._positions = positions
                if window is not None and window.is_running():
                    window.sync()
                if writer is not None:
                    frame = sim.render()
                    if encoding is not None:
                        encoding.result()
                    encoding = pool.submit(writer.write, frame)
                k += 1
                self.frames_stepped = k
            if encoding is not None:
                encoding.result()
            if writer is not None:
                writer.close()
                writer = None
                if self._keep_recording:
                    os.replace(tmp, self.record)
        finally:
            pool.shutdown(wait=True)
            if window is not None:
                window.close()
            if writer is not None:  # failed mid-way: drop the partial file
                writer._container.close()
            if tmp is not None and tmp.exists():
                tmp.unlink()
