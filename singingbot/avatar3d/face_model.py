"""The ICT Face Model Light (ICT-FaceKit, MIT): loaded from our packed npz or from a user's ICT-FaceKit clone.

The data is never shipped with SingingBot. It is found, in this order, at the path given to
:func:`locate_face_model` (``--face-model``), at ``$SINGINGBOT_FACE_MODEL``, or at
``../shared/data/ict-facekit/ict_face_model.npz`` beside the checkout (the layout CI uses). A path may be
the npz (keys as in :data:`NPZ_KEYS`) or a clone of https://github.com/ICT-VGL/ICT-FaceKit (its folder
or its ``FaceXModel/`` folder; the OBJ files are read by :mod:`singingbot.avatar3d.obj_reader`).
"""

from __future__ import annotations

import json
import os
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from singingbot.avatar3d.names import ICT_EXPRESSION_NAMES
from singingbot.errors import FaceModelError, MissingResourceError
from singingbot.paths import project_root

ENV_VAR = "SINGINGBOT_FACE_MODEL"
ICT_URL = "https://github.com/ICT-VGL/ICT-FaceKit"
DEFAULT_RELATIVE = Path("..") / "shared" / "data" / "ict-facekit" / "ict_face_model.npz"
"""The CI layout: the repository checked out beside a ``shared/`` folder that holds the data."""
NPZ_KEYS = ("neutral", "triangles", "triangle_material", "materials", "expression_names", "expression_deltas")
N_IDENTITY_MODES = 10
MATERIALS = (
    "M_Face", "M_BackHead", "M_GumsTongue", "M_Teeth", "M_ScleraLeft", "M_IrisLeft", "M_ScleraRight",
    "M_IrisRight", "M_LacrimalFluid", "M_EyeBlend", "M_EyeOcclusion", "M_EyeLashes",
)  # fmt: skip
"""ICT's ``usemtl`` groups (the order of our npz's ``materials``)."""


@dataclass(frozen=True)
class FaceModel:
    """An ICT-style face: a neutral mesh, expression shapes by ICT name and identity modes.

    Attributes
    ----------
    neutral : np.ndarray, (V, 3) float32, centimetres (y up, the face looks along +z, +x = subject's left)
    triangles : np.ndarray, (F, 3) int32, vertex indices
    triangle_material : np.ndarray, (F,) int16, index into ``materials``
    materials : tuple of str, ICT material group names
    expression_names : tuple of str, ICT names (``eyeBlink_L``, ...), one per row of ``expression_deltas``
    expression_deltas : np.ndarray, (E, V, 3) float32, centimetres; weight 1 = the full expression
    identity_deltas : np.ndarray, (K, V, 3) float32, centimetres; one PCA identity mode per row
    landmark_vertices : np.ndarray, (68,) int, ICT's 68 facial landmark vertices (iBUG order), or empty
    source : str, where it was read from
    """

    neutral: np.ndarray
    triangles: np.ndarray
    triangle_material: np.ndarray
    materials: tuple[str, ...]
    expression_names: tuple[str, ...]
    expression_deltas: np.ndarray
    identity_deltas: np.ndarray
    landmark_vertices: np.ndarray
    source: str

    @property
    def n_vertices(self) -> int:
        return self.neutral.shape[0]

    def material_triangles(self, name: str) -> np.ndarray:
        """Indices of the triangles of one material group (empty if the group is absent)."""
        if name not in self.materials:
            return np.zeros(0, dtype=np.int64)
        return np.flatnonzero(self.triangle_material == self.materials.index(name))


def _where_to_get() -> str:
    return (
        f"get ICT-FaceKit from {ICT_URL} (MIT) and pass its folder with --face-model or {ENV_VAR}, "
        f"or the packed npz (expected by default at {DEFAULT_RELATIVE} beside the checkout)"
    )


def default_face_model_path() -> Path:
    """``../shared/data/ict-facekit/ict_face_model.npz`` next to the checkout (may not exist)."""
    return (project_root() / DEFAULT_RELATIVE).resolve()


def locate_face_model(path: str | Path | None = None) -> Path:
    """The face model to use: ``path``, else ``$SINGINGBOT_FACE_MODEL``, else :func:`default_face_model_path`.

    Raises
    ------
    MissingResourceError
        Nothing exists there; the message says where ICT-FaceKit comes from.
    """
    if path is not None:
        chosen, how = Path(path).expanduser(), "--face-model"
    elif os.environ.get(ENV_VAR):
        chosen, how = Path(os.environ[ENV_VAR]).expanduser(), ENV_VAR
    else:
        chosen, how = default_face_model_path(), "default location"
    if not chosen.exists():
        raise MissingResourceError(f"{chosen}: face model not found ({how}); {_where_to_get()}")
    return chosen


def load_face_model(path: str | Path | None = None) -> FaceModel:
    """Read the ICT face model from an npz or an ICT-FaceKit folder (see :func:`locate_face_model`).

    Raises
    ------
    MissingResourceError
        No face model at the path.
    FaceModelError
        The file or folder is not a readable ICT face model (message names what is wrong).
    """
    where = locate_face_model(path)
    if where.is_dir():
        from singingbot.avatar3d.obj_reader import read_facekit_folder

        model = FaceModel(**read_facekit_folder(where))
    else:
        model = _read_npz(where)
    _check(model)
    return model


def _read_npz(path: Path) -> FaceModel:
    if not zipfile.is_zipfile(path):
        raise FaceModelError(f"{path}: not an npz face model (not a zip archive; truncated or another format?)")
    try:
        with np.load(path, allow_pickle=False) as z:
            missing = [k for k in NPZ_KEYS if k not in z.files]
            if missing:
                raise FaceModelError(f"{path}: not an ICT face model npz; missing arrays: {', '.join(missing)}")
            arrays = {k: z[k] for k in z.files}
    except FaceModelError:
        raise
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        raise FaceModelError(f"{path}: cannot read as an npz face model ({exc.__class__.__name__})") from None
    landmarks = np.zeros(0, dtype=np.int64)
    if "vertex_indices_json" in arrays:
        try:
            landmarks = np.asarray(json.loads(str(arrays["vertex_indices_json"]))["idx_to_landmark_verts"], np.int64)
        except (ValueError, KeyError, TypeError):
            landmarks = np.zeros(0, dtype=np.int64)
    n_vert = arrays["neutral"].shape[0] if arrays["neutral"].ndim == 2 else 0
    identity = arrays.get("identity_deltas", np.zeros((0, n_vert, 3), np.float32))
    return FaceModel(
        neutral=np.asarray(arrays["neutral"], np.float32),
        triangles=np.asarray(arrays["triangles"], np.int32),
        triangle_material=np.asarray(arrays["triangle_material"], np.int16),
        materials=tuple(str(m) for m in arrays["materials"]),
        expression_names=tuple(str(n) for n in arrays["expression_names"]),
        expression_deltas=np.asarray(arrays["expression_deltas"], np.float32),
        identity_deltas=np.asarray(identity, np.float32),
        landmark_vertices=landmarks,
        source=str(path),
    )


def _check(m: FaceModel) -> None:
    """Shapes, index ranges, finiteness and the 53 ICT expression names."""
    src = m.source
    if m.neutral.ndim != 2 or m.neutral.shape[1] != 3 or m.neutral.shape[0] < 3:
        raise FaceModelError(f"{src}: neutral mesh has shape {m.neutral.shape}, expected (V, 3)")
    v = m.n_vertices
    if m.triangles.ndim != 2 or m.triangles.shape[1] != 3 or len(m.triangles) == 0:
        raise FaceModelError(f"{src}: triangles have shape {m.triangles.shape}, expected (F, 3)")
    if m.triangles.min() < 0 or m.triangles.max() >= v:
        raise FaceModelError(f"{src}: triangle vertex indices outside [0, {v - 1}]")
    if m.triangle_material.shape != (len(m.triangles),):
        raise FaceModelError(
            f"{src}: triangle_material has shape {m.triangle_material.shape}, expected ({len(m.triangles)},)"
        )
    if m.triangle_material.min() < 0 or m.triangle_material.max() >= len(m.materials):
        raise FaceModelError(f"{src}: triangle_material indices outside the {len(m.materials)} materials")
    missing = [n for n in ICT_EXPRESSION_NAMES if n not in m.expression_names]
    if missing:
        raise FaceModelError(
            f"{src}: expression shapes missing: {', '.join(missing[:6])}{' ...' if len(missing) > 6 else ''}"
        )
    if m.expression_deltas.shape != (len(m.expression_names), v, 3):
        raise FaceModelError(
            f"{src}: expression_deltas have shape {m.expression_deltas.shape}, expected ({len(m.expression_names)}, {v}, 3)"
        )
    if m.identity_deltas.ndim != 3 or m.identity_deltas.shape[1:] != (v, 3):
        raise FaceModelError(f"{src}: identity_deltas have shape {m.identity_deltas.shape}, expected (K, {v}, 3)")
    for name, arr in (
        ("neutral", m.neutral),
        ("expression_deltas", m.expression_deltas),
        ("identity_deltas", m.identity_deltas),
    ):
        if not np.isfinite(arr).all():
            raise FaceModelError(f"{src}: {name} holds NaN or infinite values")
