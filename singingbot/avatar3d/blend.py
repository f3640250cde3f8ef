"""ARKit weights -> the avatar's vertex positions and normals (identity, expressions, eye gaze).

``vertices = neutral + identity @ identity_deltas + (arkit @ M) @ expression_deltas`` over the vertices
that are drawn, in float32. ICT's ``eyeLook*`` shapes move only the lids, not the eyeballs, so the
eyeballs are rotated here about their centres: yaw by :data:`GAZE_YAW_DEG` x (out - in) and pitch by
:data:`GAZE_PITCH_DEG` x (up - down) per eye (ARKit's ``eyeLookOut`` of the left eye looks to the
subject's left, +x).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from singingbot.avatar3d.face_model import FaceModel
from singingbot.avatar3d.identity import identity_coefficients
from singingbot.avatar3d.names import arkit_to_ict_matrix
from singingbot.avatar3d.parts import EyeGeometry, build_render_parts
from singingbot.vocabulary import ARKIT_INDEX, ARKIT_NAMES

GAZE_YAW_DEG = 30.0
GAZE_PITCH_DEG = 25.0


def _rotation(yaw: float, pitch: float) -> np.ndarray:
    """Yaw about +y (towards +x), then pitch about -x (up is +y)."""
    cy, sy, cp, sp_ = np.cos(yaw), np.sin(yaw), np.cos(pitch), np.sin(pitch)
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rx = np.array([[1, 0, 0], [0, cp, sp_], [0, -sp_, cp]])
    return ry @ rx


def gaze_angles(weights: np.ndarray, eye: str) -> tuple[float, float]:
    """(yaw, pitch) radians of one eye from ARKit weights (52,): + yaw towards +x, + pitch up."""
    side = "Left" if eye == "L" else "Right"
    w = {k: float(weights[ARKIT_INDEX[f"eyeLook{k}{side}"]]) for k in ("In", "Out", "Up", "Down")}
    # the left eye looks "out" to +x; the right eye looks "in" to +x
    horizontal = (w["Out"] - w["In"]) if eye == "L" else (w["In"] - w["Out"])
    return np.radians(GAZE_YAW_DEG) * horizontal, np.radians(GAZE_PITCH_DEG) * (w["Up"] - w["Down"])


@dataclass(frozen=True)
class DrawnPart:
    """One flat-coloured render part over the blended vertices: ``faces`` (f, 3) index :attr:`FaceBlender.base`."""

    name: str
    colour: tuple[float, float, float, float]
    faces: np.ndarray
    eye: str


class FaceBlender:
    """Blend one face: positions and normals of every drawn vertex for ARKit weights.

    Parameters
    ----------
    face : FaceModel
    identity : int, 0 = ICT's generic face (see :mod:`singingbot.avatar3d.identity`)

    Attributes
    ----------
    parts : list of DrawnPart (every drawn triangle in exactly one part)
    base : np.ndarray, (n, 3) float32 cm, the identity's neutral drawn vertices
    """

    def __init__(self, face: FaceModel, identity: int = 0):
        coeffs = identity_coefficients(identity, face.identity_deltas.shape[0])
        base = face.neutral + np.tensordot(coeffs, face.identity_deltas, axes=1) if coeffs.any() else face.neutral
        render_parts, eyes = build_render_parts(face, base)
        drawn = np.concatenate([p.triangles for p in render_parts])
        used = np.unique(face.triangles[drawn])
        to_local = np.full(face.n_vertices, -1, dtype=np.int64)
        to_local[used] = np.arange(len(used))
        n = len(used)
        self.base = base[used].astype(np.float32)
        ict = arkit_to_ict_matrix(face.expression_names)  # (52, 53)
        deltas = np.tensordot(ict, face.expression_deltas[:, used, :], axes=1)  # (52, n, 3)
        # blended as x, y, z planes (3, n): the normals' gathers and products then run on contiguous rows
        self._base_planes = np.ascontiguousarray(self.base.T)
        self._deltas = np.ascontiguousarray(deltas.transpose(0, 2, 1).reshape(len(ARKIT_NAMES), 3 * n), np.float32)
        self.eyes: dict[str, tuple[EyeGeometry, np.ndarray]] = {}
        for key, eye in eyes.items():
            idx = to_local[eye.vertices]
            self.eyes[key] = (eye, idx[idx >= 0])
        self._faces = to_local[face.triangles[drawn]]  # every drawn face, blended indices
        self.parts: list[DrawnPart] = []
        start = 0
        for p in render_parts:
            stop = start + len(p.triangles)
            self.parts.append(DrawnPart(p.name, p.colour, self._faces[start:stop], p.eye))
            start = stop
        self._corners = tuple(np.ascontiguousarray(self._faces[:, k]) for k in range(3))
        corners = self._faces.reshape(-1)
        self._incidence = sp.csr_matrix(
            (np.ones(corners.size, np.float32), (corners, np.repeat(np.arange(len(self._faces)), 3))),
            shape=(n, len(self._faces)),
        )

    def pose(self, weights: np.ndarray, *, viewpoint: np.ndarray | None = None) -> BlendedFace:
        """Blend the face at ARKit ``weights`` (52,) in [0, 1].

        ``viewpoint`` (3,) cm in the face model's frame: also say which faces turn their front (counter-
        clockwise) side towards it, the test OpenGL's back-face culling makes.
        """
        w = np.asarray(weights, dtype=np.float32)
        if w.shape != (len(ARKIT_NAMES),):
            raise ValueError(f"expected 52 ARKit weights, got shape {w.shape}")
        nz = np.flatnonzero(w)
        planes = self._base_planes.copy()
        flat = planes.reshape(-1)
        for k in nz:  # row by row: 16x faster than w[nz] @ deltas[nz], which first copies the rows
            flat += w[k] * self._deltas[k]
        for key, (eye, idx) in self.eyes.items():
            yaw, pitch = gaze_angles(w, key)
            if yaw or pitch:
                c0 = eye.centre.astype(np.float32)[:, None]
                planes[:, idx] = _rotation(yaw, pitch).astype(np.float32) @ (planes[:, idx] - c0) + c0
        x, y, z = planes
        i0, i1, i2 = self._corners
        x0, y0, z0 = x[i0], y[i0], z[i0]
        ax, ay, az = x[i1] - x0, y[i1] - y0, z[i1] - z0
        bx, by, bz = x[i2] - x0, y[i2] - y0, z[i2] - z0
        nx, ny, nz_ = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx  # |n| = 2 x area
        n = self._incidence @ np.stack([nx, ny, nz_], axis=1)
        normals = (n / np.sqrt(np.maximum(np.einsum("ij,ij->i", n, n), 1e-24))[:, None]).astype(np.float32)
        facing = None
        if viewpoint is not None:
            vx, vy, vz = (float(c) for c in viewpoint)
            facing = nx * (vx - x0) + ny * (vy - y0) + nz_ * (vz - z0) > 0
        return BlendedFace(planes.T, normals, facing)


@dataclass(frozen=True)
class BlendedFace:
    """:meth:`FaceBlender.pose`'s result.

    ``vertices`` (n, 3) float32 cm and ``normals`` (n, 3) float32 unit (area-weighted over every drawn face
    around each vertex), in the face model's frame; ``facing`` (f,) bool per drawn face (the parts' faces in
    order) or None when no viewpoint was given.
    """

    vertices: np.ndarray
    normals: np.ndarray
    facing: np.ndarray | None


__all__ = ["BlendedFace", "DrawnPart", "FaceBlender", "gaze_angles"]
