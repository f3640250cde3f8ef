"""``--robot sim``: the simulated head; in real time its physics runs in a child process (``perform``, ``mirror``).

:meth:`RealtimeSim.send_action` only stores the command in shared memory (microseconds), so the sender is
never held up by physics. A physics *process* (:mod:`singingbot.robots.sim_physics`; a process, not a
thread, so stepping never holds the sender's GIL) advances the model one frame (1/fps s) per frame of
wall-clock time with the latest command and logs the achieved state per wall-clock frame slot.
``--viewer`` shows MuJoCo's passive viewer, synced from that process (needs a display; works under Xvfb).
``--record`` renders the audience's view *after* the run from the logged states (off the send
path, so a starved machine still sends on time) and muxes the song; ``--achieved-out`` writes the
achieved positions. Both are written by the child to temporary names the parent made
(:class:`~singingbot.io.outputs.AtomicFile`) and renamed by the parent only when the run completed
(``keep_outputs`` still set and no Ctrl-C/SIGTERM held meanwhile); otherwise they are discarded and the child
stops rendering at once, so an older file of the same name stays byte-identical.
The child starts with Ctrl-C and SIGTERM blocked and then ignores them (they reach the whole process group):
the parent decides when to stop, ramps the head to rest and hands the stop on; a signal during the child's
start stops the child there (it has written nothing yet) and then the parent.
With ``SimHeadConfig(realtime=False)`` :func:`make_sim_head` returns the stepped
:class:`~singingbot.sim.hobbs.SimHobbs` instead (``play``, ``calibrate``, ``latency``, ``dataset``).
"""

import dataclasses
import time
from typing import Any

import numpy as np

from singingbot.errors import RobotError
from singingbot.io.outputs import AtomicFile
from singingbot.robot_interface.config import RobotConfig
from singingbot.robot_interface.robot import Robot
from singingbot.signals import interrupt_pending, signals_blocked
from singingbot.sim.head_config import SimHeadConfig


def make_sim_head(config: RobotConfig) -> Robot:
    """The ``sim`` backend: :class:`RealtimeSim` if ``config.realtime`` else a stepped ``SimHobbs``."""
    if not isinstance(config, SimHeadConfig):
        config = SimHeadConfig.from_fields(**config.as_fields())
    if config.realtime:
        return RealtimeSim(config)
    from singingbot.sim.hobbs import SimHobbs

    return SimHobbs.from_config(config)


def start_holding_stop_signals(process: Any) -> None:
    """Start ``process`` (a spawned ``multiprocessing.Process``) with Ctrl-C and SIGTERM blocked in it.

    The child inherits the blocked mask across fork and exec, so a signal sent to the process group while it
    imports and unpickles stays pending there until :func:`~singingbot.robots.sim_physics.run_physics` ignores
    it. Here the signal is held (:func:`~singingbot.signals.signals_blocked`) and raised when the start is over.
    The resource tracker is started first: launching it unblocks both signals in the caller, which inside the
    block would leave the child unprotected.
    """
    from multiprocessing import resource_tracker

    resource_tracker.ensure_running()
    with signals_blocked():
        process.start()


class RealtimeSim(Robot):
    """The simulated head in real time; physics runs in a child process (:mod:`singingbot.robots.sim_physics`).

    Attributes (after :meth:`disconnect`)
    ----------
    achieved : (F, n_motors) achieved positions, one row per 1/fps of wall-clock time from the song's start
    commands : (F, n_motors) the command each of those frames ran with
    late_frames : frame slots the physics missed (it fell behind; the log repeats the state)
    recorded : frames written to ``record``
    """

    name = "sim"
    START_TIMEOUT_S = 300.0

    config_class = SimHeadConfig
    config: SimHeadConfig

    def __init__(self, config: SimHeadConfig | None = None):
        super().__init__(config)
        import multiprocessing as mp

        self._mp = mp.get_context("spawn")
        n = self.layout.n_motors
        self._command = self._mp.RawArray("d", n)
        self._achieved_now = self._mp.RawArray("d", n)
        self._t0 = self._mp.RawValue("d", 0.0)
        self._song_start = self._mp.RawValue("d", 0.0)
        self._stop = self._mp.Event()
        self._keep = self._mp.RawValue("b", 1)
        self._outputs: list[AtomicFile] = []
        self._process: Any = None
        self._conn: Any = None
        self.achieved = np.zeros((0, n))
        self.commands = np.zeros((0, n))
        self.late_frames = 0
        self.song_start_frame = 0
        self.recorded = 0

    @property
    def is_connected(self) -> bool:
        return self._process is not None

    def connect(self) -> None:
        """Start the physics process (loads and settles the model at rest, opens the viewer if asked)."""
        np.frombuffer(self._command, dtype=np.float64)[:] = self.layout.rest
        child_config = self._stage_outputs()
        self._keep.value = 1
        parent, child = self._mp.Pipe()
        self._process = self._mp.Process(
            target=_physics_entry,
            args=(child, child_config, self._command, self._achieved_now, self._stop, self._t0, self._song_start),
            kwargs={"keep": self._keep},
            name="singingbot-sim-physics",
            daemon=True,
        )
        self._conn = parent
        try:
            start_holding_stop_signals(self._process)
        except BaseException:  # a Ctrl-C or SIGTERM held during the start: the child is only starting
            self._abandon_child()
            raise
        try:
            message = self._receive(self.START_TIMEOUT_S, "starting")
        except BaseException:  # stopped while the child imports and unpickles: kill it before our locks go
            self._abandon_child()
            raise
        if message[0] != "ready":
            self._process.join(timeout=5)
            self._process = None
            self._discard_outputs()
            raise RobotError(f"--robot sim: the physics process failed: {message[1].splitlines()[0]}")

    def _abandon_child(self) -> None:
        """Stop a child that has not reported yet: it has written nothing, so it is killed, not waited for."""
        self._keep.value = 0
        self._stop.set()
        if self._process.pid is not None:  # started (the start itself may be what failed)
            self._process.kill()
            self._process.join(timeout=30)
        self._process = None
        self._conn.close()
        self._discard_outputs()

    def _stage_outputs(self) -> SimHeadConfig:
        """Temporary files for ``record`` / ``achieved_out``; the config the child writes them with."""
        self._discard_outputs()
        changes = {}
        for field in ("record", "achieved_out"):
            path = getattr(self.config, field)
            if path is not None:
                staged = AtomicFile(path)
                self._outputs.append(staged)
                changes[field] = staged.tmp
        return dataclasses.replace(self.config, **changes)

    def _discard_outputs(self) -> None:
        for staged in self._outputs:
            staged.discard()
        self._outputs = []

    def _receive(self, timeout: float, what: str) -> tuple:
        deadline = time.monotonic() + timeout
        while not self._conn.poll(0.05):
            if interrupt_pending() or not self.keep_outputs:  # a held Ctrl-C: stop rendering, write nothing
                self._keep.value = 0
            if not self._process.is_alive() and not self._conn.poll(0):
                return ("error", f"the physics process exited with code {self._process.exitcode}")
            if time.monotonic() > deadline:
                self._process.kill()
                raise RobotError(f"--robot sim: the physics process did not answer within {timeout:g} s ({what})")
        try:
            return self._conn.recv()
        except EOFError:
            return ("error", f"the physics process exited with code {self._process.exitcode}")

    def send_action(self, command: np.ndarray) -> np.ndarray:
        """Set the command the physics runs with from its next frame on (no lock: see sim_physics); returns it."""
        command = np.array(command, dtype=float)
        if self._process is None or not self._process.is_alive():
            raise RobotError("--robot sim: the physics process is not running")
        np.frombuffer(self._command, dtype=np.float64)[:] = command
        return command

    def on_song_start(self) -> None:
        """Called by the runtime when the song starts: the recording and ``achieved_out`` begin here."""
        self._song_start.value = time.monotonic()

    def get_observation(self) -> dict[str, Any]:
        """``{"motor_positions": (n_motors,)}`` achieved at the last physics frame."""
        return {"motor_positions": np.frombuffer(self._achieved_now, dtype=np.float64).copy()}

    def disconnect(self) -> None:
        """Stop physics; the child writes ``achieved_out`` and renders ``record`` from its log, then exits."""
        if self._process is None:
            self._discard_outputs()
            return
        if not self.keep_outputs or interrupt_pending():
            self._keep.value = 0
        self._stop.set()
        message: tuple = ("error", "it did not answer")
        try:
            message = self._receive(self.START_TIMEOUT_S + 10 * self.config.fps, "finishing")
            if message[0] == "ready":  # stopped while it was still starting: it stops right after
                message = self._receive(self.START_TIMEOUT_S, "finishing")
            if message[0] == "done":
                result = message[1]
                self.achieved, self.commands = result["achieved"], result["commands"]
                self.late_frames, self.song_start_frame = result["late_frames"], result["song_start_frame"]
                self.recorded = result.get("recorded", 0)
        finally:
            self._process.join(timeout=30)
            self._process = None
            self._conn.close()
            if message[0] == "done" and self.keep_outputs and self._keep.value and not interrupt_pending():
                for staged in self._outputs:
                    staged.commit()
                self._outputs = []
            self._discard_outputs()
        if message[0] != "done":
            raise RobotError(f"--robot sim: the physics process failed: {message[1].splitlines()[0]}")


def missed_frames_note(robot: Robot, prog: str) -> str | None:
    """The line a live command prints when the real-time sim fell behind (None when it did not, or not a sim)."""
    missed = robot.late_frames
    if not missed:
        return None
    return (
        f"{prog}: the sim's physics missed {missed} frame slots (this machine could not step it in real time; "
        "the recording repeats those frames)"
    )


def _physics_entry(*args: Any, keep: Any = None) -> None:  # sim_physics is imported in the child only
    from singingbot.robots.sim_physics import run_physics

    run_physics(*args, keep=keep)
