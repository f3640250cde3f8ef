"""The MJCF text: ``hobbs.xml`` (the robot: bodies, joints, skin, linkages, servos) and ``scene.xml``
(camera, lights, floor; it includes ``hobbs.xml``), as MuJoCo Menagerie lays out a model folder."""

from dataclasses import dataclass

import numpy as np

from singingbot.motor_layout import MotorLayout
from singingbot.sim.canonical_mesh import CanonicalMesh
from singingbot.sim.face_regions import EYE_UPPER, FACE_OVAL, FaceLayout
from singingbot.sim.model.linkages import Chain, _deg
from singingbot.sim.model.meshes import HEAD_CENTER, HEAD_RADII, head_shell, sphere_patch, teeth_arch
from singingbot.sim.model.servos import default_class, defaults_xml, servo_class_name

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


@dataclass
class ModelParts:
    """Everything the XML is made from."""

    mesh: CanonicalMesh
    layout: FaceLayout
    robot: MotorLayout
    chains: list[Chain]


def _fmt(a: np.ndarray, digits: int = 5) -> str:
    return " ".join(
        f"{x:.{digits}f}".rstrip("0").rstrip(".") if "." in f"{x:.{digits}f}" else f"{x}" for x in np.ravel(a)
    )


def _v(a: np.ndarray | tuple) -> str:
    return _fmt(np.asarray(a, dtype=float), 5)


def _horn_name(motor: str) -> str:
    return f"{motor}_horn"


def _chain_body_xml(
    chain: Chain, robot: MotorLayout, geoms: list[str], indent: str, pos: np.ndarray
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
    for name in robot.motor_names:
        if name in robot.neck_motors:
            continue
        m = robot.motor(name)
        lo, hi = np.deg2rad(m.range_deg)
        rest = lo + m.rest * (hi - lo)
        cls = default_class(servo_class_name(m))
        p = first_pos[name] + np.array([0, 0, -0.03])
        head_lines += [
            f'      <body name="{_horn_name(name)}" pos="{_v(p)}">',
            '        <inertial pos="0 0 0" mass="0.003" diaginertia="1e-7 1e-7 1e-7"/>',
            f'        <joint name="{_horn_name(name)}" class="{cls}" type="hinge" axis="1 0 0" range="{lo:.6f} {hi:.6f}" ref="{rest:.6f}"/>',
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
    actuators, home = [], []
    for name in robot.motor_names:
        m = robot.motor(name)
        lo, hi = np.deg2rad(m.range_deg)
        joint = name if name in robot.neck_motors else _horn_name(name)
        actuators.append(
            f'    <position name="{name}" joint="{joint}" class="{default_class(servo_class_name(m))}" ctrlrange="{lo:.6f} {hi:.6f}"/>'
        )
        home.append(f"{lo + m.rest * (hi - lo):.6f}")
    neck = {n: robot.motor(n) for n in robot.neck_motors}

    def neck_joint(name: str, axis: str) -> str:
        lo, hi = np.deg2rad(neck[name].range_deg)
        cls = default_class(servo_class_name(neck[name]))
        return f'<joint name="{name}" class="{cls}" type="hinge" axis="{axis}" range="{lo:.6f} {hi:.6f}"/>'

    n_free = sum(o is None for o in layout.owner)
    return f"""<!-- Hobbs: 29 face servos + 3 neck servos, flex silicone skin. GENERATED by scripts/build_hobbs.py
     (singingbot/sim/model/) from singingbot/data/configs/hobbs.yaml, singingbot/data/models/hobbs/linkages.yaml and MediaPipe's canonical
     face mesh; do not edit. Skin: {len(v)} vertices ({n_free} free), {len(layout.triangles)} triangles.
     Camera, lights and floor: scene.xml. -->
<mujoco model="hobbs">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true" texturedir="assets"/>
  <option timestep="{TIMESTEP:.9f}" integrator="discrete" solver="Newton" gravity="0 -9.81 0" iterations="100" ls_iterations="10"/>
  <default>
    <geom contype="0" conaffinity="0" group="1"/>
    <default class="skin_vertex">
      <joint type="slide" stiffness="{TISSUE_STIFFNESS:g}"/>
    </default>
{chr(10).join(defaults_xml())}
  </default>
  <asset>
    <texture name="skin" type="2d" file="{TEXTURE_NAME}"/>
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
  <keyframe>
    <!-- the rest pose of the robot config hobbs.yaml: qpos0 is already that pose (horn joints have ref = rest) -->
    <key name="home" ctrl="{" ".join(home)}"/>
  </keyframe>
</mujoco>
"""


def build_scene(center: tuple[float, float, float], extent: float) -> str:
    """Return ``scene.xml``: the camera the renderer and MediaPipe look through, the lights, the backdrop and a
    floor (in geom group 3, hidden by default: the camera would see it behind the shoulders), around
    ``hobbs.xml``.

    ``center`` and ``extent`` are ``hobbs.xml``'s own statistic (as MuJoCo computes it for the robot alone);
    they are written out so that the floor does not change them: znear and zfar are relative to the extent.
    """
    c = " ".join(repr(float(x)) for x in center)
    return f"""<!-- Hobbs scene: camera, lights, backdrop, floor. GENERATED by scripts/build_hobbs.py; do not edit. -->
<mujoco model="hobbs scene">
  <include file="hobbs.xml"/>
  <statistic center="{c}" extent="{float(extent)!r}"/>
  <visual>
    <global offwidth="1024" offheight="1024" fovy="30"/>
    <quality shadowsize="1024" offsamples="0"/>
    <headlight ambient="0.42 0.42 0.42" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <map znear="0.05" zfar="20"/>
  </visual>
  <asset>
    <texture name="backdrop" type="skybox" builtin="flat" rgb1="0.36 0.42 0.50" rgb2="0.36 0.42 0.50" width="16" height="16"/>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.30 0.32 0.35" rgb2="0.25 0.27 0.30" width="64" height="64"/>
    <material name="floor" texture="floor" texrepeat="8 8" reflectance="0"/>
  </asset>
  <worldbody>
    <light name="key" directional="true" pos="0.3 0.4 1" dir="-0.3 -0.35 -1" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1" castshadow="false"/>
    <light name="fill" directional="true" pos="-0.5 0 0.6" dir="0.6 0 -0.8" diffuse="0.15 0.15 0.15" specular="0 0 0" castshadow="false"/>
    <camera name="front" pos="0 0.01 0.52" xyaxes="1 0 0 0 1 0" fovy="30"/>
    <geom name="floor" type="plane" size="2 2 0.05" pos="0 -0.27 0" euler="-1.5707963 0 0" material="floor" group="3"/>
  </worldbody>
</mujoco>
"""
