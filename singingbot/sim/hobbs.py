"""SimHobbs: the MuJoCo Hobbs head behind a LeRobot-style robot interface.

One :meth:`SimHobbs.send_action` advances one video frame (1/fps s) of physics in fixed substeps. Each
servo behaves like a hobby servo: its internal set-point moves towards the command at no more than the
servo's rated speed (``max_speed_deg_s`` in ``singingbot/data/configs/hobbs.yaml``), and a position loop with a torque limit
(the MJCF position actuator) drives the horn towards the set-point.
"""

from collections.abc import Callable
from pathlib import Path

import mujoco
import numpy as np

from singingbot.errors import InvalidTrackError, MissingResourceError
from singingbot.motor_layout import MotorLayout
from singingbot.paths import models_dir
from singingbot.robot_interface.robot import Robot
from singingbot.sim.head_config import SimHeadConfig

MODEL_FILE = "hobbs/scene.xml"
"""The default model, relative to :func:`singingbot.paths.models_dir`: the scene (camera, lights) around ``hobbs/hobbs.xml``."""
BASE_TIMESTEP = 1.0 / 120.0
STILL_VERTEX_SPEED = 5e-4
"""m/s: a face whose fastest skin vertex moves slower than this over a frame counts as still (see settle_until_still)."""
STILL_HORN_SPEED = 0.005
"""rad/s: likewise for the fastest servo horn."""


def substeps_for(fps: float, *, base_dt: float = BASE_TIMESTEP) -> tuple[int, float]:
    """Physics substeps per frame and the timestep (s) that divides one frame exactly, never above ``base_dt``."""
    n = max(1, int(np.ceil((1.0 / fps) / base_dt - 1e-9)))
    return n, 1.0 / (fps * n)


def load_mjmodel(path: str | Path | None = None) -> mujoco.MjModel:
    """Compile ``singingbot/data/models/hobbs/scene.xml`` (or ``path``)."""
    path = Path(path) if path is not None else models_dir() / MODEL_FILE
    if not path.is_file():
        raise MissingResourceError(f"{path}: Hobbs model not found; regenerate it with python scripts/build_hobbs.py")
    try:
        return mujoco.MjModel.from_xml_path(str(path))
    except ValueError as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else "compile error"
        raise MissingResourceError(f"{path}: MuJoCo cannot compile the model: {first}") from None


class SimHobbs(Robot):
    """Simulated Hobbs head, stepped: each :meth:`send_action` advances one frame of physics (the ``sim``
    backend with ``SimHeadConfig(realtime=False)``; ``singingbot.robots.sim_head.RealtimeSim`` runs it in real time).

    Parameters
    ----------
    size : int
        Rendered frame size in pixels (square, even).
    fps : float
        Frame rate of :meth:`send_action` calls; physics runs ``substeps`` steps per frame.
    seed : int
        Seed of the (optional) servo read-out noise; the physics itself is deterministic.
    render : bool
        Create an off-screen renderer (False: physics only, ``image`` is absent from observations).
    model_path, layout_file : optional overrides of ``singingbot/data/models/hobbs/scene.xml`` and
        ``singingbot/data/configs/hobbs.yaml``.
    layout : MotorLayout, optional
        The motor layout itself (wins over ``layout_file``); the model must have an actuator per motor.
    sensor_noise : float
        Standard deviation (normalized units) of noise added to ``motor_positions``; 0 by default.
    """

    name = "sim"
    config_class = SimHeadConfig

    @classmethod
    def from_config(cls, config: SimHeadConfig, *, render: bool = True) -> "SimHobbs":
        """A stepped sim from the backend config (``size``, ``fps``, ``seed``, ``layout_file``)."""
        return cls(size=config.size, fps=config.fps, seed=config.seed, render=render, layout_file=config.layout_file)

    def __init__(
        self,
        *,
        size: int = 256,
        fps: float = 30.0,
        seed: int = 0,
        render: bool = True,
        model_path: str | Path | None = None,
        layout_file: str | Path | None = None,
        layout: MotorLayout | None = None,
        sensor_noise: float = 0.0,
    ):
        if size <= 0 or size % 2:
            raise ValueError(f"size must be a positive even number of pixels, got {size}")
        if not fps > 0:
            raise ValueError(f"fps must be positive, got {fps}")
        config = SimHeadConfig(
            layout_file=Path(layout_file) if layout_file is not None else None,
            fps=fps,
            size=size,
            seed=seed,
            realtime=False,
        )
        super().__init__(config, layout=layout)
        self.size, self.fps, self.seed, self.sensor_noise = int(size), float(fps), int(seed), float(sensor_noise)
        self._want_render = render
        self._model_path = model_path
        self.substeps, self.timestep = substeps_for(self.fps)
        self.model: mujoco.MjModel | None = None
        self.data: mujoco.MjData | None = None
        self.renderer = None
        self.robot: MotorLayout | None = None
        self.frame = 0

    # ------------------------------------------------------------------ lifecycle
    @property
    def is_connected(self) -> bool:
        return self.model is not None

    def connect(self) -> None:
        """Load the model, create the renderer and settle the face at its rest pose."""
        self.robot = self.layout
        self.model = load_mjmodel(self._model_path)
        self.model.opt.timestep = self.timestep
        self.data = mujoco.MjData(self.model)
        m = self.model
        names = self.layout.motor_names
        ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in names]
        if min(ids) < 0 or m.nu != len(names):
            missing = [n for n, i in zip(names, ids, strict=True) if i < 0]
            raise MissingResourceError(f"model lacks actuators {', '.join(missing) or '(count differs)'}")
        self._act = np.array(ids)
        self._qadr = np.array([m.jnt_qposadr[m.actuator_trnid[i, 0]] for i in ids])
        self._lo = np.array([np.deg2rad(mo.range_deg[0]) for mo in self.robot.motors])
        self._hi = np.array([np.deg2rad(mo.range_deg[1]) for mo in self.robot.motors])
        self._max_step = np.deg2rad([mo.max_speed_deg_s for mo in self.robot.motors]) * self.timestep
        self._rng = np.random.default_rng(self.seed)
        rest = self.robot.rest
        self._setpoint = self._to_rad(rest)
        self._target = self._setpoint.copy()
        self.data.ctrl[self._act] = self._setpoint
        self.data.qpos[self._qadr] = self._setpoint
        mujoco.mj_forward(m, self.data)
        if self._want_render:
            from singingbot.sim.render import OffscreenRenderer

            self.renderer = OffscreenRenderer(m, self.size)
        self.settle(rest, seconds=0.5)
        self.frame = 0
        self._initial = self._save_state()

    def _save_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        spec = mujoco.mjtState.mjSTATE_INTEGRATION  # everything mj_step reads, warm-start included
        state = np.empty(mujoco.mj_stateSize(self.model, spec))
        mujoco.mj_getState(self.model, self.data, state, spec)
        return state, self._setpoint.copy(), self._target.copy()

    def reset(self) -> None:
        """Return to the state :meth:`connect` left (rest, settled), without recompiling the model or the renderer.

        What follows is bit-identical to a fresh ``disconnect(); connect()``: the integration state (warm-start
        included), the servo set-points, the frame counter and the read-out noise generator are restored, and
        the renderer's GL context is made current again (another renderer, e.g. the avatar's, may have taken it).
        """
        if not self.is_connected:
            raise RuntimeError("SimHobbs is not connected; call connect() first")
        if self.renderer is not None:
            self.renderer.make_current()
        state, setpoint, target = self._initial
        mujoco.mj_setState(self.model, self.data, state, mujoco.mjtState.mjSTATE_INTEGRATION)
        self._setpoint[:], self._target[:] = setpoint, target
        mujoco.mj_forward(self.model, self.data)
        self.frame = 0
        self._rng = np.random.default_rng(self.seed)

    def disconnect(self) -> None:
        """Release the renderer and the model."""
        if self.renderer is not None:
            self.renderer.close()
            self.renderer = None
        self.model = self.data = None

    def __enter__(self) -> "SimHobbs":
        self.connect()
        return self

    def __exit__(self, *exc: object) -> None:
        self.disconnect()

    # ------------------------------------------------------------------ commands
    def _to_rad(self, cmd: np.ndarray) -> np.ndarray:
        return self._lo + np.asarray(cmd, dtype=float) * (self._hi - self._lo)

    def _check(self, cmd: np.ndarray) -> np.ndarray:
        if not self.is_connected:
            raise RuntimeError("SimHobbs is not connected; call connect() first")
        cmd = np.asarray(cmd, dtype=float)
        n_motors = self.layout.n_motors
        if cmd.shape != (n_motors,):
            raise InvalidTrackError(f"motor command: expected shape ({n_motors},), got {cmd.shape}")
        if not np.isfinite(cmd).all():
            raise InvalidTrackError("motor command: contains NaN or infinite values")
        if cmd.min() < -1e-9 or cmd.max() > 1 + 1e-9:
            bad = self.layout.motor_names[int(np.argmax(np.abs(cmd - 0.5)))]
            raise InvalidTrackError(f"motor command: {bad} is outside [0, 1]")
        return np.clip(cmd, 0.0, 1.0)

    def send_action(self, cmd: np.ndarray) -> np.ndarray:
        """Command every servo (normalized, the layout's column order) and advance one frame of physics.

        Returns the command actually sent (clipped to [0, 1]).
        """
        cmd = self._check(cmd)
        self._target = self._to_rad(cmd)
        m, d = self.model, self.data
        for _ in range(self.substeps):
            self._setpoint += np.clip(self._target - self._setpoint, -self._max_step, self._max_step)
            d.ctrl[self._act] = self._setpoint
            mujoco.mj_step(m, d)
        self.frame += 1
        return cmd

    def settle(self, cmd: np.ndarray, *, seconds: float = 0.5) -> None:
        """Hold ``cmd`` for ``seconds`` of physics (the servos reach it at their rated speed)."""
        cmd = self._check(cmd)
        for _ in range(max(1, int(round(seconds * self.fps)))):
            self.send_action(cmd)

    def settle_until_still(
        self,
        cmd: np.ndarray,
        *,
        max_seconds: float = 2.0,
        min_seconds: float = 0.0,
        vertex_speed: float = STILL_VERTEX_SPEED,
        horn_speed: float = STILL_HORN_SPEED,
    ) -> float:
        """Hold ``cmd`` until the face is still; returns the seconds held (a whole number of frames).

        Still: every servo's set-point has reached the command (the slew ramp is over), and over the last frame
        no skin vertex moved faster than ``vertex_speed`` (m/s) and no servo horn faster than ``horn_speed``
        (rad/s). Holds at least one frame and ``min_seconds``, at most ``max_seconds``. The error this leaves
        against a 2 s hold is measured in docs/performance.md (``benchmarks/bench_settle.py``).
        """
        cmd = self._check(cmd)
        m, d = self.model, self.data
        dofs = m.jnt_dofadr[m.actuator_trnid[self._act, 0]]
        target = self._to_rad(cmd)
        min_frames = max(1, int(np.ceil(min_seconds * self.fps - 1e-9)))
        max_frames = max(min_frames, int(round(max_seconds * self.fps)))
        before = d.flexvert_xpos.copy()
        for frame in range(1, max_frames + 1):
            self.send_action(cmd)
            if frame < min_frames or np.max(np.abs(self._setpoint - target)) > 1e-9:
                before[:] = d.flexvert_xpos
                continue
            moved = float(np.max(np.abs(d.flexvert_xpos - before))) * self.fps if len(before) else 0.0
            if moved < vertex_speed and float(np.max(np.abs(d.qvel[dofs]))) < horn_speed:
                return frame / self.fps
            before[:] = d.flexvert_xpos
        return max_frames / self.fps

    # ------------------------------------------------------------------ read-out
    def motor_positions(self) -> np.ndarray:
        """Achieved servo horn positions, normalized to each servo's range, shape (n_motors,), clipped to [0, 1]."""
        q = self.data.qpos[self._qadr]
        pos = (q - self._lo) / (self._hi - self._lo)
        if self.sensor_noise > 0:
            pos = pos + self._rng.normal(0.0, self.sensor_noise, pos.shape)
        return np.clip(pos, 0.0, 1.0)

    def render(self) -> np.ndarray:
        """The current frame, (size, size, 3) uint8."""
        if self.renderer is None:
            raise RuntimeError("SimHobbs was created with render=False")
        return self.renderer.render(self.data)

    def begin_render(self) -> Callable[[], np.ndarray]:
        """Copy the current scene for drawing; the returned function draws that copy, (size, size, 3) uint8.

        The physics may step between the two calls, so a caller can overlap the next frame's physics with
        this frame's rasterisation (``render()`` is both calls at once).
        """
        if self.renderer is None:
            raise RuntimeError("SimHobbs was created with render=False")
        self.renderer.update_scene(self.data)
        return self.renderer.draw

    def get_observation(self) -> dict[str, np.ndarray]:
        """``{"motor_positions": (n_motors,) achieved, normalized, "image": (size, size, 3) uint8}``."""
        obs = {"motor_positions": self.motor_positions()}
        if self.renderer is not None:
            obs["image"] = self.render()
        return obs

    def warnings(self) -> dict[str, int]:
        """MuJoCo warning counters that are non-zero, by name (e.g. ``{"mjWARN_INERTIA": 3}``)."""
        out = {}
        for i, w in enumerate(self.data.warning):
            if w.number:
                out[mujoco.mjtWarning(i).name] = int(w.number)
        return out

    def torque_saturated(self) -> np.ndarray:
        """(n_motors,) bool: servos whose output torque is at (>= 98% of) their limit right now."""
        m, d = self.model, self.data
        limit = np.abs(m.actuator_forcerange[self._act, 1])
        return np.abs(d.actuator_force[self._act]) >= 0.98 * limit
