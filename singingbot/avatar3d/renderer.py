"""Off-screen renderer of the ICT avatar: compile the MuJoCo scene once, then per frame blend the vertices,
write them into ``model.mesh_vert`` / ``model.mesh_normal`` and re-upload only the meshes that changed
(``mujoco.mjr_uploadMesh``).

MuJoCo moves each mesh into its inertial frame at compile time (``mesh_pos``, ``mesh_quat``), so new
vertex positions are written in that frame: ``(v - mesh_pos) @ R(mesh_quat)``.

The GL context belongs to the thread that created the renderer; use one renderer per thread.
"""

from __future__ import annotations

import mujoco
import numpy as np

from singingbot.avatar3d.blend import FaceBlender
from singingbot.avatar3d.face_model import FaceModel
from singingbot.avatar3d.scene import CM, NECK_PIVOT_M, build_scene
from singingbot.errors import InvalidTrackError
from singingbot.sim.render import _gl_context
from singingbot.sources.head_pose import rotation_from_pose
from singingbot.vocabulary import ARKIT_NAMES


def _quat_to_mat(q: np.ndarray) -> np.ndarray:
    m = np.zeros(9)
    mujoco.mju_quat2Mat(m, np.asarray(q, dtype=np.float64))
    return m.reshape(3, 3)


def _mat_to_quat(m: np.ndarray) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.asarray(m, dtype=np.float64).reshape(9))
    return q


class AvatarRenderer:
    """Render the ICT face at given ARKit weights and head pose.

    Parameters
    ----------
    face : FaceModel
    size : int, frame width and height in pixels (even)
    identity : int, 0 = ICT's generic face, 1..999 a seeded identity

    Use as a context manager (or call :meth:`close`).
    """

    def __init__(self, face: FaceModel, size: int = 256, identity: int = 0):
        self.size = int(size)
        self.blender = FaceBlender(face, identity)
        self.model = build_scene(self.blender, self.size)
        self.data = mujoco.MjData(self.model)
        self._ctx = _gl_context(self.size, self.size)
        self._scene = mujoco.MjvScene(self.model, maxgeom=100)
        self._con = mujoco.MjrContext(self.model, mujoco.mjtFontScale.mjFONTSCALE_100)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._con)
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._cam.fixedcamid = 0
        self._opt = mujoco.MjvOption()
        self._rect = mujoco.MjrRect(0, 0, self.size, self.size)
        self._rgb = np.empty((self.size, self.size, 3), dtype=np.uint8)
        m = self.model
        self._frames = []  # per mesh: (vert slice, normal slice, pos (3,), R (3, 3)) in the mesh's frame
        for i in range(m.nmesh):
            va, vn = m.mesh_vertadr[i], m.mesh_vertnum[i]
            na, nn = m.mesh_normaladr[i], m.mesh_normalnum[i]
            if vn != len(self.blender.chunks[i].vertices) or nn != vn:
                raise RuntimeError(
                    f"MuJoCo changed mesh {i}'s vertices ({vn} vs {len(self.blender.chunks[i].vertices)})"
                )
            pos = (m.mesh_pos[i] + NECK_PIVOT_M).astype(np.float32)  # mesh frame in ICT-metre coordinates
            rot = _quat_to_mat(m.mesh_quat[i]).astype(np.float32)
            self._frames.append((slice(va, va + vn), slice(na, na + nn), pos, rot))
        self._last: list[np.ndarray | None] = [None] * m.nmesh
        self.set_head_pose(np.zeros(3))

    def pose(self, weights: np.ndarray) -> list[tuple[int, np.ndarray, np.ndarray]]:
        """The meshes that change for ARKit ``weights`` (52,) since the previous call, ready to upload.

        Needs no GL (may run in another thread, but calls must come in frame order). Returns a list of
        ``(mesh id, vertices (m, 3) float32, normals (m, 3) float32)`` in each mesh's compiled frame.
        """
        w = np.asarray(weights, dtype=np.float64)
        if w.shape != (len(ARKIT_NAMES),) or not np.isfinite(w).all():
            raise InvalidTrackError(f"avatar: expected 52 finite ARKit weights, got shape {w.shape}")
        w = np.clip(w, 0.0, 1.0).astype(np.float32)
        changed = []
        for i, chunk in enumerate(self.blender.chunks):
            if not chunk.channels.any():
                continue
            key = w[chunk.channels]
            if self._last[i] is None or not np.array_equal(self._last[i], key):
                self._last[i] = key
                changed.append(i)
        out = []
        for i, v, n in self.blender.pose(w, changed):
            _, _, pos, rot = self._frames[i]
            out.append((i, (v * CM - pos) @ rot, n @ rot))
        return out

    def upload(self, posed: list[tuple[int, np.ndarray, np.ndarray]]) -> int:
        """Write :meth:`pose`'s meshes into the model and upload them to the GL context; returns how many."""
        m = self.model
        self._ctx.make_current()
        for i, verts, normals in posed:
            vs, ns, _, _ = self._frames[i]
            m.mesh_vert[vs] = verts
            m.mesh_normal[ns] = normals
            mujoco.mjr_uploadMesh(m, self._con, i)
        return len(posed)

    def set_head_pose(self, head_pose: np.ndarray) -> None:
        """Head pitch, yaw, roll in radians (signs of :data:`singingbot.vocabulary.HEAD_POSE_NAMES`)."""
        pose = np.asarray(head_pose, dtype=np.float64)
        if pose.shape != (3,) or not np.isfinite(pose).all():
            raise InvalidTrackError(f"avatar: expected a finite head pose (pitch, yaw, roll), got {pose}")
        self.data.mocap_quat[0] = _mat_to_quat(rotation_from_pose(pose))
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_camlight(self.model, self.data)

    def draw(self) -> np.ndarray:
        """Rasterise the current state; returns (size, size, 3) uint8 (a new array)."""
        self._ctx.make_current()
        mujoco.mjv_updateScene(
            self.model, self.data, self._opt, None, self._cam, mujoco.mjtCatBit.mjCAT_ALL, self._scene
        )
        mujoco.mjr_render(self._rect, self._scene, self._con)
        mujoco.mjr_readPixels(self._rgb, None, self._rect, self._con)
        return np.flipud(self._rgb).copy()

    def render(self, weights: np.ndarray, head_pose: np.ndarray | None = None) -> np.ndarray:
        """One frame at ARKit ``weights`` (52,) and ``head_pose`` (3,) radians (default: facing the camera)."""
        self.upload(self.pose(weights))
        self.set_head_pose(np.zeros(3) if head_pose is None else head_pose)
        return self.draw()

    def close(self) -> None:
        """Free the GL context."""
        if self._ctx is not None:
            self._ctx.make_current()
            self._con.free()
            self._ctx.free()
            self._ctx = None

    def __enter__(self) -> AvatarRenderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
