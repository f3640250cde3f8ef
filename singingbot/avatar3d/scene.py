"""The avatar's scene: where the head, the camera and the lights are, and how surfaces shine.

Units are metres (ICT's centimetres x :data:`CM`) in a world whose camera looks down -z with +y up. The
head rotates about the neck pivot :data:`NECK_PIVOT_M` by the track's head pitch/yaw/roll.

These are the values of a MuJoCo scene rendered with MuJoCo's classic renderer (a headlight plus two spot
lights, MuJoCo's default geom material, no shadows); :mod:`singingbot.avatar3d.renderer` draws the same scene
with OpenGL's fixed-function lighting, set up the way MuJoCo sets it, so the faces match MuJoCo's rendering
and MediaPipe reads them the same.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

CM = 0.01
NECK_PIVOT_M = np.array([0.0, -0.07, -0.01])
"""Rotation centre of the head, in the face model's frame (ICT's origin is between the ears)."""
CAMERA_POS_M = np.array([0.0, 0.01, 0.60])
CAMERA_FOVY_DEG = 25.0
Z_NEAR_M = 0.05
Z_FAR_M = 5.0


@dataclass(frozen=True)
class Light:
    """A light: ``spot`` at ``pos`` shining along ``direction`` (cutoff and exponent in OpenGL's sense), or
    directional along ``direction`` (``spot=False``); colours are RGB in [0, 1]."""

    ambient: tuple[float, float, float]
    diffuse: tuple[float, float, float]
    specular: tuple[float, float, float]
    direction: tuple[float, float, float]
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    spot: bool = True
    cutoff_deg: float = 45.0
    exponent: float = 10.0


LIGHTS: tuple[Light, ...] = (
    # MuJoCo's headlight: directional, along the camera's view
    Light((0.25, 0.25, 0.25), (0.35, 0.35, 0.35), (0.05, 0.05, 0.05), (0.0, 0.0, -1.0), spot=False),
    Light((0.0, 0.0, 0.0), (0.55, 0.53, 0.5), (0.1, 0.1, 0.1), (-0.35, -0.35, -0.9), pos=(0.35, 0.35, 0.9)),  # key
    Light((0.0, 0.0, 0.0), (0.3, 0.3, 0.32), (0.0, 0.0, 0.0), (0.4, -0.1, -0.8), pos=(-0.4, 0.1, 0.8)),  # fill
)
SPECULAR = 0.5
"""Specular reflectance of every surface (MuJoCo's default geom material)."""
SHININESS = 64.0
"""OpenGL specular exponent (MuJoCo's default shininess 0.5 x 128)."""
MSAA_SAMPLES = 0
"""Multisampling anti-aliasing samples per pixel by default: none. On Mesa's CPU rasteriser 4x costs ~2x the
frame time (0.62x instead of 1.23x real time at 256 px here), and MediaPipe reads the face the same either way
(17 of 52 channels carried at 0 and at 4; key channels' read-back r within 0.01); ``--msaa 4`` is MuJoCo's
default look."""
RENDER_VERSION = 2
"""Bumped whenever the same inputs would render different frames (caches of avatar videos key on it):
1 = MuJoCo's renderer with per-mesh uploads, 2 = OpenGL vertex buffers (same look, within 0.2 grey levels)."""
