"""Off-screen renderer of the ICT avatar: OpenGL vertex buffers updated in place each frame.

The face is one vertex buffer (each render part's vertices copied once, so colours stay flat per part)
drawn with one indexed call under fixed-function lighting set up as MuJoCo's classic renderer sets it
(:mod:`singingbot.avatar3d.scene`: headlight + two spot lights, local viewer, specular 0.5, shininess 64,
back faces culled, 4x multisampling resolved into a plain framebuffer before the read). Per frame only
the positions and normals are copied into the buffer (``glBufferSubData``, ~0.7 MB); the head pose is a
model-view transform. The GL context is the one :mod:`singingbot.gl_context` makes (EGL, else OSMesa)
and belongs to the thread that created the renderer: use one renderer per thread.

Why not MuJoCo's renderer, which the first version used: ``mjr_uploadMesh`` rebuilds an immediate-mode
display list per mesh (28 ms a frame for this face on llvmpipe), which alone ruled out real time.
"""

from __future__ import annotations

import ctypes
from dataclasses import dataclass
from types import ModuleType

import numpy as np

from singingbot.avatar3d.blend import FaceBlender
from singingbot.avatar3d.face_model import FaceModel
from singingbot.avatar3d.scene import (
    CAMERA_FOVY_DEG,
    CAMERA_POS_M,
    CM,
    LIGHTS,
    MSAA_SAMPLES,
    NECK_PIVOT_M,
    SHININESS,
    SPECULAR,
    Z_FAR_M,
    Z_NEAR_M,
)
from singingbot.errors import InvalidTrackError, RenderBackendError
from singingbot.gl_context import gl_context
from singingbot.head_pose import rotation_from_pose
from singingbot.vocabulary import ARKIT_NAMES


@dataclass(frozen=True)
class PosedFrame:
    """What :meth:`AvatarRenderer.pose` returns, ready to :meth:`~AvatarRenderer.upload`.

    ``positions`` (m, 3) and ``normals`` (m, 3) float32 in the head's frame (metres, origin at the neck
    pivot) in draw order; ``faces`` (k, 3) uint32, the triangles that face the camera at the head pose, the
    only ones sent to OpenGL; ``model_view`` (4, 4) float32, the head pose's rotation about the neck pivot
    seen from the camera.
    """

    positions: np.ndarray
    normals: np.ndarray
    faces: np.ndarray
    model_view: np.ndarray


_VIEW = np.eye(4)
_VIEW[:3, 3] = -CAMERA_POS_M  # the camera looks down -z with +y up


def _gl() -> ModuleType:  # imported late: PyOpenGL binds its platform (EGL/OSMesa) at import
    from OpenGL import GL

    return GL


def _framebuffer(gl: ModuleType, size: int, samples: int) -> tuple[int, list[int]]:
    """A colour (RGBA8) + depth framebuffer of ``size`` x ``size``, multisampled if ``samples`` > 0."""
    fbo = int(gl.glGenFramebuffers(1))
    gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, fbo)
    buffers = []
    for fmt, attachment in ((gl.GL_RGBA8, gl.GL_COLOR_ATTACHMENT0), (gl.GL_DEPTH_COMPONENT24, gl.GL_DEPTH_ATTACHMENT)):
        rb = int(gl.glGenRenderbuffers(1))
        gl.glBindRenderbuffer(gl.GL_RENDERBUFFER, rb)
        if samples:
            gl.glRenderbufferStorageMultisample(gl.GL_RENDERBUFFER, samples, fmt, size, size)
        else:
            gl.glRenderbufferStorage(gl.GL_RENDERBUFFER, fmt, size, size)
        gl.glFramebufferRenderbuffer(gl.GL_FRAMEBUFFER, attachment, gl.GL_RENDERBUFFER, rb)
        buffers.append(rb)
    status = gl.glCheckFramebufferStatus(gl.GL_FRAMEBUFFER)
    if status != gl.GL_FRAMEBUFFER_COMPLETE:
        raise RenderBackendError(f"avatar: off-screen framebuffer incomplete ({size} px, {samples} samples): {status}")
    return fbo, buffers


class AvatarRenderer:
    """Render the ICT face at given ARKit weights and head pose.

    Parameters
    ----------
    face : FaceModel
    size : int, frame width and height in pixels (even)
    identity : int, 0 = ICT's generic face, 1..999 a seeded identity
    samples : int, multisampling samples per pixel (0 = none; clamped to what the GL allows)

    Use as a context manager (or call :meth:`close`).
    """

    def __init__(self, face: FaceModel, size: int = 256, identity: int = 0, *, samples: int = MSAA_SAMPLES):
        self.size = int(size)
        self.blender = FaceBlender(face, identity)
        draw_index, faces, colours, start = [], [], [], 0  # each part's vertices, copied once
        for part in self.blender.parts:
            verts, local = np.unique(part.faces, return_inverse=True)
            draw_index.append(verts)
            faces.append(local.reshape(-1, 3) + start)
            colours.append(np.tile(np.asarray(part.colour, np.float32), (len(verts), 1)))
            start += len(verts)
        self._draw_index = np.concatenate(draw_index)
        self._draw_faces = np.concatenate(faces).astype(np.uint32)  # (f, 3), the blender's faces in order
        self._n_indices = self._draw_faces.size
        n = len(self._draw_index)
        self._pivot = NECK_PIVOT_M.astype(np.float32)
        self._ctx = gl_context(self.size, self.size)
        gl = self._gl = _gl()
        self.samples = min(int(samples), int(gl.glGetIntegerv(gl.GL_MAX_SAMPLES))) if samples > 0 else 0
        self._fbo, self._rbs = _framebuffer(gl, self.size, self.samples)
        self._resolve, rbs = _framebuffer(gl, self.size, 0) if self.samples else (self._fbo, [])
        self._rbs += rbs
        self._vbo, self._ibo = (int(b) for b in gl.glGenBuffers(2))
        self._bytes = n * 3 * 4  # one (m, 3) float32 block
        gl.glBindBuffer(gl.GL_ARRAY_BUFFER, self._vbo)
        gl.glBufferData(gl.GL_ARRAY_BUFFER, 2 * self._bytes + n * 16, None, gl.GL_DYNAMIC_DRAW)
        gl.glBufferSubData(gl.GL_ARRAY_BUFFER, 2 * self._bytes, n * 16, np.concatenate(colours))
        gl.glBindBuffer(gl.GL_ELEMENT_ARRAY_BUFFER, self._ibo)
        gl.glBufferData(gl.GL_ELEMENT_ARRAY_BUFFER, self._n_indices * 4, self._draw_faces, gl.GL_DYNAMIC_DRAW)
        self._init_state()
        self._rgb = np.empty((self.size, self.size, 3), dtype=np.uint8)
        self._model_view = _VIEW.astype(np.float32)
        self._n_draw = 0
        self.upload(self.pose(np.zeros(len(ARKIT_NAMES))))

    def _init_state(self) -> None:
        gl = self._gl
        gl.glViewport(0, 0, self.size, self.size)
        gl.glPixelStorei(gl.GL_PACK_ALIGNMENT, 1)
        gl.glEnable(gl.GL_DEPTH_TEST)
        gl.glDepthFunc(gl.GL_LESS)
        gl.glEnable(gl.GL_CULL_FACE)
        gl.glFrontFace(gl.GL_CCW)
        gl.glCullFace(gl.GL_BACK)
        if self.samples:
            gl.glEnable(gl.GL_MULTISAMPLE)
        gl.glEnable(gl.GL_LIGHTING)
        gl.glEnable(gl.GL_NORMALIZE)
        gl.glShadeModel(gl.GL_SMOOTH)
        gl.glLightModelfv(gl.GL_LIGHT_MODEL_AMBIENT, (0.0, 0.0, 0.0, 1.0))
        gl.glLightModeli(gl.GL_LIGHT_MODEL_LOCAL_VIEWER, 1)
        gl.glLightModeli(gl.GL_LIGHT_MODEL_TWO_SIDE, 0)
        gl.glEnable(gl.GL_COLOR_MATERIAL)
        gl.glColorMaterial(gl.GL_FRONT_AND_BACK, gl.GL_AMBIENT_AND_DIFFUSE)
        gl.glMaterialfv(gl.GL_FRONT_AND_BACK, gl.GL_SPECULAR, (SPECULAR, SPECULAR, SPECULAR, 1.0))
        gl.glMaterialf(gl.GL_FRONT_AND_BACK, gl.GL_SHININESS, SHININESS)
        gl.glMaterialfv(gl.GL_FRONT_AND_BACK, gl.GL_EMISSION, (0.0, 0.0, 0.0, 1.0))
        gl.glMatrixMode(gl.GL_PROJECTION)
        gl.glLoadIdentity()
        top = Z_NEAR_M * np.tan(np.radians(CAMERA_FOVY_DEG) / 2)
        gl.glFrustum(-top, top, -top, top, Z_NEAR_M, Z_FAR_M)
        gl.glMatrixMode(gl.GL_MODELVIEW)
        # lights are placed once, in world coordinates: OpenGL stores them through the (fixed) view matrix
        gl.glLoadMatrixf(_VIEW.astype(np.float32).T)
        for k, light in enumerate(LIGHTS):
            lid = gl.GL_LIGHT0 + k
            gl.glEnable(lid)
            gl.glLightfv(lid, gl.GL_AMBIENT, (*light.ambient, 1.0))
            gl.glLightfv(lid, gl.GL_DIFFUSE, (*light.diffuse, 1.0))
            gl.glLightfv(lid, gl.GL_SPECULAR, (*light.specular, 1.0))
            gl.glLightf(lid, gl.GL_SPOT_CUTOFF, light.cutoff_deg if light.spot else 180.0)
            gl.glLightf(lid, gl.GL_SPOT_EXPONENT, light.exponent if light.spot else 0.0)
            gl.glLightf(lid, gl.GL_CONSTANT_ATTENUATION, 1.0)
            d = np.asarray(light.direction, np.float64)
            d = d / np.linalg.norm(d)
            if light.spot:
                gl.glLightfv(lid, gl.GL_POSITION, (*light.pos, 1.0))
                gl.glLightfv(lid, gl.GL_SPOT_DIRECTION, tuple(d))
            else:
                gl.glLightfv(lid, gl.GL_POSITION, (*(-d), 0.0))
        gl.glClearColor(0.0, 0.0, 0.0, 1.0)
        gl.glBindBuffer(gl.GL_ARRAY_BUFFER, self._vbo)
        gl.glBindBuffer(gl.GL_ELEMENT_ARRAY_BUFFER, self._ibo)
        gl.glEnableClientState(gl.GL_VERTEX_ARRAY)
        gl.glEnableClientState(gl.GL_NORMAL_ARRAY)
        gl.glEnableClientState(gl.GL_COLOR_ARRAY)
        gl.glVertexPointer(3, gl.GL_FLOAT, 0, ctypes.c_void_p(0))
        gl.glNormalPointer(gl.GL_FLOAT, 0, ctypes.c_void_p(self._bytes))
        gl.glColorPointer(4, gl.GL_FLOAT, 0, ctypes.c_void_p(2 * self._bytes))

    def pose(self, weights: np.ndarray, head_pose: np.ndarray | None = None) -> PosedFrame:
        """The face at ARKit ``weights`` (52,) and ``head_pose`` (3,) radians (default facing the camera).

        Needs no GL (may run in another thread). Weights are clipped to [0, 1]; non-finite weights or head
        poses raise :class:`~singingbot.errors.InvalidTrackError`.
        """
        w = np.asarray(weights, dtype=np.float64)
        if w.shape != (len(ARKIT_NAMES),) or not np.isfinite(w).all():
            raise InvalidTrackError(f"avatar: expected 52 finite ARKit weights, got shape {w.shape}")
        pose = np.zeros(3) if head_pose is None else np.asarray(head_pose, dtype=np.float64)
        if pose.shape != (3,) or not np.isfinite(pose).all():
            raise InvalidTrackError(f"avatar: expected a finite head pose (pitch, yaw, roll), got {pose}")
        model = np.eye(4)
        model[:3, :3] = rotation_from_pose(pose)
        model[:3, 3] = NECK_PIVOT_M
        camera = (model[:3, :3].T @ (CAMERA_POS_M - NECK_PIVOT_M) + NECK_PIVOT_M) / CM  # in the face model's frame
        face = self.blender.pose(np.clip(w, 0.0, 1.0), viewpoint=camera)
        return PosedFrame(
            face.vertices[self._draw_index] * CM - self._pivot,
            face.normals[self._draw_index],
            self._draw_faces[face.facing],
            (_VIEW @ model).astype(np.float32),
        )

    def upload(self, posed: PosedFrame) -> None:
        """Copy :meth:`pose`'s positions, normals and camera-facing triangles into the GL buffers."""
        gl = self._gl
        self._ctx.make_current()
        gl.glBindBuffer(gl.GL_ARRAY_BUFFER, self._vbo)
        gl.glBufferSubData(gl.GL_ARRAY_BUFFER, 0, self._bytes, np.ascontiguousarray(posed.positions, np.float32))
        gl.glBufferSubData(
            gl.GL_ARRAY_BUFFER, self._bytes, self._bytes, np.ascontiguousarray(posed.normals, np.float32)
        )
        faces = np.ascontiguousarray(posed.faces, np.uint32)
        if faces.size:
            gl.glBindBuffer(gl.GL_ELEMENT_ARRAY_BUFFER, self._ibo)
            gl.glBufferSubData(gl.GL_ELEMENT_ARRAY_BUFFER, 0, faces.nbytes, faces)
        self._n_draw = faces.size
        self._model_view = posed.model_view

    def draw(self) -> np.ndarray:
        """Rasterise the current state; returns (size, size, 3) uint8 (a new array)."""
        gl = self._gl
        self._ctx.make_current()
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, self._fbo)
        gl.glClear(gl.GL_COLOR_BUFFER_BIT | gl.GL_DEPTH_BUFFER_BIT)
        gl.glLoadMatrixf(self._model_view.T)
        if self._n_draw:
            gl.glDrawElements(gl.GL_TRIANGLES, self._n_draw, gl.GL_UNSIGNED_INT, ctypes.c_void_p(0))
        if self.samples:
            gl.glBindFramebuffer(gl.GL_READ_FRAMEBUFFER, self._fbo)
            gl.glBindFramebuffer(gl.GL_DRAW_FRAMEBUFFER, self._resolve)
            s = self.size
            gl.glBlitFramebuffer(0, 0, s, s, 0, 0, s, s, gl.GL_COLOR_BUFFER_BIT, gl.GL_NEAREST)
            gl.glBindFramebuffer(gl.GL_READ_FRAMEBUFFER, self._resolve)
        gl.glReadPixels(0, 0, self.size, self.size, gl.GL_RGB, gl.GL_UNSIGNED_BYTE, self._rgb)
        return np.flipud(self._rgb).copy()

    def render(self, weights: np.ndarray, head_pose: np.ndarray | None = None) -> np.ndarray:
        """One frame at ARKit ``weights`` (52,) and ``head_pose`` (3,) radians (default: facing the camera)."""
        self.upload(self.pose(weights, head_pose))
        return self.draw()

    def close(self) -> None:
        """Free the buffers and the GL context."""
        if self._ctx is not None:
            gl = self._gl
            self._ctx.make_current()
            gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, 0)
            gl.glDeleteBuffers(2, [self._vbo, self._ibo])
            gl.glDeleteRenderbuffers(len(self._rbs), self._rbs)
            framebuffers = sorted({self._fbo, self._resolve})  # the same one without multisampling
            gl.glDeleteFramebuffers(len(framebuffers), framebuffers)
            self._ctx.free()
            self._ctx = None

    def __enter__(self) -> AvatarRenderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
