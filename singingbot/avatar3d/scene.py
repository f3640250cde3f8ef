"""The avatar's MuJoCo scene: one mesh geom per mesh chunk (render part x channel groups) on a mocap "head" body, a camera and two lights.

Compiled once per renderer. Units are metres (ICT's centimetres x 0.01) with the head body at the neck
pivot :data:`NECK_PIVOT_M`, so the track's head pitch/yaw/roll rotate the head about the neck.
No shadows (``shadowsize = 0``): llvmpipe is ~5x slower with the default shadow map.
"""

from __future__ import annotations

import mujoco
import numpy as np

from singingbot.avatar3d.blend import FaceBlender

CM = 0.01
NECK_PIVOT_M = np.array([0.0, -0.07, -0.01])
"""Rotation centre of the head, in the face model's frame (ICT's origin is between the ears)."""
CAMERA_POS_M = np.array([0.0, 0.01, 0.60])
CAMERA_FOVY_DEG = 25.0


def build_scene(blender: FaceBlender, size: int) -> mujoco.MjModel:
    """Compile the scene: one mesh geom per chunk of ``blender`` at its neutral pose."""
    spec = mujoco.MjSpec()
    spec.modelname = "ict_avatar"
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    vis = spec.visual
    vis.global_.offwidth = max(int(size), 640)
    vis.global_.offheight = max(int(size), 640)
    vis.quality.shadowsize = 0
    vis.headlight.ambient = [0.25, 0.25, 0.25]
    vis.headlight.diffuse = [0.35, 0.35, 0.35]
    vis.headlight.specular = [0.05, 0.05, 0.05]
    vis.map.znear = 0.05
    world = spec.worldbody
    world.add_light(name="key", pos=[0.35, 0.35, 0.9], dir=[-0.35, -0.35, -0.9], diffuse=[0.55, 0.53, 0.5],
                    specular=[0.1, 0.1, 0.1], castshadow=False)  # fmt: skip
    world.add_light(name="fill", pos=[-0.4, 0.1, 0.8], dir=[0.4, -0.1, -0.8], diffuse=[0.3, 0.3, 0.32],
                    specular=[0.0, 0.0, 0.0], castshadow=False)  # fmt: skip
    world.add_camera(name="front", pos=CAMERA_POS_M.tolist(), fovy=CAMERA_FOVY_DEG)
    head = world.add_body(name="head", pos=NECK_PIVOT_M.tolist(), mocap=True)
    verts = blender.base * CM - NECK_PIVOT_M.astype(np.float32)
    for i, chunk in enumerate(blender.chunks):
        mesh = spec.add_mesh(name=chunk.name)
        mesh.uservert = verts[chunk.vertices].reshape(-1).tolist()
        mesh.usernormal = blender.neutral_normals(i).reshape(-1).tolist()
        mesh.userface = chunk.faces.reshape(-1).tolist()
        mesh.userfacenormal = chunk.faces.reshape(-1).tolist()
        mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL
        head.add_geom(
            name=chunk.name,
            type=mujoco.mjtGeom.mjGEOM_MESH,
            meshname=chunk.name,
            rgba=list(chunk.colour),
            contype=0,
            conaffinity=0,
        )
    head.mass = 1.0
    head.inertia = [0.01, 0.01, 0.01]
    return spec.compile()
