"""ARKit weights -> the avatar's vertex positions and normals (identity, expressions, eye gaze).

``vertices = neutral + identity @ identity_deltas + (arkit @ M) @ expression_deltas`` over the vertices
that are drawn, in float32. ICT's ``eyeLook*`` shapes move only the lids, not the eyeballs, so the
eyeballs are rotated here about their centres: yaw by :data:`GAZE_YAW_DEG` x (out - in) and pitch by
:data:`GAZE_PITCH_DEG` x (up - down) per eye (ARKit's ``eyeLookOut`` of the left eye looks to the
subject's left, +x).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from singingbot.avatar3d.face_model import FaceModel
from singingbot.avatar3d.identity import identity_coefficients
from singingbot.avatar3d.names import arkit_to_ict_matrix
from singingbot.avatar3d.parts import EyeGeometry, RenderPart, build_parts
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


class FaceBlender:
    """Blend one face: ``vertices(weights)`` for the drawn vertices, ``normals(vertices)``.

    Parameters
    ----------
    face : FaceModel
    identity : int, 0 = ICT's generic face (see :mod:`singingbot.avatar3d.identity`)

    Attributes
    ----------
    parts : list of RenderPart, with ``local_vertices`` (indices into the blended array) and ``local_faces``
    used : np.ndarray, the model vertex indices that are drawn (blended arrays are in this order)
    """

    def __init__(self, face: FaceModel, identity: int = 0):
        coeffs = identity_coefficients(identity, face.identity_deltas.shape[0])
        base = face.neutral + np.tensordot(coeffs, face.identity_deltas, axes=1) if coeffs.any() else face.neutral
        self.parts, eyes = build_parts(face, base)
        drawn = np.concatenate([p.triangles for p in self.parts])
        self.used = np.unique(face.triangles[drawn])
        to_local = np.full(face.n_vertices, -1, dtype=np.int64)
        to_local[self.used] = np.arange(len(self.used))
        self.part_vertices: list[np.ndarray] = []
        self.part_faces: list[np.ndarray] = []
        for p in self.parts:
            tris = to_local[face.triangles[p.triangles]]
            verts = np.unique(tris)
            remap = np.full(len(self.used), -1, dtype=np.int64)
            remap[verts] = np.arange(len(verts))
            self.part_vertices.append(verts)
            self.part_faces.append(remap[tris].astype(np.int32))
        self.base = base[self.used].astype(np.float32)
        n = len(self.used)
        ict = arkit_to_ict_matrix(face.expression_names)  # (52, 53)
        deltas = face.expression_deltas[:, self.used, :].reshape(len(face.expression_names), n * 3)
        self._arkit_deltas = np.ascontiguousarray(ict @ deltas, dtype=np.float32)  # (52, n*3)
        self.eyes: dict[str, tuple[EyeGeometry, np.ndarray]] = {
            k: (e, to_local[e.vertices][to_local[e.vertices] >= 0]) for k, e in eyes.items()
        }
        # which ARKit channels move each part (gaze channels rotate the eyeballs)
        moving = np.abs(self._arkit_deltas.reshape(len(ARKIT_NAMES), n, 3)).max(axis=2) > 0  # (52, n)
        gaze = np.array([name.startswith("eyeLook") for name in ARKIT_NAMES])
        self.part_channels = []
        self._incidence = []
        for p, verts, faces in zip(self.parts, self.part_vertices, self.part_faces, strict=True):
            channels = moving[:, verts].any(axis=1) | (gaze if p.eye else False)
            self.part_channels.append(channels)
            rows = faces.reshape(-1)
            cols = np.repeat(np.arange(len(faces)), 3)
            self._incidence.append(
                sp.csr_matrix((np.ones(len(rows), np.float32), (rows, cols)), shape=(len(verts), len(faces)))
            )

    def vertices(self, weights: np.ndarray) -> np.ndarray:
        """Blended positions of the drawn vertices, shape (len(used), 3) float32, cm.

        Parameters
        ----------
        weights : np.ndarray, shape (52,), ARKit order, in [0, 1]
        """
        w = np.asarray(weights, dtype=np.float32)
        if w.shape != (len(ARKIT_NAMES),):
            raise ValueError(f"expected 52 ARKit weights, got shape {w.shape}")
        active = np.flatnonzero(w)
        flat = self.base.reshape(-1).copy()
        if len(active):
            flat += w[active] @ self._arkit_deltas[active]
        out = flat.reshape(-1, 3)
        for key, (eye, idx) in self.eyes.items():
            yaw, pitch = gaze_angles(w, key)
            if yaw or pitch:
                r = _rotation(yaw, pitch).astype(np.float32)
                c = eye.centre.astype(np.float32)
                out[idx] = (out[idx] - c) @ r.T + c
        return out

    def part_normals(self, part: int, vertices: np.ndarray) -> np.ndarray:
        """Area-weighted unit vertex normals of one part, given that part's vertices (m, 3)."""
        p = vertices[self.part_faces[part]]
        face_n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        n = self._incidence[part] @ face_n
        length = np.linalg.norm(n, axis=1, keepdims=True)
        return (n / np.maximum(length, 1e-12)).astype(np.float32)


__all__ = ["FaceBlender", "RenderPart", "gaze_angles"]
