"""The model's parts (mesh, skin layout, robot config, linkages) and writing the model folder ``singingbot/data/models/hobbs/``."""

import os
from dataclasses import replace
from pathlib import Path

from singingbot.motor_layout import MotorLayout, load_motor_layout
from singingbot.sim.canonical_mesh import CanonicalMesh, load_canonical_mesh
from singingbot.sim.face_regions import build_layout, close_lips
from singingbot.sim.model.linkages import effector_chains
from singingbot.sim.model.mjcf import TEXTURE_NAME, ModelParts, build_mjcf, build_scene
from singingbot.sim.texture import write_skin_texture

MODEL_XML = "hobbs.xml"
SCENE_XML = "scene.xml"
ASSETS = "assets"


def build_parts(
    robot: MotorLayout | None = None, mesh: CanonicalMesh | None = None, linkages: str | Path | None = None
) -> ModelParts:
    """Mesh (lips closed to the rest shape), skin ownership, robot config and linkage chains."""
    robot = robot or load_motor_layout()
    mesh = mesh or load_canonical_mesh()
    mesh = replace(mesh, vertices=close_lips(mesh.vertices))
    layout = build_layout(mesh)
    return ModelParts(mesh, layout, robot, effector_chains(layout, mesh.vertices, robot, linkages))


def robot_statistic(model_xml: Path) -> tuple[tuple[float, float, float], float]:
    """MuJoCo's ``stat.center`` and ``stat.extent`` of the robot model alone (the scene pins them)."""
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(model_xml))
    return (float(m.stat.center[0]), float(m.stat.center[1]), float(m.stat.center[2])), float(m.stat.extent)


def _write_text(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def write_model(model_dir: Path, robot_config: Path | None = None) -> Path:
    """Write ``hobbs.xml``, ``scene.xml`` and ``assets/hobbs_skin.png`` into ``model_dir``; return scene.xml."""
    parts = build_parts(load_motor_layout(robot_config))
    model_dir.mkdir(parents=True, exist_ok=True)
    write_skin_texture(parts.mesh.uv, model_dir / ASSETS / TEXTURE_NAME)
    _write_text(model_dir / MODEL_XML, build_mjcf(parts))
    _write_text(model_dir / SCENE_XML, build_scene(*robot_statistic(model_dir / MODEL_XML)))
    return model_dir / SCENE_XML
