"""The model folder keeps MuJoCo Menagerie's layout (after Menagerie's test/model_dir_test.py).

Every folder under the bundled ``models/`` holding a ``scene.xml`` is a model: it has exactly the robot XML, the scene,
``assets/``, a LICENSE, a README and a CHANGELOG (plus its generator's data); the scene includes the robot; both
compile on their own; every asset file is used and every used file exists; meshes are asset files, not inline
vertex lists; every default class is nested in one top class named after the model, which the robot's root bodies
use as their ``childclass``; the robot has a ``home`` keyframe and its actuators take their servo parameters from
``<default>`` classes; every scene steps under noisy controls without a MuJoCo warning (after Menagerie's
test/model_test.py).
"""

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
import pytest

from singingbot.motor_layout import load_motor_layout
from singingbot.paths import models_dir
from singingbot.sim.model.servos import SERVOS, default_class

MODEL_DIRS = sorted(p.parent for p in models_dir().glob("*/scene.xml"))
ALLOWED = {"scene.xml", "assets", "LICENSE", "README.md", "CHANGELOG.md", "linkages.yaml"}


def test_there_is_a_model_folder():
    assert [d.name for d in MODEL_DIRS] == ["hobbs"]


@pytest.fixture(params=MODEL_DIRS, ids=lambda p: p.name)
def model_dir(request) -> Path:
    return request.param


def _robot_xml(model_dir: Path) -> Path:
    return model_dir / f"{model_dir.name}.xml"


def test_folder_holds_exactly_the_menagerie_files(model_dir):
    names = {p.name for p in model_dir.iterdir()}
    assert names == ALLOWED | {_robot_xml(model_dir).name}, names
    assert (model_dir / "assets").is_dir() and any((model_dir / "assets").iterdir())
    assert (model_dir / "LICENSE").read_text(encoding="utf-8").split()[:3] == ["Apache", "License", "Version"]
    for doc in ("README.md", "CHANGELOG.md"):
        text = (model_dir / doc).read_text(encoding="utf-8")
        assert text.startswith("# "), f"{doc} has no title"
    changelog = (model_dir / "CHANGELOG.md").read_text(encoding="utf-8")
    assert re.search(r"^## \[?\d", changelog, re.M), "CHANGELOG.md has no version entries"


def test_scene_includes_the_robot_and_holds_camera_lights_floor(model_dir):
    scene = ET.parse(model_dir / "scene.xml").getroot()
    assert [i.get("file") for i in scene.iter("include")] == [_robot_xml(model_dir).name]
    assert scene.find("worldbody/camera") is not None and scene.findall("worldbody/light")
    assert any(g.get("type") == "plane" for g in scene.iter("geom"))
    robot = ET.parse(_robot_xml(model_dir)).getroot()
    assert not list(robot.iter("camera")) and not list(robot.iter("light")), "camera/lights belong in scene.xml"


@pytest.mark.parametrize("which", ["robot", "scene"])
def test_each_file_compiles_on_its_own(model_dir, which):
    path = _robot_xml(model_dir) if which == "robot" else model_dir / "scene.xml"
    m = mujoco.MjModel.from_xml_path(str(path))
    assert m.nu == 32


def test_assets_are_used_and_present(model_dir):
    robot = ET.parse(_robot_xml(model_dir)).getroot()
    compiler = robot.find("compiler")
    folder = {"texture": compiler.get("texturedir", ""), "mesh": compiler.get("meshdir", "")}
    used = {(model_dir / folder[el.tag] / el.get("file")).resolve() for el in robot.iter() if el.get("file")}
    present = {p.resolve() for p in (model_dir / "assets").rglob("*") if p.is_file()}
    assert used == present, f"unused: {present - used}; missing: {used - present}"


def test_meshes_are_asset_files(model_dir):
    robot = ET.parse(_robot_xml(model_dir)).getroot()
    meshes = list(robot.iter("mesh"))
    assert meshes and all(m.get("file") and m.get("vertex") is None for m in meshes)


def test_defaults_are_nested_in_one_top_class(model_dir):
    robot = ET.parse(_robot_xml(model_dir)).getroot()
    top = robot.findall("default/default")
    assert [d.get("class") for d in top] == [model_dir.name], "one top class named after the model"
    assert not [c for c in robot.find("default") if c.tag != "default"], "no defaults outside the top class"
    for body in robot.find("worldbody").findall("body"):
        joints = [j for j in body.iter("joint") if j.get("class") is None]
        if list(body.iter("geom")) or joints:  # a root body with geoms or class-less joints takes the top class
            assert body.get("childclass") == model_dir.name, body.get("name")


def test_home_keyframe_is_the_rest_pose(model_dir):
    m = mujoco.MjModel.from_xml_path(str(model_dir / "scene.xml"))
    key = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, "home")
    assert key >= 0
    robot = load_motor_layout()
    rest = np.array([np.deg2rad(mo.to_degrees(mo.rest)) for mo in robot.motors])
    ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, mo.name) for mo in robot.motors]
    np.testing.assert_allclose(m.key_ctrl[key][ids], rest, atol=1e-6)
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, key)
    qadr = [m.jnt_qposadr[m.actuator_trnid[i, 0]] for i in ids]
    np.testing.assert_allclose(d.qpos[qadr], rest, atol=1e-6)  # every horn sits at its rest angle


def test_actuators_take_servo_parameters_from_default_classes(model_dir):
    robot = ET.parse(_robot_xml(model_dir)).getroot()
    classes = {d.get("class") for d in robot.iter("default")}
    assert {default_class(n) for n in SERVOS} <= classes
    for act in robot.find("actuator"):
        assert act.get("class") in classes, act.get("name")
        assert not {"kp", "forcerange", "dampratio"} & set(act.attrib), f"{act.get('name')} repeats servo parameters"
    for joint in robot.iter("joint"):
        if joint.get("name", "").endswith("_horn"):
            assert joint.get("class") in classes and "armature" not in joint.attrib, joint.get("name")


def test_every_scene_steps_with_noisy_controls_without_warnings(model_dir):
    """Menagerie's model test: reset to every keyframe, 100 steps of controls drawn inside ctrlrange plus noise
    (clipped by MuJoCo), no MuJoCo warning of any kind (instability, singular inertia, bad contacts, ...)."""
    for xml in sorted(model_dir.glob("*.xml")):
        m = mujoco.MjModel.from_xml_path(str(xml))
        d = mujoco.MjData(m)
        rng = np.random.default_rng(0)
        lo, hi = m.actuator_ctrlrange.T
        for key in range(max(m.nkey, 1)):
            if m.nkey:
                mujoco.mj_resetDataKeyframe(m, d, key)
            for _ in range(100):
                d.ctrl[:] = rng.uniform(lo, hi) + rng.normal(0.0, 0.05 * (hi - lo))
                mujoco.mj_step(m, d)
            counts = {mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(d.warning) if w.number}
            assert counts == {}, f"{xml.name}: MuJoCo warnings {counts}"
            assert np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all(), xml.name
