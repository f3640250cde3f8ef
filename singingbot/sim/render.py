"""Off-screen rendering of Hobbs: EGL, falling back to OSMesa, with the neck pose applied as a rigid transform.

The face (skull + skin) is simulated in a head-fixed frame; the neck chain's ``head_mount`` body gives the
head's rotation R about the neck pivot p. Rendering the head rotated by R with a world-fixed camera and
lights is the same picture as rendering it unrotated with camera, lights and world-fixed geoms rotated by
R^T about p, which is what :meth:`OffscreenRenderer.render` does (no per-vertex work).
"""

import mujoco
import numpy as np

from singingbot.errors import RenderBackendError
from singingbot.gl_context import gl_context


class OffscreenRenderer:
    """Render square RGB frames from the model's ``front`` camera.

    Parameters
    ----------
    model : mujoco.MjModel
    size : int
        Frame width and height in pixels (even, at most the model's ``offwidth``).
    camera : str
        Name of a fixed camera in the model.
    """

    def __init__(self, model: mujoco.MjModel, size: int, camera: str = "front"):
        if size > model.vis.global_.offwidth or size > model.vis.global_.offheight:
            raise RenderBackendError(
                f"render size {size} exceeds the model's offscreen buffer ({model.vis.global_.offwidth} px)"
            )
        self.model, self.size = model, size
        self._ctx = gl_context(size, size)
        self._scene = mujoco.MjvScene(model, maxgeom=2000)
        self._con = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_100)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._con)
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._cam.fixedcamid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if self._cam.fixedcamid < 0:
            raise RenderBackendError(f"camera {camera!r} not found in the model")
        self._opt = mujoco.MjvOption()
        self._rect = mujoco.MjrRect(0, 0, size, size)
        self._rgb = np.empty((size, size, 3), dtype=np.uint8)
        head_bodies = _subtree(model, mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "head"))
        self._world_geoms = {g for g in range(model.ngeom) if model.geom_bodyid[g] not in head_bodies}
        self._mount = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "head_mount")

    def render(self, data: mujoco.MjData) -> np.ndarray:
        """Return the current frame, shape (size, size, 3) uint8 (a new array)."""
        self.update_scene(data)
        return self.draw()

    def update_scene(self, data: mujoco.MjData) -> None:
        """Copy the visual state out of ``data`` (fast); after this ``data`` may change before :meth:`draw`."""
        mujoco.mjv_updateScene(self.model, data, self._opt, None, self._cam, mujoco.mjtCatBit.mjCAT_ALL, self._scene)
        if self._mount >= 0:
            self._apply_head_pose(data.xmat[self._mount].reshape(3, 3), data.xpos[self._mount])

    def draw(self) -> np.ndarray:
        """Rasterise the scene captured by :meth:`update_scene`; returns (size, size, 3) uint8 (a new array)."""
        mujoco.mjr_render(self._rect, self._scene, self._con)
        mujoco.mjr_readPixels(self._rgb, None, self._rect, self._con)
        return np.flipud(self._rgb).copy()

    def _apply_head_pose(self, rot: np.ndarray, pivot: np.ndarray) -> None:
        if np.allclose(rot, np.eye(3), atol=1e-9):
            return
        rt = rot.T
        scn = self._scene
        for cam in scn.camera:
            cam.pos[:] = pivot + rt @ (np.asarray(cam.pos) - pivot)
            cam.forward[:] = rt @ np.asarray(cam.forward)
            cam.up[:] = rt @ np.asarray(cam.up)
        for i in range(scn.nlight):
            light = scn.lights[i]
            light.pos[:] = pivot + rt @ (np.asarray(light.pos) - pivot)
            light.dir[:] = rt @ np.asarray(light.dir)
        for i in range(scn.ngeom):
            g = scn.geoms[i]
            if g.objtype == mujoco.mjtObj.mjOBJ_GEOM and g.objid in self._world_geoms:
                g.pos[:] = pivot + rt @ (np.asarray(g.pos) - pivot)
                g.mat[:] = rt @ np.asarray(g.mat).reshape(3, 3)

    def close(self) -> None:
        """Free the GL context."""
        if self._ctx is not None:
            self._con.free()
            self._ctx.free()
            self._ctx = None


def _subtree(model: mujoco.MjModel, root: int) -> set[int]:
    out = {root}
    for b in range(model.nbody):
        p = b
        while p > 0:
            if p == root:
                out.add(b)
                break
            p = model.body_parentid[p]
    return out
