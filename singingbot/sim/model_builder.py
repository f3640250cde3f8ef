"""Generate ``models/hobbs.xml`` (MJCF) and its skin texture from the canonical face mesh and ``configs/hobbs.yaml``.

This module is the source of truth for the model; ``models/build_hobbs.py`` runs it. Design:

- World frame = canonical face frame: x towards the subject's left, y up, z out of the face; gravity -y.
- A static ``head`` body holds the skull, eyes, teeth, mouth cavity, 29 servo horns and the effector
  bodies that carry skin anchor vertices. The skin is a 2D flex; its free vertices are bodies with three
  slide joints under the world (gravity-compensated), its anchored vertices are owned by the skull or by
  effector bodies.
- The neck is a separate 3-hinge chain ending in ``head_mount``. Its pose is applied to the rendered head
  as a rigid transform (see :mod:`singingbot.sim.render`): MuJoCo warns about a singular flex inertia when
  skin vertex bodies sit inside a jointed subtree, and the notes measured that.
- Every face motor is a position servo on a horn hinge (``<motor>_horn``) whose angle equals the horn
  angle of the real servo; equality joint couplings (the linkage) make effector joints follow the horn
  with a fixed ratio, so one servo moves a region of skin.
"""

from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from singingbot.robot import MOTOR_NAMES, NECK_MOTORS, Motor, RobotConfig, load_robot_config
from singingbot.sim.canonical_mesh import CanonicalMesh, load_canonical_mesh
from singingbot.sim.face_regions import (
    EYE_LOWER,
    EYE_UPPER,
    FACE_OVAL,
    FaceLayout,
    build_layout,
    close_lips,
    upper_lid_body,
)
from singingbot.sim.texture import write_skin_texture

TIMESTEP = 1.0 / 120.0
TEXTURE_FILE = "assets/hobbs_skin.png"
CM = 0.01
NECK_PIVOT = np.array([0.0, -9.0, -4.0]) * CM
JAW_PIVOT = np.array([0.0, -1.2, -2.6]) * CM
EFFECTOR_MASS = 0.5
"""kg per effector body (linkage + carrier plate). Lighter carriers make the flex M+K solve ill-conditioned
(MuJoCo warns about singular inertia); gravity on them is compensated (gravcomp) as by counter springs."""
EFFECTOR_INERTIA = 1e-3
GEAR_DAMPING = 0.02
"""N m s/rad of viscous friction in each servo gearbox (the servo's own damping is the actuator's kv)."""
TISSUE_STIFFNESS = 1.0
"""N/m per axis tethering each free skin vertex to its rest position (the subcutaneous tissue over the skull).
Without it a stretch-only membrane has zero-energy slack modes: the face came back to rest 0.06-0.12 grey
levels (mean) off after a pose, a different way after each; with 1 N/m (~1 % of the membrane's E x t =
90 N/m) at most 0.02 off (3 N/m: exact, but the tether held the lowered brows back: browDown 0.70 -> 0.53).
Far below the stability limit of an explicit spring on a 0.3 g vertex at 1/120 s."""
STAGE_MASS = 0.02
"""kg of the intermediate stages of a serial linkage (they carry no skin)."""
STAGE_INERTIA = 1e-5
LINK_SOLREF = "0.004 1"
LINK_SOLIMP = "0.999 0.9999 0.001 0.5 2"
"""Linkage equality constraints: stiff (4 ms time constant, stable under the discrete integrator) with
impedance near 1. They still give a little under load: the mouth corner, pulling against the most skin,
reaches ~80% of its travel at full command; brows, cheeks and jaw reach 97-99%."""
SKIN_YOUNG = 3e4
"""Pa; soft silicone (Ecoflex-00-30-like). The notes measured E = 3e4, 1e5 and 1e6 stable."""


@dataclass(frozen=True)
class ServoClass:
    """Physical servo parameters: position gain (N m/rad), torque limit (N m), reflected rotor inertia (kg m^2)."""

    kp: float
    torque: float
    armature: float


SERVOS = {
    # kp = stall torque / 3 deg of horn error, as a stiff hobby-servo position loop
    # armature = the gearbox's reflected rotor inertia (rotor ~2e-7 kg m^2 x ratio^2, ratio ~100-300); with
    # less the stiff position loop (sqrt(kp / armature) x dt > 1.5) chatters bang-bang at the torque limit
    "face": ServoClass(kp=19.0, torque=1.0, armature=2e-3),  # ~10 kg cm standard hobby servo (MG996R class)
    "lips": ServoClass(kp=47.5, torque=2.5, armature=5e-3),  # ~25 kg cm digital servo (DS3225 class)
    "jaw": ServoClass(kp=115.0, torque=6.0, armature=5e-3),  # ~60 kg cm high-torque servo (DS5160 class)
    "neck": ServoClass(kp=190.0, torque=10.0, armature=0.02),  # ~100 kg cm high-torque servo
}


def servo_class(motor: Motor) -> ServoClass:
    """The physical servo of a motor, by its ``servo_class`` in the robot YAML.

    The lip and corner linkages stretch the most skin (10 kg cm servos stalled at full stretch), so
    configs/hobbs.yaml gives them the "lips" class.
    """
    return SERVOS[motor.servo_class]


@dataclass(frozen=True)
class Stage:
    """One joint of an effector chain, coupled to a servo horn.

    ``travel`` is the joint displacement (metres for slides, radians for hinges) between command 0
    and command 1 of ``motor``; the linkage ratio is travel / horn span.
    """

    motor: str
    kind: str
    axis: tuple[float, float, float]
    travel: float


@dataclass
class Chain:
    """A serial chain of coupled joints whose last body (named ``name``) owns skin vertices."""

    name: str
    parent: str
    pos: np.ndarray
    stages: list[Stage]
    geoms: list[str] = field(default_factory=list)


def _unit(v: tuple[float, float, float]) -> tuple[float, float, float]:
    a = np.asarray(v, dtype=float)
    a = a / np.linalg.norm(a)
    return (float(a[0]), float(a[1]), float(a[2]))


def _slide_along(motor: str, displacement: np.ndarray) -> Stage:
    """A slide stage that moves its carrier by ``displacement`` (metres, (3,)) over the motor's range."""
    return Stage(motor, "slide", _unit(tuple(displacement)), float(np.linalg.norm(displacement)))


def _deg(x: float) -> float:
    return float(np.deg2rad(x))


LID_OVERLAP = 0.0015
"""m the shut upper lid passes below its lower-lid partner (no gap; 1.5 mm read as more closed than 0.4 or 3)."""


def lid_closing_angles(vertices: np.ndarray, center: np.ndarray, side: str) -> list[float]:
    """Hinge angle (rad, about +x through the eyeball centre) that brings each inner upper-lid contour vertex
    (outer -> inner) down onto its lower-lid partner (same index, same x in the canonical mesh)."""
    angles = []
    for iu, il in zip(EYE_UPPER[side][1:-1], EYE_LOWER[side], strict=True):
        u, low = vertices[iu] - center, vertices[il] - center
        r = np.hypot(u[1], u[2])
        target = np.clip((low[1] - LID_OVERLAP) / r, -1.0, 1.0)
        angles.append(float(np.arctan2(u[1], u[2]) - np.arcsin(target)))
    return angles


def effector_chains(layout: FaceLayout, vertices: np.ndarray, robot: RobotConfig | None = None) -> list[Chain]:
    """The linkages: which motors move which skin region, in which direction and how far.

    ``robot`` (default ``configs/hobbs.yaml``) gives the upper lids' rest command: the canonical mesh is the
    rest pose, and each lid vertex must close onto its partner at command 1.
    """
    robot = robot or load_robot_config()
    owner = np.array([o or "" for o in layout.owner])

    def centroid(name: str) -> np.ndarray:
        idx = np.flatnonzero(owner == name)
        return vertices[idx].mean(axis=0) if len(idx) else np.zeros(3)

    chains: list[Chain] = []
    for s, sx in (("l", 1.0), ("r", -1.0)):
        c = layout.eye_center[s]
        # brow_mid follows the mean of the inner and outer carriers (a whiffletree between them)
        down_in, down_out = np.array(_unit((-sx * 0.9, -1, 0.1))) * 0.012, np.array(_unit((-sx * 0.5, -1, 0))) * 0.020
        down_mid = (down_in + down_out) / 2
        chains += [
            Chain(
                f"brow_mid_{s}",
                "head",
                centroid(f"brow_mid_{s}"),
                [
                    Stage(f"brow_inner_up_{s}", "slide", _unit((0, 1, 0.15)), 0.006),
                    Stage(f"brow_outer_up_{s}", "slide", _unit((0, 1, 0.1)), 0.008),
                    _slide_along(f"brow_down_{s}", down_mid),
                ],
            ),
        ]
        chains += [
            Chain(
                f"brow_in_{s}",
                "head",
                centroid(f"brow_in_{s}"),
                [
                    Stage(f"brow_inner_up_{s}", "slide", _unit((0, 1, 0.15)), 0.012),
                    _slide_along(f"brow_down_{s}", down_in),
                ],
            ),
            Chain(
                f"brow_out_{s}",
                "head",
                centroid(f"brow_out_{s}"),
                [
                    Stage(f"brow_outer_up_{s}", "slide", _unit((0, 1, 0.1)), 0.016),
                    _slide_along(f"brow_down_{s}", down_out),
                ],
            ),
            Chain(
                f"eye_{s}",
                "head",
                c,
                [
                    Stage("eye_yaw", "hinge", (0, 1, 0), _deg(60)),
                    Stage("eye_pitch", "hinge", (-1, 0, 0), _deg(40)),
                ],
            ),
            *[
                Chain(upper_lid_body(s, k), "head", c, [Stage(f"upper_lid_{s}", "hinge", (1, 0, 0), travel)])
                for k, travel in enumerate(
                    np.array(lid_closing_angles(vertices, c, s)) / (1.0 - robot.motor(f"upper_lid_{s}").rest)
                )
            ],
            Chain(f"lower_lid_{s}", "head", c, [Stage(f"lower_lid_{s}", "hinge", (-1, 0, 0), _deg(14))]),
            Chain(
                f"cheek_{s}",
                "head",
                centroid(f"cheek_{s}"),
                [
                    Stage(f"cheek_raise_{s}", "slide", _unit((sx * 0.15, 0.94, 0.3)), 0.012),
                ],
            ),
            Chain(
                f"nose_{s}",
                "head",
                centroid(f"nose_{s}"),
                [
                    Stage("nose_sneer", "slide", _unit((sx * 0.25, 1, 0.15)), 0.015),
                ],
            ),
            Chain(
                f"upper_lip_{s}",
                "head",
                centroid(f"upper_lip_{s}"),
                [
                    Stage(f"upper_lip_raise_{s}", "slide", _unit((0, 1, 0.25)), 0.010),
                    Stage("lip_pucker", "slide", _unit((-sx * 1.2, 0, 1)), 0.011),
                ],
            ),
            Chain(
                f"corner_{s}",
                "head",
                centroid(f"corner_{s}"),
                [
                    Stage(f"mouth_corner_pull_{s}", "slide", _unit((sx * 0.6, 0.75, -0.3)), 0.028),
                    Stage(f"mouth_corner_depress_{s}", "slide", _unit((sx * 0.8, -1, 0)), 0.012),
                    Stage(f"mouth_stretch_{s}", "slide", _unit((sx, -0.2, -0.3)), 0.030),
                    Stage("lip_pucker", "slide", _unit((-sx * 0.8, 0, 0.6)), 0.018),
                    # a second arm on the jaw horn lowers the corners by about a third of the lower lip's drop
                    # (left on the skull, the corners stayed high over an open jaw, which read as a smile)
                    Stage("jaw_open", "slide", _unit((0, -1, -0.2)), 0.014),
                ],
            ),
        ]
    chains += [
        Chain(
            "upper_lip_c",
            "head",
            centroid("upper_lip_c"),
            [
                Stage("lip_pucker", "slide", (0, 0, 1), 0.008),
                Stage("upper_lip_raise_l", "slide", _unit((0, 1, 0.25)), 0.005),
                Stage("upper_lip_raise_r", "slide", _unit((0, 1, 0.25)), 0.005),
            ],
        ),
        Chain(
            "jaw",
            "head",
            JAW_PIVOT,
            [
                Stage("jaw_forward", "slide", (0, 0, 1), 0.005),
                Stage("jaw_lateral", "slide", (1, 0, 0), 0.010),
                Stage("jaw_open", "hinge", (1, 0, 0), _deg(28)),
            ],
        ),
        Chain(
            "lower_lip_c",
            "jaw",
            centroid("lower_lip_c"),
            [
                Stage("lip_pucker", "slide", (0, 0, 1), 0.008),
                Stage("lower_lip_depress_l", "slide", _unit((0, -1, 0.15)), 0.003),
                Stage("lower_lip_depress_r", "slide", _unit((0, -1, 0.15)), 0.003),
            ],
        ),
    ]
    for s, sx in (("l", 1.0), ("r", -1.0)):
        chains.append(Chain(f"lower_lip_{s}", "jaw", centroid(f"lower_lip_{s}"), [
            Stage(f"lower_lip_depress_{s}", "slide", _unit((0, -1, 0.15)), 0.006),
            Stage("lip_pucker", "slide", _unit((-sx * 1.0, 0.6, 1)), 0.010),
        ]))  # fmt: skip
    return chains


# ----------------------------------------------------------------------------------------------- meshes
def sphere_patch(radius: float, elev: tuple[float, float], azim: tuple[float, float], n: int = 10) -> tuple:
    """A double-sided spherical patch (lid shell) around the origin; angles in radians.

    Elevation is measured up from the horizontal +z direction, azimuth from +z towards +x.
    Returns (vertices (k, 3), faces (m, 3)).
    """
    th = np.linspace(elev[0], elev[1], n)
    ph = np.linspace(azim[0], azim[1], 2 * n)
    verts = [
        (radius * np.cos(t) * np.sin(p), radius * np.sin(t), radius * np.cos(t) * np.cos(p)) for t in th for p in ph
    ]
    faces = []
    w = len(ph)
    for i in range(n - 1):
        for j in range(w - 1):
            a, b, c, d = i * w + j, i * w + j + 1, (i + 1) * w + j, (i + 1) * w + j + 1
            faces += [(a, b, d), (a, d, c), (a, d, b), (a, c, d)]
    return np.array(verts), np.array(faces)


def teeth_arch(front_z: float, y: tuple[float, float], half_width: float, depth: float, n: int = 12) -> tuple:
    """A curved band of teeth (closed box swept along an arch), metres. Returns (vertices, faces)."""
    phi = np.linspace(-1.0, 1.0, n)
    xs = half_width * np.sin(phi)
    zs = front_z - depth * (1 - np.cos(phi)) / (1 - np.cos(1.0))
    thick = 0.003
    verts = []
    for x, z, p in zip(xs, zs, phi, strict=True):
        nx, nz = np.sin(p), np.cos(p)
        for yy in y:
            verts.append((x, yy, z))
            verts.append((x - thick * nx, yy, z - thick * nz))
    verts = np.array(verts)
    faces = []
    for k in range(n - 1):
        a = 4 * k
        b = a + 4
        # order per station: (top front, top back, bottom front, bottom back)
        tf, tb, bf, bb = a, a + 1, a + 2, a + 3
        tf2, tb2, bf2, bb2 = b, b + 1, b + 2, b + 3
        faces += [(tf, bf, bf2), (tf, bf2, tf2), (tb, tb2, bb2), (tb, bb2, bb)]
        faces += [(tf, tf2, tb2), (tf, tb2, tb), (bf, bb, bb2), (bf, bb2, bf2)]
    faces += [
        (0, 1, 3),
        (0, 3, 2),
        (4 * (n - 1), 4 * (n - 1) + 2, 4 * (n - 1) + 3),
        (4 * (n - 1), 4 * (n - 1) + 3, 4 * (n - 1) + 1),
    ]
    return verts, np.array(faces)


def _fmt(a: np.ndarray, digits: int = 5) -> str:
    return " ".join(
        f"{x:.{digits}f}".rstrip("0").rstrip(".") if "." in f"{x:.{digits}f}" else f"{x}" for x in np.ravel(a)
    )


def _v(a: np.ndarray | tuple) -> str:
    return _fmt(np.asarray(a, dtype=float), 5)


HEAD_CENTER = np.array([0.0, 0.5, -4.5]) * CM
HEAD_RADII = np.array([7.9, 10.0, 9.5]) * CM


def _slerp(a: np.ndarray, b: np.ndarray, t: float) -> np.ndarray:
    omega = np.arccos(np.clip(a @ b, -1.0, 1.0))
    if omega < 1e-6:
        return a
    return (np.sin((1 - t) * omega) * a + np.sin(t * omega) * b) / np.sin(omega)


def head_shell(ring: np.ndarray, rows: int = 10, inset: float = 0.0008) -> tuple[np.ndarray, np.ndarray]:
    """Close the head behind the face: sweep each point of the face's outer ring back to the occiput.

    Every ring point travels along a great circle (about :data:`HEAD_CENTER`) towards the back pole
    while its distance blends into the head ellipsoid (:data:`HEAD_RADII`). The first row sits
    ``inset`` metres inside the skin's edge so there is no visible seam. Returns a double-sided mesh
    (vertices (k, 3) metres, faces (m, 3)).
    """
    back = np.array([0.0, 0.0, -1.0])
    n = len(ring)
    verts = []
    for k in range(rows):
        t = k / rows
        w = min(1.0, t / 0.4)
        w = w * w * (3 - 2 * w)
        for b in ring:
            d = b - HEAD_CENTER
            r0 = np.linalg.norm(d) - inset
            u = _slerp(d / np.linalg.norm(d), back, t)
            r_e = 1.0 / np.sqrt(((u / HEAD_RADII) ** 2).sum())
            verts.append(HEAD_CENTER + u * ((1 - w) * r0 + w * r_e))
    verts.append(HEAD_CENTER + back * HEAD_RADII[2])
    pole = len(verts) - 1
    faces = []
    for k in range(rows - 1):
        for i in range(n):
            a, b = k * n + i, k * n + (i + 1) % n
            c, d = a + n, b + n
            faces += [(a, b, d), (a, d, c)]
    for i in range(n):
        faces.append(((rows - 1) * n + i, (rows - 1) * n + (i + 1) % n, pole))
    faces = np.array(faces)
    return np.array(verts), np.concatenate([faces, faces[:, ::-1]])


# ----------------------------------------------------------------------------------------------- XML
@dataclass
class ModelParts:
    mesh: CanonicalMesh
    layout: FaceLayout
    robot: RobotConfig
    chains: list[Chain]


def _horn_name(motor: str) -> str:
    return f"{motor}_horn"


def _chain_body_xml(
    chain: Chain, robot: RobotConfig, geoms: list[str], indent: str, pos: np.ndarray
) -> tuple[str, list[str]]:
    """Nested bodies of one chain (``pos`` relative to the parent body); returns (xml, equality lines)."""
    lines, eq = [], []
    for k, st in enumerate(chain.stages):
        body = chain.name if k == len(chain.stages) - 1 else f"{chain.name}__{k}"
        jname = f"{chain.name}__{st.motor}"
        motor = robot.motor(st.motor)
        span = np.deg2rad(motor.span_deg)
        ratio = st.travel / span
        ind = indent + "  " * k
        last = k == len(chain.stages) - 1
        mass, inertia = (EFFECTOR_MASS, EFFECTOR_INERTIA) if last else (STAGE_MASS, STAGE_INERTIA)
        lines.append(f'{ind}<body name="{body}" pos="{_v(pos)}" gravcomp="1">')
        lines.append(f'{ind}  <inertial pos="0 0 0" mass="{mass:g}" diaginertia="{_v([inertia] * 3)}"/>')
        lines.append(f'{ind}  <joint name="{jname}" type="{st.kind}" axis="{_v(st.axis)}"/>')
        eq.append(
            f'    <joint name="link_{jname}" joint1="{jname}" joint2="{_horn_name(st.motor)}" polycoef="0 {ratio:.6g} 0 0 0" solref="{LINK_SOLREF}" solimp="{LINK_SOLIMP}"/>'
        )
        pos = np.zeros(3)
    ind = indent + "  " * len(chain.stages)
    lines += [ind + g for g in geoms]
    for k in reversed(range(len(chain.stages))):
        lines.append(indent + "  " * k + "</body>")
    return "\n".join(lines), eq


def build_parts(robot: RobotConfig | None = None, mesh: CanonicalMesh | None = None) -> ModelParts:
    robot = robot or load_robot_config()
    mesh = mesh or load_canonical_mesh()
    mesh = replace(mesh, vertices=close_lips(mesh.vertices))
    layout = build_layout(mesh)
    return ModelParts(mesh, layout, robot, effector_chains(layout, mesh.vertices, robot))


def build_mjcf(parts: ModelParts) -> str:
    """Return the full MJCF text for Hobbs."""
    mesh, layout, robot, chains = parts.mesh, parts.layout, parts.robot, parts.chains
    v = mesh.vertices
    R = layout.eye_radius
    chain_pos = {c.name: c.pos for c in chains}

    def world_pos(name: str) -> np.ndarray:
        return np.zeros(3) if name == "head" else chain_pos[name]

    assets, geoms_by_body = [], {c.name: [] for c in chains}
    head_extra: list[str] = []
    # Eyes: eyeball, iris, pupil; lid shells.
    for s in ("l", "r"):
        geoms_by_body[f"eye_{s}"] += [
            f'<geom name="eyeball_{s}" type="sphere" size="{R:.5f}" material="sclera"/>',
            f'<geom name="iris_{s}" type="ellipsoid" size="{0.46 * R:.5f} {0.46 * R:.5f} {0.12 * R:.5f}" pos="0 0 {0.935 * R:.5f}" material="iris"/>',
            f'<geom name="pupil_{s}" type="ellipsoid" size="{0.2 * R:.5f} {0.2 * R:.5f} {0.05 * R:.5f}" pos="0 0 {1.04 * R:.5f}" material="pupil"/>',
        ]
        c = layout.eye_center[s]
        head_extra.append(
            f'<geom name="socket_{s}" type="sphere" size="{1.25 * R:.5f}" pos="{_v(c - np.array([0, 0, 0.45 * R]))}" material="socket"/>'
        )
        up = v[list(EYE_UPPER[s][1:-1])] - c
        elev = np.arctan2(up[:, 1], np.hypot(up[:, 2], up[:, 0]))
        rad = float(np.linalg.norm(v[list(EYE_UPPER[s])] - c, axis=1).min()) - 0.0006
        lid_edge = float(elev.max()) - _deg(4)
        pv, pf = sphere_patch(rad, (lid_edge, _deg(80)), (-_deg(70), _deg(70)))
        assets.append(
            f'    <mesh name="lid_{s}" vertex="{_fmt(pv)}" face="{" ".join(map(str, pf.ravel()))}" inertia="shell"/>'
        )
        geoms_by_body[f"upper_lid_{s}"].append(f'<geom name="lid_{s}" type="mesh" mesh="lid_{s}" material="lid"/>')
    # Teeth, tongue, mouth cavity.
    tv, tf = teeth_arch(0.0468, (-0.0372, -0.0436), 0.0175, 0.0055)
    assets.append(
        f'    <mesh name="teeth_upper" vertex="{_fmt(tv)}" face="{" ".join(map(str, tf.ravel()))}" inertia="shell"/>'
    )
    jaw = world_pos("jaw")
    lv, lf = teeth_arch(0.0455, (-0.0445, -0.0500), 0.0165, 0.0055)
    assets.append(
        f'    <mesh name="teeth_lower" vertex="{_fmt(lv - jaw)}" face="{" ".join(map(str, lf.ravel()))}" inertia="shell"/>'
    )
    geoms_by_body["jaw"] += [
        '<geom name="teeth_lower" type="mesh" mesh="teeth_lower" material="teeth"/>',
        f'<geom name="cavity_lower" type="ellipsoid" size="0.025 0.014 0.016" pos="{_v(np.array([0, -0.052, 0.029]) - jaw)}" material="cavity"/>',
        f'<geom name="tongue" type="ellipsoid" size="0.016 0.005 0.016" pos="{_v(np.array([0, -0.0505, 0.031]) - jaw)}" material="tongue"/>',
    ]
    ring = v[list(FACE_OVAL)]
    sv, sf = head_shell(ring)
    assets.append(
        f'    <mesh name="cranium" vertex="{_fmt(sv)}" face="{" ".join(map(str, sf.ravel()))}" inertia="shell"/>'
    )
    ear_x = float(np.abs(ring[:, 0]).max()) - 0.001
    head_geoms = [
        '<geom name="cranium" type="mesh" mesh="cranium" material="skull"/>',
        f'<geom name="hair" type="ellipsoid" size="{_v(HEAD_RADII * np.array([1.04, 1.02, 0.95]))}" pos="{_v(HEAD_CENTER + np.array([0, 0.02, -0.026]))}" material="hair"/>',
        f'<geom name="ear_l" type="ellipsoid" size="0.007 0.028 0.016" pos="{_v((ear_x, 0.002, -0.034))}" euler="0 0.3 0" material="skull"/>',
        f'<geom name="ear_r" type="ellipsoid" size="0.007 0.028 0.016" pos="{_v((-ear_x, 0.002, -0.034))}" euler="0 -0.3 0" material="skull"/>',
        '<geom name="neck" type="capsule" fromto="0 -0.06 -0.045 0 -0.17 -0.045" size="0.05" material="skull"/>',
        '<geom name="cavity_upper" type="ellipsoid" size="0.026 0.012 0.016" pos="0 -0.041 0.028" material="cavity"/>',
        '<geom name="teeth_upper" type="mesh" mesh="teeth_upper" material="teeth"/>',
        *head_extra,
    ]
    # Horns: one hinge per face motor, hidden inside the head.
    eq_lines: list[str] = []
    head_lines = [f"      {g}" for g in head_geoms]
    first_pos = {}
    for c in chains:
        for st in c.stages:
            first_pos.setdefault(st.motor, world_pos(c.name))
    for name in MOTOR_NAMES:
        if name in NECK_MOTORS:
            continue
        m = robot.motor(name)
        lo, hi = np.deg2rad(m.range_deg)
        rest = lo + m.rest * (hi - lo)
        sc = servo_class(robot.motor(name))
        p = first_pos[name] + np.array([0, 0, -0.03])
        head_lines += [
            f'      <body name="{_horn_name(name)}" pos="{_v(p)}">',
            '        <inertial pos="0 0 0" mass="0.003" diaginertia="1e-7 1e-7 1e-7"/>',
            f'        <joint name="{_horn_name(name)}" type="hinge" axis="1 0 0" range="{lo:.6f} {hi:.6f}" ref="{rest:.6f}" armature="{sc.armature:g}" damping="{GEAR_DAMPING:g}"/>',
            "      </body>",
        ]
    for c in chains:
        if c.parent != "head":
            continue
        inner = list(geoms_by_body[c.name])
        for cj in chains:  # lower-lip chains hang on the jaw
            if cj.parent == c.name:
                xj, eqj = _chain_body_xml(cj, robot, geoms_by_body[cj.name], "", cj.pos - c.pos)
                inner += xj.splitlines()
                eq_lines += eqj
        xml, eq = _chain_body_xml(c, robot, inner, "      ", c.pos)
        head_lines.append(xml)
        eq_lines += eq
    # Skin: free vertex bodies + flex.
    free_lines, bodies, local = [], [], []
    for i, o in enumerate(layout.owner):
        if o is None:
            name = f"skin_{i}"
            free_lines += [
                f'    <body name="{name}" pos="{_v(v[i])}" gravcomp="1">',
                '      <inertial pos="0 0 0" mass="0.0003" diaginertia="1e-9 1e-9 1e-9"/>',
                '      <joint class="skin_vertex" axis="1 0 0"/><joint class="skin_vertex" axis="0 1 0"/>'
                '<joint class="skin_vertex" axis="0 0 1"/>',
                "    </body>",
            ]
            bodies.append(name)
            local.append(np.zeros(3))
        else:
            bodies.append(o)
            local.append(v[i] - world_pos(o))
    uv = mesh.uv  # MuJoCo's texture v runs down the PNG rows, as the canonical UVs do
    actuators = []
    for name in MOTOR_NAMES:
        m = robot.motor(name)
        lo, hi = np.deg2rad(m.range_deg)
        sc = servo_class(robot.motor(name))
        joint = name if name in NECK_MOTORS else _horn_name(name)
        actuators.append(
            f'    <position name="{name}" joint="{joint}" kp="{sc.kp:g}" dampratio="1" ctrlrange="{lo:.6f} {hi:.6f}" forcerange="{-sc.torque:g} {sc.torque:g}"/>'
        )
    neck = {n: robot.motor(n) for n in NECK_MOTORS}

    def neck_joint(name: str, axis: str) -> str:
        lo, hi = np.deg2rad(neck[name].range_deg)
        sc = servo_class(robot.motor(name))
        return f'<joint name="{name}" type="hinge" axis="{axis}" range="{lo:.6f} {hi:.6f}" armature="{sc.armature:g}" damping="{GEAR_DAMPING:g}"/>'

    n_free = sum(o is None for o in layout.owner)
    return f"""<!-- Hobbs: 29 face servos + 3 neck servos, flex silicone skin. GENERATED by models/build_hobbs.py
     (singingbot/sim/model_builder.py) from configs/hobbs.yaml and MediaPipe's canonical face mesh; do not edit.
     Skin: {len(v)} vertices ({n_free} free), {len(layout.triangles)} triangles. -->
<mujoco model="hobbs">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option timestep="{TIMESTEP:.9f}" integrator="discrete" solver="Newton" gravity="0 -9.81 0" iterations="100" ls_iterations="10"/>
  <visual>
    <global offwidth="1024" offheight="1024" fovy="30"/>
    <quality shadowsize="1024" offsamples="0"/>
    <headlight ambient="0.42 0.42 0.42" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <map znear="0.05" zfar="20"/>
  </visual>
  <default>
    <geom contype="0" conaffinity="0" group="1"/>
    <default class="skin_vertex">
      <joint type="slide" stiffness="{TISSUE_STIFFNESS:g}"/>
    </default>
  </default>
  <asset>
    <texture name="backdrop" type="skybox" builtin="flat" rgb1="0.36 0.42 0.50" rgb2="0.36 0.42 0.50" width="16" height="16"/>
    <texture name="skin" type="2d" file="{TEXTURE_FILE}"/>
    <material name="skin" texture="skin" specular="0.15" shininess="0.25"/>
    <material name="skull" rgba="0.878 0.706 0.604 1" specular="0.1" shininess="0.2"/>
    <material name="lid" rgba="0.86 0.68 0.58 1" specular="0.1" shininess="0.2"/>
    <material name="hair" rgba="0.16 0.11 0.08 1" specular="0.05"/>
    <material name="sclera" rgba="0.95 0.94 0.92 1" specular="0.5" shininess="0.8"/>
    <material name="iris" rgba="0.30 0.20 0.12 1" specular="0.3"/>
    <material name="pupil" rgba="0.02 0.02 0.02 1" specular="0.6"/>
    <material name="teeth" rgba="0.78 0.75 0.68 1" specular="0.1"/>
    <material name="cavity" rgba="0.20 0.04 0.05 1" specular="0"/>
    <material name="socket" rgba="0.62 0.40 0.36 1" specular="0"/>
    <material name="tongue" rgba="0.62 0.25 0.27 1" specular="0.1"/>
    <material name="shirt" rgba="0.20 0.28 0.38 1" specular="0.05"/>
{chr(10).join(assets)}
  </asset>
  <worldbody>
    <light name="key" directional="true" pos="0.3 0.4 1" dir="-0.3 -0.35 -1" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1" castshadow="false"/>
    <light name="fill" directional="true" pos="-0.5 0 0.6" dir="0.6 0 -0.8" diffuse="0.15 0.15 0.15" specular="0 0 0" castshadow="false"/>
    <camera name="front" pos="0 0.01 0.52" xyaxes="1 0 0 0 1 0" fovy="30"/>
    <body name="torso" pos="0 -0.215 -0.05">
      <geom name="shoulders" type="ellipsoid" size="0.18 0.055 0.1" material="shirt"/>
    </body>
    <body name="neck_yaw_link" pos="{_v(NECK_PIVOT)}">
      <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
      {neck_joint("neck_yaw", "0 1 0")}
      <body name="neck_pitch_link">
        <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
        {neck_joint("neck_pitch", "1 0 0")}
        <body name="head_mount">
          <inertial pos="0 0.1 0.03" mass="3.5" diaginertia="0.02 0.018 0.016"/>
          {neck_joint("neck_roll", "0 0 -1")}
          <site name="head_mount" pos="0 0 0"/>
        </body>
      </body>
    </body>
    <body name="head">
{chr(10).join(head_lines)}
    </body>
{chr(10).join(free_lines)}
  </worldbody>
  <deformable>
    <flex name="skin" dim="2" radius="0.0008" material="skin"
          body="{" ".join(bodies)}"
          vertex="{_fmt(np.array(local))}"
          element="{" ".join(map(str, layout.triangles.ravel()))}"
          texcoord="{_fmt(uv)}">
      <contact contype="0" conaffinity="0" selfcollide="none"/>
      <elasticity young="{SKIN_YOUNG:g}" poisson="0.45" thickness="0.003" damping="0.01" elastic2d="stretch"/>
    </flex>
  </deformable>
  <equality>
{chr(10).join(eq_lines)}
  </equality>
  <actuator>
{chr(10).join(actuators)}
  </actuator>
</mujoco>
"""


def write_model(models_dir: Path, robot_config: Path | None = None) -> Path:
    """Write ``hobbs.xml`` and ``assets/hobbs_skin.png`` into ``models_dir``; return the XML path."""
    parts = build_parts(load_robot_config(robot_config))
    write_skin_texture(parts.mesh.uv, models_dir / TEXTURE_FILE)
    path = models_dir / "hobbs.xml"
    path.write_text(build_mjcf(parts))
    return path
