"""The robot's MJCF text, ``hobbs.xml``: bodies, joints, skin, linkages, servos (the scene is :mod:`.scene`).

Every element takes its defaults from classes nested under the top class ``hobbs`` (the robot's root bodies
carry ``childclass="hobbs"``), as MuJoCo Menagerie models do; rigid meshes are asset files
(:mod:`.mesh_assets`). The skin stays an inline ``<flex>``: it is a low-level flex on existing bodies (the
skull, the carriers, the free vertex bodies), which ``<flexcomp>`` -- the only flex element that reads a
mesh file -- cannot express (it makes its own bodies).
"""

import numpy as np

from singingbot.motor_layout import MotorLayout
from singingbot.sim.face_regions import FACE_OVAL
from singingbot.sim.model.linkages import Chain
from singingbot.sim.model.mesh_assets import MeshAsset, mesh_assets
from singingbot.sim.model.meshes import HEAD_CENTER, HEAD_RADII
from singingbot.sim.model.parts import ModelParts, build_model_parts
from singingbot.sim.model.servos import default_class, defaults_xml, servo_class_name
from singingbot.sim.model.text import fmt, vec

ROOT_CLASS = "hobbs"
"""The top default class; every other class is nested in it."""
TIMESTEP = 1.0 / 120.0
TEXTURE_NAME = "hobbs_skin.png"
"""The skin texture, in the model folder's ``assets/`` (``<compiler texturedir="assets">``)."""
CM = 0.01
NECK_PIVOT = np.array([0.0, -9.0, -4.0]) * CM
EFFECTOR_MASS = 0.5
"""kg per effector body (linkage + carrier plate). Lighter carriers make the flex M+K solve ill-conditioned
(MuJoCo warns about singular inertia); gravity on them is compensated (gravcomp) as by counter springs."""
EFFECTOR_INERTIA = 1e-3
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
HORN_DROP = np.array([0, 0, -0.03])
"""m from a motor's first linkage body to its horn (the horns sit hidden inside the head)."""


def _horn_name(motor: str) -> str:
    return f"{motor}_horn"


def _chain_body_xml(
    chain: Chain, motors: MotorLayout, geoms: list[str], indent: str, pos: np.ndarray
) -> tuple[str, list[str]]:
    """Nested bodies of one chain (``pos`` relative to the parent body); returns (xml, equality lines)."""
    lines, eq = [], []
    for k, st in enumerate(chain.stages):
        body = chain.name if k == len(chain.stages) - 1 else f"{chain.name}__{k}"
        jname = f"{chain.name}__{st.motor}"
        span = np.deg2rad(motors.motor(st.motor).span_deg)
        ratio = st.travel / span
        ind = indent + "  " * k
        last = k == len(chain.stages) - 1
        mass, inertia = (EFFECTOR_MASS, EFFECTOR_INERTIA) if last else (STAGE_MASS, STAGE_INERTIA)
        lines.append(f'{ind}<body name="{body}" pos="{vec(pos)}" gravcomp="1">')
        lines.append(f'{ind}  <inertial pos="0 0 0" mass="{mass:g}" diaginertia="{vec([inertia] * 3)}"/>')
        lines.append(f'{ind}  <joint name="{jname}" type="{st.kind}" axis="{vec(st.axis)}"/>')
        eq.append(
            f'    <joint name="link_{jname}" joint1="{jname}" joint2="{_horn_name(st.motor)}" polycoef="0 {ratio:.6g} 0 0 0" solref="{LINK_SOLREF}" solimp="{LINK_SOLIMP}"/>'
        )
        pos = np.zeros(3)
    ind = indent + "  " * len(chain.stages)
    lines += [ind + g for g in geoms]
    for k in reversed(range(len(chain.stages))):
        lines.append(indent + "  " * k + "</body>")
    return "\n".join(lines), eq


def _eye_geoms(parts: ModelParts, side: str) -> list[str]:
    """Eyeball, iris and pupil of one eye (in its ``eye_<side>`` body)."""
    r = parts.skin.eye_radius
    return [
        f'<geom name="eyeball_{side}" type="sphere" size="{r:.5f}" material="sclera"/>',
        f'<geom name="iris_{side}" type="ellipsoid" size="{0.46 * r:.5f} {0.46 * r:.5f} {0.12 * r:.5f}" pos="0 0 {0.935 * r:.5f}" material="iris"/>',
        f'<geom name="pupil_{side}" type="ellipsoid" size="{0.2 * r:.5f} {0.2 * r:.5f} {0.05 * r:.5f}" pos="0 0 {1.04 * r:.5f}" material="pupil"/>',
    ]


def _socket_geom(parts: ModelParts, side: str) -> str:
    """The dark eye socket behind one eyeball (on the head)."""
    r, c = parts.skin.eye_radius, parts.skin.eye_center[side]
    return f'<geom name="socket_{side}" type="sphere" size="{1.25 * r:.5f}" pos="{vec(c - np.array([0, 0, 0.45 * r]))}" material="socket"/>'


def _jaw_geoms(parts: ModelParts) -> list[str]:
    """Lower teeth, lower mouth cavity and tongue, in the jaw's frame."""
    jaw = parts.body_pos("jaw")
    return [
        '<geom name="teeth_lower" type="mesh" mesh="teeth_lower" material="teeth"/>',
        f'<geom name="cavity_lower" type="ellipsoid" size="0.025 0.014 0.016" pos="{vec(np.array([0, -0.052, 0.029]) - jaw)}" material="cavity"/>',
        f'<geom name="tongue" type="ellipsoid" size="0.016 0.005 0.016" pos="{vec(np.array([0, -0.0505, 0.031]) - jaw)}" material="tongue"/>',
    ]


def _carrier_geoms(parts: ModelParts) -> dict[str, list[str]]:
    """The geoms each chain's end body carries: eyes, lid shells, the jaw's teeth and cavity."""
    geoms: dict[str, list[str]] = {c.name: [] for c in parts.chains}
    for s in ("l", "r"):
        geoms[f"eye_{s}"] += _eye_geoms(parts, s)
        geoms[f"upper_lid_{s}"].append(f'<geom name="lid_{s}" type="mesh" mesh="lid_{s}" material="lid"/>')
    geoms["jaw"] += _jaw_geoms(parts)
    return geoms


def _head_geoms(parts: ModelParts) -> list[str]:
    """The static head's geoms: cranium, hair, ears, neck, upper cavity and teeth, eye sockets."""
    ring_x = np.abs(parts.mesh.vertices[list(FACE_OVAL)][:, 0])
    ear_x = float(ring_x.max()) - 0.001
    return [
        '<geom name="cranium" type="mesh" mesh="cranium" material="skull"/>',
        f'<geom name="hair" type="ellipsoid" size="{vec(HEAD_RADII * np.array([1.04, 1.02, 0.95]))}" pos="{vec(HEAD_CENTER + np.array([0, 0.02, -0.026]))}" material="hair"/>',
        f'<geom name="ear_l" type="ellipsoid" size="0.007 0.028 0.016" pos="{vec((ear_x, 0.002, -0.034))}" euler="0 0.3 0" material="skull"/>',
        f'<geom name="ear_r" type="ellipsoid" size="0.007 0.028 0.016" pos="{vec((-ear_x, 0.002, -0.034))}" euler="0 -0.3 0" material="skull"/>',
        '<geom name="neck" type="capsule" fromto="0 -0.06 -0.045 0 -0.17 -0.045" size="0.05" material="skull"/>',
        '<geom name="cavity_upper" type="ellipsoid" size="0.026 0.012 0.016" pos="0 -0.041 0.028" material="cavity"/>',
        '<geom name="teeth_upper" type="mesh" mesh="teeth_upper" material="teeth"/>',
        *(_socket_geom(parts, s) for s in ("l", "r")),
    ]


def _horn_bodies(parts: ModelParts) -> list[str]:
    """One hinge body per face motor, hidden inside the head below its first linkage body."""
    first_pos: dict[str, np.ndarray] = {}
    for c in parts.chains:
        for st in c.stages:
            first_pos.setdefault(st.motor, parts.body_pos(c.name))
    lines = []
    for name in parts.motors.face_motors:
        m = parts.motors.motor(name)
        lo, hi = np.deg2rad(m.range_deg)
        rest = lo + m.rest * (hi - lo)
        cls = default_class(servo_class_name(m))
        lines += [
            f'      <body name="{_horn_name(name)}" pos="{vec(first_pos[name] + HORN_DROP)}">',
            '        <inertial pos="0 0 0" mass="0.003" diaginertia="1e-7 1e-7 1e-7"/>',
            f'        <joint name="{_horn_name(name)}" class="{cls}" type="hinge" axis="1 0 0" range="{lo:.6f} {hi:.6f}" ref="{rest:.6f}"/>',
            "      </body>",
        ]
    return lines


def _linkage_bodies(parts: ModelParts, geoms: dict[str, list[str]]) -> tuple[list[str], list[str]]:
    """The chains hanging on the head (with the chains hanging on them, e.g. the lower lip on the jaw);
    returns (body lines, equality lines coupling each joint to its horn)."""
    lines: list[str] = []
    equality: list[str] = []
    for c in parts.chains:
        if c.parent != "head":
            continue
        inner = list(geoms[c.name])
        for cj in parts.chains:
            if cj.parent == c.name:
                xj, eqj = _chain_body_xml(cj, parts.motors, geoms[cj.name], "", cj.pos - c.pos)
                inner += xj.splitlines()
                equality += eqj
        xml, eq = _chain_body_xml(c, parts.motors, inner, "      ", c.pos)
        lines.append(xml)
        equality += eq
    return lines, equality


def _skin_bodies(parts: ModelParts) -> tuple[list[str], list[str], np.ndarray]:
    """The free skin vertices' bodies (three slide joints each); returns (body lines, the flex's body of every
    vertex, every vertex's position (468, 3) in its body's frame)."""
    v = parts.mesh.vertices
    lines, bodies, local = [], [], []
    for i, owner in enumerate(parts.skin.owner):
        if owner is None:
            name = f"skin_{i}"
            lines += [
                f'    <body name="{name}" pos="{vec(v[i])}" gravcomp="1">',
                '      <inertial pos="0 0 0" mass="0.0003" diaginertia="1e-9 1e-9 1e-9"/>',
                '      <joint class="skin_vertex" axis="1 0 0"/><joint class="skin_vertex" axis="0 1 0"/>'
                '<joint class="skin_vertex" axis="0 0 1"/>',
                "    </body>",
            ]
            bodies.append(name)
            local.append(np.zeros(3))
        else:
            bodies.append(owner)
            local.append(v[i] - parts.body_pos(owner))
    return lines, bodies, np.array(local)


def _flex_xml(parts: ModelParts, bodies: list[str], local: np.ndarray) -> str:
    """The skin: a 2D stretch-only flex over ``bodies``, textured in the canonical mesh's UV layout (MuJoCo's
    texture v runs down the PNG rows, as the canonical UVs do)."""
    return f"""    <flex name="skin" dim="2" radius="0.0008" material="skin"
          body="{" ".join(bodies)}"
          vertex="{fmt(local)}"
          element="{" ".join(map(str, parts.skin.triangles.ravel()))}"
          texcoord="{fmt(parts.mesh.uv)}">
      <contact contype="0" conaffinity="0" selfcollide="none"/>
      <elasticity young="{SKIN_YOUNG:g}" poisson="0.45" thickness="0.003" damping="0.01" elastic2d="stretch"/>
    </flex>"""


def _actuators(motors: MotorLayout) -> tuple[list[str], list[str]]:
    """One position servo per motor in column order (neck servos on the neck hinges, face servos on their
    horns); returns (actuator lines, the ``home`` keyframe's ctrl values)."""
    neck = motors.neck_motors
    actuators, home = [], []
    for m in motors.motors:
        lo, hi = np.deg2rad(m.range_deg)
        joint = m.name if m.name in neck else _horn_name(m.name)
        actuators.append(
            f'    <position name="{m.name}" joint="{joint}" class="{default_class(servo_class_name(m))}" ctrlrange="{lo:.6f} {hi:.6f}"/>'
        )
        home.append(f"{lo + m.rest * (hi - lo):.6f}")
    return actuators, home


def _neck_joint(motors: MotorLayout, name: str, axis: str) -> str:
    m = motors.motor(name)
    lo, hi = np.deg2rad(m.range_deg)
    return f'<joint name="{name}" class="{default_class(servo_class_name(m))}" type="hinge" axis="{axis}" range="{lo:.6f} {hi:.6f}"/>'


def _neck_xml(motors: MotorLayout) -> str:
    """The 3-hinge neck chain (yaw, pitch, roll) ending in ``head_mount``, and the torso."""
    return f"""    <body name="torso" pos="0 -0.215 -0.05" childclass="{ROOT_CLASS}">
      <geom name="shoulders" type="ellipsoid" size="0.18 0.055 0.1" material="shirt"/>
    </body>
    <body name="neck_yaw_link" pos="{vec(NECK_PIVOT)}" childclass="{ROOT_CLASS}">
      <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
      {_neck_joint(motors, "neck_yaw", "0 1 0")}
      <body name="neck_pitch_link">
        <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
        {_neck_joint(motors, "neck_pitch", "1 0 0")}
        <body name="head_mount">
          <inertial pos="0 0.1 0.03" mass="3.5" diaginertia="0.02 0.018 0.016"/>
          {_neck_joint(motors, "neck_roll", "0 0 -1")}
          <site name="head_mount" pos="0 0 0"/>
        </body>
      </body>
    </body>"""


def _defaults_xml() -> str:
    """The default classes, all nested in :data:`ROOT_CLASS`: geoms (visual only), skin vertex slides, servos."""
    return f"""  <default>
    <default class="{ROOT_CLASS}">
      <geom contype="0" conaffinity="0" group="1"/>
      <default class="skin_vertex">
        <joint type="slide" stiffness="{TISSUE_STIFFNESS:g}"/>
      </default>
{chr(10).join(defaults_xml("      "))}
    </default>
  </default>"""


MATERIALS = """    <texture name="skin" type="2d" file="{texture}"/>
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
    <material name="shirt" rgba="0.20 0.28 0.38 1" specular="0.05"/>"""


def _assets_xml(meshes: list[MeshAsset]) -> str:
    """Texture, materials and the mesh files (``assets/``), meshes named after their file."""
    lines = [MATERIALS.format(texture=TEXTURE_NAME)]
    lines += [f'    <mesh file="{m.file_name}" inertia="shell"/>' for m in meshes]
    return "\n".join(lines)


def _header(parts: ModelParts) -> str:
    n_free = sum(o is None for o in parts.skin.owner)
    n_face, n_neck = len(parts.motors.face_motors), len(parts.motors.neck_motors)
    return f"""<!-- Hobbs: {n_face} face servos + {n_neck} neck servos, flex silicone skin. GENERATED by scripts/build_hobbs.py
     (singingbot/sim/model/) from singingbot/data/configs/hobbs.yaml, singingbot/data/models/hobbs/linkages.yaml and MediaPipe's canonical
     face mesh; do not edit. Skin: {len(parts.mesh.vertices)} vertices ({n_free} free), {len(parts.skin.triangles)} triangles.
     Rigid meshes: assets/*.obj. Camera, lights and floor: scene.xml. -->"""


def build_mjcf(parts: ModelParts | None = None) -> str:
    """The MJCF text of the robot, ``hobbs.xml``, for ``parts`` (default: :func:`~.parts.build_model_parts` of the
    default robot YAML's motor layout, read now). The mesh files it names are :func:`~.mesh_assets.mesh_assets`."""
    parts = parts if parts is not None else build_model_parts()
    head_bodies = [f"      {g}" for g in _head_geoms(parts)] + _horn_bodies(parts)
    linkage_bodies, equality = _linkage_bodies(parts, _carrier_geoms(parts))
    skin_bodies, flex_bodies, flex_local = _skin_bodies(parts)
    actuators, home = _actuators(parts.motors)
    nl = chr(10)
    return f"""{_header(parts)}
<mujoco model="hobbs">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true" meshdir="assets" texturedir="assets"/>
  <option timestep="{TIMESTEP:.9f}" integrator="discrete" solver="Newton" gravity="0 -9.81 0" iterations="100" ls_iterations="10"/>
{_defaults_xml()}
  <asset>
{_assets_xml(mesh_assets(parts))}
  </asset>
  <worldbody>
{_neck_xml(parts.motors)}
    <body name="head" childclass="{ROOT_CLASS}">
{nl.join(head_bodies + linkage_bodies)}
    </body>
{nl.join(skin_bodies)}
  </worldbody>
  <deformable>
{_flex_xml(parts, flex_bodies, flex_local)}
  </deformable>
  <equality>
{nl.join(equality)}
  </equality>
  <actuator>
{nl.join(actuators)}
  </actuator>
  <keyframe>
    <!-- the rest pose of the robot config hobbs.yaml: qpos0 is already that pose (horn joints have ref = rest) -->
    <key name="home" ctrl="{" ".join(home)}"/>
  </keyframe>
</mujoco>
"""
