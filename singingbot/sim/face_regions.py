"""Which body carries each skin vertex, and where the face's openings are.

Landmark indices are MediaPipe face-mesh indices (the canonical mesh vertex order). Rules are written
for the subject's left side (x > 0) and mirrored. Distances are in metres.

Every vertex ends up with exactly one owner:

- ``"head"``: pinned to the rigid skull (outer ring, nose, upper forehead, temples),
- an effector body name (``"jaw"``, ``"corner_l"``, ``"brow_in_r"``, ...): moved by servos,
- ``None``: a free vertex (its own body with three slide joints, moved only by the skin's elasticity).
"""

from dataclasses import dataclass

import numpy as np

from singingbot.sim.canonical_mesh import CanonicalMesh

EYE_UPPER = {"r": (33, 246, 161, 160, 159, 158, 157, 173, 133), "l": (263, 466, 388, 387, 386, 385, 384, 398, 362)}
"""Upper eye contour, outer corner -> inner corner."""
EYE_LOWER = {"r": (7, 163, 144, 145, 153, 154, 155), "l": (249, 390, 373, 374, 380, 381, 382)}
"""Lower eye contour without the corners, outer -> inner."""
LIP_INNER = (78, 95, 88, 178, 87, 14, 317, 402, 318, 324, 308, 415, 310, 311, 312, 13, 82, 81, 80, 191)
LIP_INNER_UPPER = (78, 191, 80, 81, 82, 13, 312, 311, 310, 415, 308)
LIP_INNER_LOWER = (95, 88, 178, 87, 14, 317, 402, 318, 324)
LIP_OUTER_UPPER = (61, 185, 40, 39, 37, 0, 267, 269, 270, 409, 291)
LIP_OUTER_LOWER = (146, 91, 181, 84, 17, 314, 405, 321, 375)
BROW_UPPER = {"r": (70, 63, 105, 66, 107), "l": (300, 293, 334, 296, 336)}
BROW_LOWER = {"r": (46, 53, 52, 65, 55), "l": (276, 283, 282, 295, 285)}
FACE_OVAL = (
    10, 338, 297, 332, 284, 251, 389, 356, 454, 323, 361, 288, 397, 365, 379, 378, 400, 377, 152,
    148, 176, 149, 150, 136, 172, 58, 132, 93, 234, 127, 162, 21, 54, 103, 67, 109,
)  # fmt: skip
NOSTRIL = {"r": (79, 166, 75, 60, 20, 238, 239, 241, 125, 44), "l": (309, 392, 305, 290, 250, 458, 459, 461, 354, 274)}

LIP_PAIRS = {
    (13, 14): 1.0, (82, 87): 1.0, (312, 317): 1.0, (81, 178): 0.8, (311, 402): 0.8,
    (80, 88): 0.5, (310, 318): 0.5, (191, 95): 0.2, (415, 324): 0.2,
}  # fmt: skip
"""(upper, lower) inner-lip vertices facing each other across the mouth opening -> share of the closing they
get (tapered towards the corners: sliver triangles at the corners make the skin too stiff when the jaw opens)."""
LIP_CLOSE = 0.3
"""Fraction of the canonical lip gap (5.5 mm at the centre) that each inner lip moves towards the other in the
rest shape: the canonical mouth is parted and shows the teeth, which MediaPipe reads as jawOpen ~0.15."""

_LEFT_SEEDS = {
    "brow_in": (336, 296, 285, 295),
    "brow_out": (300, 293, 276, 283),
    "cheek": (330, 347, 280, 425, 266),
    "nose": (358, 279, 331, 294, 327),
}
_CM = 0.01


@dataclass(frozen=True)
class FaceLayout:
    """Skin ownership and the triangles that remain after cutting the eye and mouth openings.

    Attributes
    ----------
    owner : list of (str or None), length 468
    triangles : np.ndarray, shape (n, 3), int64; the canonical triangles minus the openings
    eye_center : dict side -> (3,) metres; the eyeball centre (lid and eye hinges pass through it)
    eye_radius : float, metres
    """

    owner: list[str | None]
    triangles: np.ndarray
    eye_center: dict[str, np.ndarray]
    eye_radius: float


LID_MIDDLE = 3
"""Index (into the 7 inner upper-lid contour vertices) of the one whose carrier also holds the lid shell."""


def upper_lid_body(side: str, k: int) -> str:
    """Carrier of the k-th inner upper-lid contour vertex (outer -> inner): one hinge each, so that every
    vertex closes onto its lower-lid partner (the lower lid is curved; one rigid lid crossed it by 3 mm)."""
    return f"upper_lid_{side}" if k == LID_MIDDLE else f"upper_lid_{side}{k}"


def mirror_index(vertices: np.ndarray) -> np.ndarray:
    """For each vertex, the index of its mirror image across x = 0 (the mesh is symmetric)."""
    mirrored = vertices * np.array([-1.0, 1.0, 1.0])
    d = np.linalg.norm(vertices[None, :, :] - mirrored[:, None, :], axis=2)
    return np.argmin(d, axis=1)


def close_lips(vertices: np.ndarray, fraction: float = LIP_CLOSE) -> np.ndarray:
    """A copy of ``vertices`` (468, 3) with the inner lips moved ``fraction`` of their gap towards each other."""
    v = vertices.copy()
    for (a, b), share in LIP_PAIRS.items():
        gap = vertices[a] - vertices[b]
        v[a] -= fraction * share * gap
        v[b] += fraction * share * gap
    return v


def cut_openings(triangles: np.ndarray) -> np.ndarray:
    """Drop the triangles spanning the eye openings and the mouth (all three corners on one contour)."""
    contours = [set(LIP_INNER)] + [set(EYE_UPPER[s]) | set(EYE_LOWER[s]) for s in ("l", "r")]
    keep = [not any(set(t.tolist()) <= c for c in contours) for t in triangles]
    return triangles[np.array(keep)]


def _eye_center(v: np.ndarray, side: str, radius: float, clearance: float) -> np.ndarray:
    ring = v[list(EYE_UPPER[side]) + list(EYE_LOWER[side])]
    centroid = ring.mean(axis=0)
    # Push the centre back until every contour vertex is at least radius + clearance away.
    for depth in np.arange(0.0, 0.03, 0.0002):
        c = centroid - np.array([0.0, 0.0, depth])
        if np.linalg.norm(ring - c, axis=1).min() >= radius + clearance:
            return c
    return centroid - np.array([0.0, 0.0, 0.03])


def _assign(owner: list[str | None], i: int, name: str) -> None:
    """Give vertex ``i`` to ``name`` unless an earlier rule already owns it (rules run in priority order)."""
    if owner[i] is None:
        owner[i] = name


def _side_of(v: np.ndarray, i: int) -> str:
    return "l" if v[i, 0] > 0 else "r"


def _assign_contours(v: np.ndarray, owner: list[str | None]) -> None:
    """Exact contours first: the lids (upper-lid carriers, lower lid, eye corners on the skull), the mouth
    corners, the lips."""
    x, y = v[:, 0] / _CM, v[:, 1] / _CM
    for s in ("l", "r"):
        for k, i in enumerate(EYE_UPPER[s][1:-1]):
            _assign(owner, i, upper_lid_body(s, k))
        for i in EYE_LOWER[s]:
            _assign(owner, i, f"lower_lid_{s}")
        _assign(owner, EYE_UPPER[s][0], "head")
        _assign(owner, EYE_UPPER[s][-1], "head")
    corner_seed = {"l": v[291], "r": v[61]}
    for i in range(len(v)):
        s = _side_of(v, i)
        if np.linalg.norm(v[i] - corner_seed[s]) < 0.0055 or i in (308, 78):
            _assign(owner, i, f"corner_{s}")
    upper = set(LIP_INNER_UPPER) | set(LIP_OUTER_UPPER)
    lower = set(LIP_INNER_LOWER) | set(LIP_OUTER_LOWER)
    for i in range(len(v)):
        on_upper = i in upper or (-4.1 < y[i] < -3.05 and abs(x[i]) < 2.0 and v[i, 2] > 0.042)
        on_lower = i in lower or (-5.75 < y[i] < -4.4 and abs(x[i]) < 2.0 and v[i, 2] > 0.042)
        if on_upper:
            _assign(owner, i, "upper_lip_c" if abs(x[i]) < 0.45 else f"upper_lip_{_side_of(v, i)}")
        elif on_lower:
            _assign(owner, i, "lower_lip_c" if abs(x[i]) < 0.45 else f"lower_lip_{_side_of(v, i)}")


def _assign_jaw(v: np.ndarray, owner: list[str | None]) -> None:
    """The chin and the lower face oval move with the jaw."""
    x, y = v[:, 0] / _CM, v[:, 1] / _CM
    oval = set(FACE_OVAL)
    for i in range(len(v)):
        if (i in oval and y[i] < -0.5) or (y[i] < -6.6 and abs(x[i]) < 4.2):
            _assign(owner, i, "jaw")


def _assign_seeded_regions(v: np.ndarray, owner: list[str | None]) -> None:
    """Brows, cheeks and nose wings: every vertex near a region's seed vertices (left rules, mirrored)."""
    mirror = mirror_index(v)
    for region, seeds in _LEFT_SEEDS.items():
        radius = {"brow_in": 0.0075, "brow_out": 0.0075, "cheek": 0.0095, "nose": 0.0045}[region]
        for s, ids in (("l", seeds), ("r", tuple(int(mirror[i]) for i in seeds))):
            pts = v[list(ids)]
            for i in range(len(v)):
                if _side_of(v, i) == s and np.linalg.norm(pts - v[i], axis=1).min() < radius:
                    _assign(owner, i, f"{region}_{s}")


def _assign_skull(v: np.ndarray, owner: list[str | None]) -> None:
    """The skull holds the outer ring, the upper forehead, the temples, the nose bridge and tip."""
    x, y = v[:, 0] / _CM, v[:, 1] / _CM
    oval = set(FACE_OVAL)
    for i in range(len(v)):
        nose = abs(x[i]) < 1.35 and -1.9 < y[i] < 3.6 and v[i, 2] > 0.05
        temple = abs(x[i]) > 5.4 and y[i] > 1.0 and np.linalg.norm(v[[300, 70]] - v[i], axis=1).min() > 0.012
        if i in oval or y[i] > 6.3 or (abs(x[i]) > 6.2 and y[i] > -0.5) or nose or temple:
            _assign(owner, i, "head")


def _assign_after_buffers(v: np.ndarray, owner: list[str | None]) -> None:
    """After the buffer rows are freed: the brow's middle, freed between the inner and outer carriers, gets its
    own carrier (a free brow middle sags when the lid closes); the bony nose stays rigid even next to the sneer
    carriers."""
    x, y = v[:, 0] / _CM, v[:, 1] / _CM
    for s in ("l", "r"):
        for i in (BROW_UPPER[s][2], BROW_LOWER[s][2]):
            _assign(owner, i, f"brow_mid_{s}")
    for i in range(len(v)):
        if abs(x[i]) < 0.9 and -1.0 < y[i] < 3.6 and v[i, 2] > 0.055:
            _assign(owner, i, "head")


def build_layout(mesh: CanonicalMesh, *, eye_radius: float = 0.0118, clearance: float = 0.0016) -> FaceLayout:
    """Assign every skin vertex to the skull, an effector body, or leave it free; cut the eye and mouth openings.

    ``eye_radius`` (m) is the eyeball's radius; each eyeball centre sits far enough behind its contour that
    every contour vertex is at least ``eye_radius + clearance`` (m) away.
    """
    v = mesh.vertices
    owner: list[str | None] = [None] * len(v)
    for rule in (_assign_contours, _assign_jaw, _assign_seeded_regions, _assign_skull):
        rule(v, owner)
    triangles = cut_openings(mesh.triangles)
    _buffer_regions(owner, triangles)
    _assign_after_buffers(v, owner)
    centers = {s: _eye_center(v, s, eye_radius, clearance) for s in ("l", "r")}
    return FaceLayout(owner=owner, triangles=triangles, eye_center=centers, eye_radius=eye_radius)


def _buffer_regions(owner: list[str | None], triangles: np.ndarray) -> None:
    """Free one row of vertices wherever two differently-moving regions touch.

    Two rigid carriers sharing a skin edge would stretch that edge without any free vertex to spread
    the strain, which both looks creased and loads the servos with the full skin stiffness. The head
    side gives way first (except the outer ring and the eye corners), then lips give way to corners,
    then the lateral lip carriers to the central ones.
    """
    keep = set(FACE_OVAL) | {EYE_UPPER[s][0] for s in ("l", "r")} | {EYE_UPPER[s][-1] for s in ("l", "r")}

    def rank(name: str) -> int:
        if name == "head":
            return 0
        if name.startswith(("upper_lip_l", "upper_lip_r", "lower_lip_l", "lower_lip_r")):
            return 1
        if name.startswith(("upper_lip_c", "lower_lip_c")):
            return 2
        return 3

    release = set()
    for t in triangles:
        for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            oa, ob = owner[a], owner[b]
            if oa is None or ob is None or oa == ob:
                continue
            if (
                {oa, ob} == {"jaw", "head"}
                or oa.startswith(("upper_lid", "lower_lid"))
                or ob.startswith(("upper_lid", "lower_lid"))
            ):
                continue  # the jaw meets the skull only at the outer ring; lids meet it at the eye corners
            loser = a if rank(oa) <= rank(ob) else b
            if loser not in keep:
                release.add(int(loser))
    for i in release:
        owner[i] = None
