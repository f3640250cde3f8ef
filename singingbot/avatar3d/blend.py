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
from singingbot.avatar3d.parts import EyeGeometry, build_parts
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


CHANNEL_GROUPS: dict[str, tuple[str, ...]] = {
    "mouth": tuple(n for n in ARKIT_NAMES if n.startswith(("mouth", "jaw", "cheek", "nose", "tongue"))),
    "eyelids": tuple(n for n in ARKIT_NAMES if n.startswith("eye") and not n.startswith("eyeLook")),
    "gaze": tuple(n for n in ARKIT_NAMES if n.startswith("eyeLook")),
    "brows": tuple(n for n in ARKIT_NAMES if n.startswith("brow")),
}
"""Channels that change together in a song; each mesh chunk is re-uploaded only when its groups change."""
MIN_MOTION_CM = 0.02
"""Expression deltas shorter than this (0.2 mm, a quarter pixel at 256 px) are dropped: ICT's shapes move
almost every vertex by tiny amounts, which would make every mesh depend on every channel."""


@dataclass(frozen=True)
class MeshChunk:
    """A piece of one render part whose vertices are moved by the same channel groups.

    ``vertices`` index the blended array; ``faces`` index ``vertices``; ``channels`` (52,) bool are the
    ARKit channels that move it (none: it never changes); ``ring`` are the indices (into the drawn faces)
    of every face touching the chunk, for its normals.
    """

    name: str
    colour: tuple[float, float, float, float]
    vertices: np.ndarray
    faces: np.ndarray
    channels: np.ndarray
    ring: np.ndarray
    eye: str


class FaceBlender:
    """Blend one face: per-chunk vertex positions and normals for ARKit weights.

    Parameters
    ----------
    face : FaceModel
    identity : int, 0 = ICT's generic face (see :mod:`singingbot.avatar3d.identity`)

    Attributes
    ----------
    chunks : list of MeshChunk (one mesh geom each)
    base : np.ndarray, (n, 3) float32 cm, the identity's neutral drawn vertices
    """

    def __init__(self, face: FaceModel, identity: int = 0):
        coeffs = identity_coefficients(identity, face.identity_deltas.shape[0])
        base = face.neutral + np.tensordot(coeffs, face.identity_deltas, axes=1) if coeffs.any() else face.neutral
        parts, eyes = build_parts(face, base)
        drawn = np.concatenate([p.triangles for p in parts])
        used = np.unique(face.triangles[drawn])
        to_local = np.full(face.n_vertices, -1, dtype=np.int64)
        to_local[used] = np.arange(len(used))
        n = len(used)
        self.base = base[used].astype(np.float32)
        ict = arkit_to_ict_matrix(face.expression_names)  # (52, 53)
        deltas = np.tensordot(ict, face.expression_deltas[:, used, :], axes=1)  # (52, n, 3)
        deltas[np.linalg.norm(deltas, axis=2) < MIN_MOTION_CM] = 0.0
        self._deltas = np.ascontiguousarray(deltas, dtype=np.float32)
        moving = np.abs(deltas).max(axis=2) > 0  # (52, n)
        group_of = {name: g for g, names in enumerate(CHANNEL_GROUPS.values()) for name in names}
        group_channels = np.zeros((len(CHANNEL_GROUPS), len(ARKIT_NAMES)), dtype=bool)
        for c, name in enumerate(ARKIT_NAMES):
            group_channels[group_of[name], c] = True
        vertex_groups = np.zeros(n, dtype=np.int64)
        for g in range(len(CHANNEL_GROUPS)):
            vertex_groups |= moving[group_channels[g]].any(axis=0).astype(np.int64) << g
        gaze_bit = 1 << list(CHANNEL_GROUPS).index("gaze")
        self.eyes: dict[str, tuple[EyeGeometry, np.ndarray]] = {}
        for key, eye in eyes.items():
            idx = to_local[eye.vertices]
            idx = idx[idx >= 0]
            vertex_groups[idx] |= gaze_bit
            self.eyes[key] = (eye, idx)
        self._faces = to_local[face.triangles[drawn]]  # every drawn face, blended indices
        face_start = np.cumsum([0] + [len(p.triangles) for p in parts])
        vertex_faces = sp.csr_matrix(
            (np.ones(self._faces.size, bool), (self._faces.reshape(-1), np.repeat(np.arange(len(self._faces)), 3))),
            shape=(n, len(self._faces)),
        )
        self.chunks: list[MeshChunk] = []
        self._chunk_incidence: list[sp.csr_matrix] = []
        self._chunk_deltas: list[tuple[np.ndarray, np.ndarray]] = []
        for k, p in enumerate(parts):
            tris = self._faces[face_start[k] : face_start[k + 1]]
            tri_groups = np.bitwise_or.reduce(vertex_groups[tris], axis=1)
            for mask in np.unique(tri_groups):
                sel = tris[tri_groups == mask]
                verts = np.unique(sel)
                remap = np.full(n, -1, dtype=np.int64)
                remap[verts] = np.arange(len(verts))
                channels = group_channels[[g for g in range(len(CHANNEL_GROUPS)) if mask >> g & 1]].any(axis=0)
                ring = np.unique(vertex_faces[verts].indices)
                ring_faces = self._faces[ring]
                inc = sp.csr_matrix(
                    (
                        np.ones(ring_faces.size, np.float32),
                        (ring_faces.reshape(-1), np.repeat(np.arange(len(ring)), 3)),
                    ),
                    shape=(n, len(ring)),
                )[verts]
                self._chunk_incidence.append(inc.tocsr())
                cidx = np.flatnonzero(channels)
                self._chunk_deltas.append(
                    (
                        cidx,
                        np.ascontiguousarray(
                            deltas[cidx][:, verts, :].reshape(len(cidx), len(verts) * 3), dtype=np.float32
                        ),
                    )
                )
                suffix = "+".join(g for i, g in enumerate(CHANNEL_GROUPS) if mask >> i & 1) or "static"
                self.chunks.append(
                    MeshChunk(f"{p.name}:{suffix}", p.colour, verts, remap[sel].astype(np.int32), channels, ring, p.eye)
                )
        self.current = self.base.copy()

    def pose(self, weights: np.ndarray, chunks: list[int]) -> list[tuple[int, np.ndarray, np.ndarray]]:
        """Blend the given chunks at ARKit ``weights`` (52,); returns ``(chunk, vertices cm, normals)`` each.

        Keeps the posed face in :attr:`current` (calls must come in frame order).
        """
        w = np.asarray(weights, dtype=np.float32)
        if w.shape != (len(ARKIT_NAMES),):
            raise ValueError(f"expected 52 ARKit weights, got shape {w.shape}")
        for c in chunks:
            ch = self.chunks[c]
            cidx, d = self._chunk_deltas[c]
            wc = w[cidx]
            nz = np.flatnonzero(wc)
            v = self.base[ch.vertices]
            if len(nz):
                v = v + (wc[nz] @ d[nz]).reshape(-1, 3)
            if ch.eye:
                eye = self.eyes[ch.eye][0]
                yaw, pitch = gaze_angles(w, ch.eye)
                c0 = eye.centre.astype(np.float32)
                v = (v - c0) @ _rotation(yaw, pitch).astype(np.float32).T + c0
            self.current[ch.vertices] = v
        out = []
        for c in chunks:
            out.append((c, self.current[self.chunks[c].vertices].copy(), self._normals(c)))
        return out

    def _normals(self, c: int) -> np.ndarray:
        """Area-weighted unit normals of chunk ``c``'s vertices over every face around them."""
        p = self.current[self._faces[self.chunks[c].ring]]
        face_n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        n = self._chunk_incidence[c] @ face_n
        return (n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)).astype(np.float32)

    def neutral_normals(self, chunk: int) -> np.ndarray:
        """Normals of a chunk on the neutral face (for compiling the scene)."""
        saved = self.current
        self.current = self.base
        try:
            return self._normals(chunk)
        finally:
            self.current = saved


__all__ = ["CHANNEL_GROUPS", "FaceBlender", "MeshChunk", "gaze_angles"]
