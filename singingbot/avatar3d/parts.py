"""Materials: the ICT mesh cut into flat-coloured render parts (skin, lips, brows, teeth, gums, eyes, lashes).

ICT ships no textures with the Light model, so colour comes from geometry:

- **Lips** are the ``M_Face`` triangles inside the outer lip contour (ICT's 68 landmarks 48-59, in the
  front view) on the front of the face; **brows** are ``M_Face`` triangles within :data:`BROW_HALF_WIDTH_CM`
  of the brow landmark polylines (17-21, 22-26).
- **Eyes**: ICT's ``M_Sclera*`` is the outer eyeball shell whose front cap is the clear cornea, and
  ``M_Iris*`` is an inner ball carrying the iris. With flat opaque colours the cornea would hide the
  iris, so the sclera's front cap (within :data:`CORNEA_DEG` of the eye's axis) is left out, and the
  inner ball's front is painted iris (within :data:`IRIS_DEG`) and pupil (within :data:`PUPIL_DEG`).
  The eye's axis is measured from the shell (centre by a sphere fit, axis towards the cornea's bulge).
- ``M_LacrimalFluid``, ``M_EyeBlend`` and ``M_EyeOcclusion`` are layers ICT renders with alpha
  textures (tear film, blending and ambient-occlusion shells); drawn opaque they would cover the eyes,
  so they are not drawn.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from singingbot.avatar3d.face_model import FaceModel, FaceModelError

CORNEA_DEG = 21.0
IRIS_DEG = 20.0
PUPIL_DEG = 8.5
BROW_HALF_WIDTH_CM = 0.35
BROW_DROP_CM = 0.9
NOT_DRAWN = ("M_LacrimalFluid", "M_EyeBlend", "M_EyeOcclusion")

SKIN = (0.86, 0.66, 0.55, 1.0)
COLOURS: dict[str, tuple[float, float, float, float]] = {
    "skin": SKIN,
    "scalp": (0.80, 0.61, 0.51, 1.0),
    "lips": (0.70, 0.33, 0.33, 1.0),
    "brows": (0.28, 0.19, 0.13, 1.0),
    "gums": (0.62, 0.26, 0.28, 1.0),
    "teeth": (0.93, 0.91, 0.85, 1.0),
    "sclera": (0.95, 0.94, 0.92, 1.0),
    "iris": (0.42, 0.26, 0.12, 1.0),
    "pupil": (0.03, 0.03, 0.03, 1.0),
    "lashes": (0.30, 0.26, 0.25, 1.0),
}


@dataclass(frozen=True)
class RenderPart:
    """One flat-coloured mesh: ``triangles`` index the face model's triangle list; ``eye`` is "L", "R" or ""."""

    name: str
    triangles: np.ndarray
    colour: tuple[float, float, float, float]
    eye: str = ""


@dataclass(frozen=True)
class EyeGeometry:
    """An eyeball: centre (3,) and forward axis (3,) in the model's frame (cm), and its vertex indices."""

    centre: np.ndarray
    axis: np.ndarray
    vertices: np.ndarray


def fit_eye(face: FaceModel, vertices: np.ndarray, side: str) -> EyeGeometry:
    """Sphere-fit the sclera shell of one eye; the axis points from the centre to the cornea's bulge."""
    sclera = face.material_triangles(f"M_Sclera{side}")
    iris = face.material_triangles(f"M_Iris{side}")
    if len(sclera) == 0 or len(iris) == 0:
        raise FaceModelError(f"{face.source}: no M_Sclera{side} / M_Iris{side} triangles (not an ICT face model?)")
    shell = np.unique(face.triangles[sclera])
    p = vertices[shell].astype(np.float64)
    a = np.c_[2 * p, np.ones(len(p))]
    sol = np.linalg.lstsq(a, (p**2).sum(1), rcond=None)[0]
    centre = sol[:3]
    rel = p - centre
    radius = np.linalg.norm(rel, axis=1)
    bulge = rel[radius >= np.quantile(radius, 0.9)]
    axis = bulge.mean(0)
    axis /= np.linalg.norm(axis)
    eye_verts = np.unique(np.concatenate([shell, np.unique(face.triangles[iris])]))
    return EyeGeometry(centre, axis, eye_verts)


def _angle_deg(face: FaceModel, vertices: np.ndarray, tris: np.ndarray, eye: EyeGeometry) -> np.ndarray:
    centroid = vertices[face.triangles[tris]].mean(axis=1) - eye.centre
    cosine = centroid @ eye.axis / np.linalg.norm(centroid, axis=1)
    return np.degrees(np.arccos(np.clip(cosine, -1.0, 1.0)))


def _inside_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Even-odd rule, points (N, 2) against a closed polygon (M, 2)."""
    x, y = points[:, 0], points[:, 1]
    inside = np.zeros(len(points), dtype=bool)
    for (x0, y0), (x1, y1) in zip(polygon, np.roll(polygon, -1, axis=0), strict=True):
        crosses = (y0 > y) != (y1 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
        inside ^= crosses & (x < xc)
    return inside


def _distance_to_polyline(points: np.ndarray, line: np.ndarray) -> np.ndarray:
    best = np.full(len(points), np.inf)
    for a, b in zip(line[:-1], line[1:], strict=True):
        ab = b - a
        t = np.clip(((points - a) @ ab) / max(float(ab @ ab), 1e-12), 0.0, 1.0)
        best = np.minimum(best, np.linalg.norm(points - (a + t[:, None] * ab), axis=1))
    return best


def build_render_parts(face: FaceModel, vertices: np.ndarray) -> tuple[list[RenderPart], dict[str, EyeGeometry]]:
    """Cut the model into render parts, classified on ``vertices`` (the identity's neutral face, cm).

    Returns
    -------
    parts : list of RenderPart (every drawn triangle in exactly one part)
    eyes : {"L": EyeGeometry, "R": EyeGeometry}
    """
    tri_centroid = vertices[face.triangles].mean(axis=1)
    face_tris = face.material_triangles("M_Face")
    lips = brows = np.zeros(0, dtype=np.int64)
    lm = face.landmark_vertices
    if len(lm) >= 68:
        c = tri_centroid[face_tris]
        outer_lip = vertices[lm[48:60], :2]
        lip_front = vertices[lm[48:60], 2].min() - 0.6
        in_lips = _inside_polygon(c[:, :2], outer_lip) & (c[:, 2] > lip_front)
        lips = face_tris[in_lips]
        drop = np.array([0.0, BROW_DROP_CM])
        brow_dist = np.minimum(
            _distance_to_polyline(c[:, :2], vertices[lm[17:22], :2] - drop),
            _distance_to_polyline(c[:, :2], vertices[lm[22:27], :2] - drop),
        )
        brow_front = vertices[lm[17:27], 2].min() - 1.0
        brows = face_tris[(brow_dist < BROW_HALF_WIDTH_CM) & (c[:, 2] > brow_front) & ~in_lips]
    skin = np.setdiff1d(face_tris, np.concatenate([lips, brows]))
    parts = [
        RenderPart("skin", skin, COLOURS["skin"]),
        RenderPart("scalp", face.material_triangles("M_BackHead"), COLOURS["scalp"]),
        RenderPart("lips", lips, COLOURS["lips"]),
        RenderPart("brows", brows, COLOURS["brows"]),
        RenderPart("gums", face.material_triangles("M_GumsTongue"), COLOURS["gums"]),
        RenderPart("teeth", face.material_triangles("M_Teeth"), COLOURS["teeth"]),
        RenderPart("lashes", face.material_triangles("M_EyeLashes"), COLOURS["lashes"]),
    ]
    eyes = {}
    for side, key in (("Left", "L"), ("Right", "R")):
        eye = fit_eye(face, vertices, side)
        eyes[key] = eye
        sclera = face.material_triangles(f"M_Sclera{side}")
        sclera = sclera[_angle_deg(face, vertices, sclera, eye) > CORNEA_DEG]
        ball = face.material_triangles(f"M_Iris{side}")
        ang = _angle_deg(face, vertices, ball, eye)
        parts += [
            RenderPart(f"sclera_{key}", np.concatenate([sclera, ball[ang >= IRIS_DEG]]), COLOURS["sclera"], key),
            RenderPart(f"iris_{key}", ball[(ang < IRIS_DEG) & (ang >= PUPIL_DEG)], COLOURS["iris"], key),
            RenderPart(f"pupil_{key}", ball[ang < PUPIL_DEG], COLOURS["pupil"], key),
        ]
    return [p for p in parts if len(p.triangles)], eyes
