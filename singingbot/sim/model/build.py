"""Writing the model folder ``singingbot/data/models/hobbs/``: ``hobbs.xml``, ``scene.xml`` and ``assets/``."""

import os
from pathlib import Path

from singingbot.motor_layout import load_motor_layout
from singingbot.sim.model.mesh_assets import mesh_assets
from singingbot.sim.model.mjcf import TEXTURE_NAME, build_mjcf
from singingbot.sim.model.parts import build_model_parts
from singingbot.sim.model.scene import build_scene
from singingbot.sim.texture import write_skin_texture

MODEL_XML = "hobbs.xml"
SCENE_XML = "scene.xml"
ASSETS = "assets"


def robot_statistic(model_xml: Path) -> tuple[tuple[float, float, float], float]:
    """MuJoCo's ``stat.center`` (m) and ``stat.extent`` (m) of the robot model alone (the scene pins them)."""
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(model_xml))
    return (float(m.stat.center[0]), float(m.stat.center[1]), float(m.stat.center[2])), float(m.stat.extent)


def _write_text(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def write_model(model_dir: Path, *, layout_file: Path | None = None) -> Path:
    """Write ``hobbs.xml``, ``scene.xml``, ``assets/hobbs_skin.png`` and ``assets/*.obj`` into ``model_dir`` for
    the motor layout of ``layout_file`` (default: the default robot YAML); return the path of scene.xml."""
    parts = build_model_parts(load_motor_layout(layout_file))
    (model_dir / ASSETS).mkdir(parents=True, exist_ok=True)
    write_skin_texture(parts.mesh.uv, model_dir / ASSETS / TEXTURE_NAME)
    for mesh in mesh_assets(parts):
        _write_text(model_dir / ASSETS / mesh.file_name, mesh.obj_text())
    _write_text(model_dir / MODEL_XML, build_mjcf(parts))
    _write_text(model_dir / SCENE_XML, build_scene(*robot_statistic(model_dir / MODEL_XML)))
    return model_dir / SCENE_XML
