"""The real-time sim's physics process: steps the MuJoCo head in wall-clock time, apart from the sender.

Runs in a child process (``spawn``) so that stepping (and the viewer, and rendering the recording)
never holds the sender's GIL. Shared with the parent: the latest command and the achieved positions
(arrays of doubles written without a lock: each value is written atomically, so a reader sees for every
motor either the old or the new value, both safe), the stop event and the physics start time. Over the
pipe: ``("ready",)`` or ``("error", text)`` after loading; after stopping, ``("done", log)``.
"""

import contextlib
import os
import signal
import time
import traceback
from dataclasses import dataclass, field
from typing import Any

import numpy as np


class _Abandoned(Exception):
    """The parent cleared ``keep`` while the recording was rendered: the run failed or was interrupted."""


@dataclass
class _Log:
    """What the stepping loop logged, one entry per wall-clock frame slot."""

    qpos: list = field(default_factory=list)
    achieved: list = field(default_factory=list)
    commands: list = field(default_factory=list)
    late: int = 0
    start: float = 0.0


def _send(conn: Any, message: tuple) -> bool:
    """Send ``message`` to the parent; False when the parent is gone (then there is nobody to tell)."""
    try:
        conn.send(message)
    except (BrokenPipeError, ConnectionResetError, EOFError):
        return False
    return True


def run_physics(
    conn: Any, config: Any, command: Any, achieved: Any, stop: Any, t0: Any, song_start: Any, *, keep: Any = None
) -> None:
    """Child-process entry: load, settle, step one frame per 1/fps of wall-clock time until ``stop``.

    ``keep`` (a shared flag, None: always) says whether the outputs are still wanted; cleared, nothing is written.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides when to stop (ramps to rest first)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM})  # blocked by the parent at start

    def wanted() -> bool:
        return keep is None or bool(keep.value)

    try:  # SimHeadConfig.physics_nice (-10 is ~9x the CPU share of a nice-0 process); ignored where not permitted
        os.setpriority(os.PRIO_PROCESS, 0, int(config.physics_nice))
    except (OSError, AttributeError):
        pass
    try:
        from singingbot.sim.hobbs import SimHobbs

        sim = SimHobbs.from_config(config, render=False)
        sim.connect()
        viewer, viewer_threads = None, set()
        if config.viewer:
            viewer, viewer_threads = _open_viewer(sim)
    except Exception as exc:  # reported by the parent as one line
        _send(conn, ("error", f"{type(exc).__name__}: {exc}"))
        return
    n = sim.layout.n_motors
    cmd_view = np.frombuffer(command, dtype=np.float64, count=n)
    ach_view = np.frombuffer(achieved, dtype=np.float64, count=n)
    ach_view[:] = sim.motor_positions()
    if not _send(conn, ("ready",)):
        return
    try:
        with _live_priority(config.physics_realtime_priority):
            log = _step_until_stopped(sim, viewer, cmd_view, ach_view, stop, t0, period=1.0 / config.fps)
        if log is None:
            return
        if viewer is not None:
            viewer.close()
            for thread in viewer_threads:  # its last frame must be done before GLFW terminates at exit
                thread.join(timeout=5.0)
        result = _write_outputs(sim, log, config, song_start.value, wanted)
        sim.disconnect()
        _send(conn, ("done", result))
    except Exception as exc:
        _send(conn, ("error", f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=3)}"))


def _live_priority(priority: int | None) -> Any:
    """SCHED_FIFO ``priority`` for the live loop (restored after), or nothing when None."""
    if priority is None:
        return contextlib.nullcontext()
    from singingbot.perform.scheduler import sender_priority

    return sender_priority(priority)


def _step_until_stopped(
    sim: Any, viewer: Any, cmd_view: np.ndarray, ach_view: np.ndarray, stop: Any, t0: Any, *, period: float
) -> _Log | None:
    """Step one frame per ``period`` s of wall-clock time with the latest command until ``stop``.

    Returns the log, or None when the parent died (nobody will ever stop us).
    """
    parent = os.getppid()
    log = _Log(start=time.monotonic())
    t0.value = log.start
    filled = 0
    while not stop.is_set():
        if os.getppid() != parent:
            return None
        delay = log.start + filled * period - time.monotonic()
        if delay > 0 and stop.wait(delay):
            break
        cmd = cmd_view.copy()
        if viewer is not None:
            with viewer.lock():
                sim.send_action(cmd)
        else:
            sim.send_action(cmd)
        slots = max(filled + 1, int((time.monotonic() - log.start) / period) + 1)
        qpos, pos = sim.data.qpos.copy(), sim.motor_positions()
        ach_view[:] = pos
        for _ in range(slots - filled):  # missed slots repeat the state: the log stays on the wall clock
            log.qpos.append(qpos)
            log.achieved.append(pos)
            log.commands.append(cmd)
        log.late += slots - filled - 1
        filled = slots
        if viewer is not None and viewer.is_running():
            viewer.sync()
    return log


def _write_outputs(sim: Any, log: _Log, config: Any, song_start: float, wanted: Any) -> dict[str, Any]:
    """The log from the song's start (``song_start``, monotonic s; 0: from the first frame), and the outputs."""
    n = sim.layout.n_motors
    period = 1.0 / config.fps
    first = min(len(log.qpos), int((song_start - log.start) / period)) if song_start > 0 else 0
    first = max(0, first)
    result = {
        "achieved": np.array(log.achieved[first:]).reshape(-1, n),
        "commands": np.array(log.commands[first:]).reshape(-1, n),
        "late_frames": log.late,
        "song_start_frame": first,
    }
    if config.achieved_out is not None and wanted():
        from singingbot.tracks import MotorTrack, write_motor_csv

        achieved_track = MotorTrack(result["achieved"], config.fps, {"source": "sim achieved"}, layout=sim.layout)
        write_motor_csv(achieved_track, config.achieved_out)
    if config.record is not None and wanted():
        try:
            result["recorded"] = render_states(sim, log.qpos[first:], config, wanted=wanted)
        except _Abandoned:
            result["recorded"] = 0
    return result


def _open_viewer(sim: Any) -> tuple[Any, set]:
    import threading

    import mujoco
    import mujoco.viewer

    before = set(threading.enumerate())
    viewer = mujoco.viewer.launch_passive(sim.model, sim.data, show_left_ui=False, show_right_ui=False)
    threads = set(threading.enumerate()) - before
    front = mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_CAMERA, "front")
    with viewer.lock():
        if front >= 0:  # the audience's view, as --record renders it
            viewer.cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
            viewer.cam.fixedcamid = front
    viewer.sync()
    return viewer, threads


def render_states(sim: Any, qpos_log: list, config: Any, *, wanted: Any = None) -> int:
    """Render logged states to ``config.record`` (H.264, ``size`` px, ``fps``) with ``record_audio``.

    From ``qpos`` only: the skin's vertex bodies are part of ``qpos``, so ``mj_forward`` restores the face.
    Returns the number of frames written. ``wanted()`` returning False stops it (no file left; raises _Abandoned).
    """
    import mujoco

    from singingbot.io.video import Mp4Writer
    from singingbot.sim.render import OffscreenRenderer

    model = sim.model
    data = mujoco.MjData(model)
    renderer = OffscreenRenderer(model, config.size)
    try:
        with Mp4Writer(config.record, config.fps, config.size, config.size, audio=config.record_audio) as writer:
            for qpos in qpos_log:
                if wanted is not None and not wanted():
                    raise _Abandoned()
                data.qpos[:] = qpos
                mujoco.mj_forward(model, data)
                writer.write(renderer.render(data))
    finally:
        renderer.close()
    return len(qpos_log)
