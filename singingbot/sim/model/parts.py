"""What the model is made from: the canonical mesh (lips closed), the skin layout, the motor layout, the linkages."""

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from singingbot.motor_layout import MotorLayout, load_motor_layout
from singingbot.sim.canonical_mesh import CanonicalMesh, load_canonical_mesh
from singingbot.sim.face_regions import FaceLayout, build_layout, close_lips
from singingbot.sim.model.linkages import Chain, effector_chains


@dataclass
class ModelParts:
    """Everything the XML and the mesh assets are made from.

    Attributes
    ----------
    mesh : the canonical face mesh, metres, lips closed to the rest shape
    skin : which body owns each skin vertex, and the skin's triangles
    motors : the motor layout (names, order, ranges, rest commands, servo classes)
    chains : the linkages, in table order
    """

    mesh: CanonicalMesh
    skin: FaceLayout
    motors: MotorLayout
    chains: list[Chain]

    def body_pos(self, name: str) -> np.ndarray:
        """World position (m) of the static ``head`` (the origin) or of a chain's end body."""
        if name == "head":
            return np.zeros(3)
        return next(c.pos for c in self.chains if c.name == name)


def build_model_parts(
    motors: MotorLayout | None = None, *, mesh: CanonicalMesh | None = None, linkages: str | Path | None = None
) -> ModelParts:
    """The parts for ``motors`` (default: the default robot YAML's layout, read now), ``mesh`` (default: MediaPipe's
    canonical mesh) and the linkage table ``linkages`` (default: the model folder's ``linkages.yaml``)."""
    motors = motors if motors is not None else load_motor_layout()
    mesh = mesh if mesh is not None else load_canonical_mesh()
    mesh = replace(mesh, vertices=close_lips(mesh.vertices))
    skin = build_layout(mesh)
    return ModelParts(mesh, skin, motors, effector_chains(skin, mesh.vertices, motors, table=linkages))
