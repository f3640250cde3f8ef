"""The flat fill of a one-colour skybox: the same bytes as MuJoCo's skybox, and MuJoCo's skybox wherever it is not.

The fill is a speed-up (docs/performance.md), so every frame here is compared byte for byte with the frame
MuJoCo's textured skybox gives for the same scene.
"""

import os

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
os.environ.setdefault("MUJOCO_GL", "egl")

from singingbot.sim.render import OffscreenRenderer, uniform_skybox_rgb  # noqa: E402

SKY = "0.36 0.42 0.50"


def both_frames(renderer: OffscreenRenderer, data) -> tuple[np.ndarray, np.ndarray]:
    """(frame with the flat fill, frame with MuJoCo's skybox) of the same state."""
    renderer.fill_plain_sky = True
    filled = renderer.render(data)
    renderer.fill_plain_sky = False
    textured = renderer.render(data)
    renderer.fill_plain_sky = True
    return filled, textured


def small_model(*, sky: str = f'builtin="flat" rgb1="{SKY}" rgb2="{SKY}"', body: str = "", plane: str = ""):
    xml = f"""
    <mujoco>
      <visual><global offwidth="128" offheight="128"/></visual>
      <asset><texture name="sky" type="skybox" {sky} width="16" height="16"/></asset>
      <worldbody>
        <light pos="0 0 1" dir="0 0 -1"/>
        <camera name="front" pos="0 -0.6 0.1" xyaxes="1 0 0 0 0 1"/>
        <body name="head"><geom type="sphere" size="0.1" rgba="0.8 0.5 0.4 1"/>{body}</body>
        {plane}
      </worldbody>
    </mujoco>"""
    return mujoco.MjModel.from_xml_string(xml)


def test_the_bundled_backdrop_is_one_colour():
    from singingbot.sim.hobbs import load_mjmodel

    assert uniform_skybox_rgb(load_mjmodel()) == (91, 107, 127)  # 0.36 0.42 0.50 as stored by MuJoCo


def test_no_fill_for_a_gradient_sky_an_infinite_plane_or_no_sky():
    assert uniform_skybox_rgb(small_model()) == (91, 107, 127)
    assert uniform_skybox_rgb(small_model(sky='builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0"')) is None
    assert uniform_skybox_rgb(small_model(plane='<geom type="plane" size="0 0 1" pos="0 0 -0.2"/>')) is None
    no_sky = mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='0.1'/></worldbody></mujoco>")
    assert uniform_skybox_rgb(no_sky) is None


def test_the_fill_paints_the_same_bytes_as_the_skybox_on_a_small_scene():
    model = small_model()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    renderer = OffscreenRenderer(model, 128)
    try:
        filled, textured = both_frames(renderer, data)
    finally:
        renderer.close()
    background = (textured == (91, 107, 127)).all(axis=2)
    assert 0.3 < background.mean() < 0.95  # both the sphere and the sky are in the picture
    np.testing.assert_array_equal(filled, textured)


def test_a_transparent_geom_in_front_of_the_sky_gets_the_skybox():
    # MuJoCo blends transparent geoms over the skybox, so a fill painted after them would differ.
    model = small_model(body='<geom type="box" size="0.25 0.01 0.05" pos="0 -0.2 0" rgba="0.2 0.9 0.2 0.4"/>')
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    renderer = OffscreenRenderer(model, 128)
    try:
        renderer.update_scene(data)
        assert not renderer._fill_sky
        filled, textured = both_frames(renderer, data)
    finally:
        renderer.close()
    np.testing.assert_array_equal(filled, textured)


@pytest.mark.parametrize("size", [128, 256, 512])
def test_hobbs_frames_are_byte_identical_with_the_fill(size):
    """The reference poses, the neck at the ends of its range and the flex golden's random poses."""
    from singingbot.sim.hobbs import SimHobbs
    from singingbot.sim.poses import POSES, pose_command
    from singingbot.sim.reference_runs import seeded_commands

    with SimHobbs(size=size) as sim:
        robot = sim.robot
        commands = {name: pose_command(name, robot=robot) for name in POSES}
        for motor in ("neck_yaw", "neck_pitch", "neck_roll"):
            for end in (0.0, 1.0):
                cmd = robot.rest.copy()
                cmd[robot.motor_index[motor]] = end
                commands[f"{motor}={end:g}"] = cmd
        for i, cmd in enumerate(seeded_commands()[::20]):
            commands[f"seeded {i}"] = cmd
        assert sim.renderer._sky_rgb == (91, 107, 127)
        for name, cmd in commands.items():
            sim.settle(cmd, seconds=0.5)
            sim.renderer.update_scene(sim.data)
            assert sim.renderer._fill_sky, name
            filled, textured = both_frames(sim.renderer, sim.data)
            assert (textured == (91, 107, 127)).all(axis=2).mean() > 0.2, name
            assert np.array_equal(filled, textured), f"{name}: {(filled != textured).any(axis=2).sum()} pixels differ"
