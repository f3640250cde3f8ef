"""Read a user's ICT-FaceKit clone (``FaceXModel/*.obj``) into a :class:`~singingbot.avatar3d.face_model.FaceModel`.

A small OBJ reader (``v`` lines in file order, ``f`` lines with ``v``, ``v/vt``, ``v//vn`` or ``v/vt/vn``
corners, polygons split into triangles as a fan, ``usemtl`` groups): vertex order must be kept exactly,
since every expression OBJ is the same mesh with moved vertices.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from singingbot.avatar3d.names import ICT_EXPRESSION_NAMES
from singingbot.errors import FaceModelError

NEUTRAL_OBJ = "generic_neutral_mesh.obj"
IDENTITY_PATTERN = "identity{:03d}.obj"
N_IDENTITIES = 10


def _error(text: str) -> Exception:
    return FaceModelError(text)


def read_obj_vertices(path: Path) -> np.ndarray:
    """The ``v`` lines of an OBJ file, shape (V, 3) float32."""
    try:
        lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError as exc:
        raise _error(f"{path}: cannot read ({exc.__class__.__name__})") from None
    rows = [ln[2:] for ln in lines if ln.startswith("v ")]
    try:
        verts = np.array([r.split()[:3] for r in rows], dtype=np.float32)
    except ValueError:
        raise _error(f"{path}: malformed 'v' line") from None
    if verts.ndim != 2 or verts.shape[1] != 3:
        raise _error(f"{path}: no vertices")
    return verts


def read_obj_faces(path: Path) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """Triangles (F, 3) int32 (0-based), their material index (F,) int16 and the material names."""
    tris: list[tuple[int, int, int]] = []
    mat_of: list[int] = []
    materials: list[str] = []
    current = -1
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise _error(f"{path}: cannot read ({exc.__class__.__name__})") from None
    n_vert = 0
    for ln in text.splitlines():
        if ln.startswith("v "):
            n_vert += 1
        elif ln.startswith("usemtl"):
            name = ln.split(maxsplit=1)[1].strip() if len(ln.split()) > 1 else "default"
            if name not in materials:
                materials.append(name)
            current = materials.index(name)
        elif ln.startswith("f "):
            try:
                idx = [int(c.split("/")[0]) for c in ln.split()[1:]]
            except ValueError:
                raise _error(f"{path}: malformed 'f' line: {ln[:60]}") from None
            idx = [i - 1 if i > 0 else n_vert + i for i in idx]
            if current < 0:
                materials.append("default")
                current = 0
            for k in range(1, len(idx) - 1):
                tris.append((idx[0], idx[k], idx[k + 1]))
                mat_of.append(current)
    if not tris:
        raise _error(f"{path}: no faces")
    return np.array(tris, dtype=np.int32), np.array(mat_of, dtype=np.int16), tuple(materials)


def read_facekit_folder(folder: Path) -> dict:
    """An ICT-FaceKit clone (its root or its ``FaceXModel/``) -> the fields of a
    :class:`~singingbot.avatar3d.face_model.FaceModel` (expressions and 10 identities)."""
    folder = Path(folder)
    if (folder / "FaceXModel").is_dir():
        folder = folder / "FaceXModel"
    neutral_path = folder / NEUTRAL_OBJ
    if not neutral_path.is_file():
        raise _error(f"{folder}: not an ICT-FaceKit folder ({NEUTRAL_OBJ} not found in it or in FaceXModel/)")
    neutral = read_obj_vertices(neutral_path)
    triangles, material, materials = read_obj_faces(neutral_path)
    missing = [n for n in ICT_EXPRESSION_NAMES if not (folder / f"{n}.obj").is_file()]
    if missing:
        raise _error(
            f"{folder}: expression OBJ files missing: {', '.join(missing[:6])}{' ...' if len(missing) > 6 else ''}"
        )

    def delta(path: Path) -> np.ndarray:
        verts = read_obj_vertices(path)
        if verts.shape != neutral.shape:
            raise _error(f"{path}: {len(verts)} vertices, but {NEUTRAL_OBJ} has {len(neutral)}")
        return verts - neutral

    expressions = np.stack([delta(folder / f"{n}.obj") for n in ICT_EXPRESSION_NAMES])
    ids = [folder / IDENTITY_PATTERN.format(k) for k in range(N_IDENTITIES)]
    identity = np.stack([delta(p) for p in ids if p.is_file()]) if any(p.is_file() for p in ids) else None
    if identity is None:
        identity = np.zeros((0, *neutral.shape), np.float32)
    landmarks = np.zeros(0, dtype=np.int64)
    index_file = folder / "vertex_indices.json"
    if index_file.is_file():
        try:
            landmarks = np.asarray(json.loads(index_file.read_text())["idx_to_landmark_verts"], np.int64)
        except (ValueError, KeyError, TypeError, OSError):
            pass
    return dict(
        neutral=neutral,
        triangles=triangles,
        triangle_material=material,
        materials=materials,
        expression_names=ICT_EXPRESSION_NAMES,
        expression_deltas=expressions.astype(np.float32),
        identity_deltas=identity.astype(np.float32),
        landmark_vertices=landmarks,
        source=str(folder),
    )
