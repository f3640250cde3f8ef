"""The Hobbs MJCF in the Menagerie manner: up to date, well-formed, stable under random and square-wave commands."""

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from singingbot.errors import InvalidTrackError, MissingResourceError  # noqa: E402
from singingbot.motor_layout import default_layout, load_motor_layout  # noqa: E402
from singingbot.paths import models_dir  # noqa: E402
from singingbot.sim import canonical_mesh  # noqa: E402
from singingbot.sim.hobbs import SimHobbs, load_mjmodel, substeps_for  # noqa: E402
from singingbot.sim.model.build import ASSETS, robot_statistic  # noqa: E402
from singingbot.sim.model.mesh_assets import mesh_assets  # noqa: E402
from singingbot.sim.model.mjcf import TEXTURE_NAME, build_mjcf  # noqa: E402
from singingbot.sim.model.parts import build_model_parts  # noqa: E402
from singingbot.sim.model.scene import build_scene  # noqa: E402
from singingbot.sim.texture import paint_skin  # noqa: E402


@pytest.fixture(scope="module")
def parts():
    return build_model_parts()


MODEL_DIR = models_dir() / "hobbs"


def test_committed_xml_matches_generator(parts):
    """The generator re-creates both committed XML files byte for byte."""
    committed = (MODEL_DIR / "hobbs.xml").read_text()
    assert committed == build_mjcf(parts), (
        "singingbot/data/models/hobbs/hobbs.xml is stale: run python scripts/build_hobbs.py"
    )
    scene = (MODEL_DIR / "scene.xml").read_text()
    assert scene == build_scene(*robot_statistic(MODEL_DIR / "hobbs.xml")), (
        "singingbot/data/models/hobbs/scene.xml is stale"
    )


def test_committed_mesh_assets_match_generator(parts):
    """Every rigid mesh file in assets/ is the generator's, byte for byte (MuJoCo's reading of them is checked below)."""
    meshes = mesh_assets(parts)
    assert sorted(p.name for p in (MODEL_DIR / ASSETS).glob("*.obj")) == sorted(m.file_name for m in meshes)
    for mesh in meshes:
        path = MODEL_DIR / ASSETS / mesh.file_name
        assert path.read_text() == mesh.obj_text(), f"{path} is stale: run python scripts/build_hobbs.py"


def test_mesh_files_compile_to_the_vertices_and_faces_written(parts):
    """MuJoCo keeps an OBJ's vertex order and faces (an STL's merged vertices would be reordered): mesh_vert is
    the file's numbers as float32, in file order."""
    m = load_mjmodel()
    for mesh in mesh_assets(parts):
        k = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_MESH, mesh.name)
        adr, n = m.mesh_vertadr[k], m.mesh_vertnum[k]
        fadr, nf = m.mesh_faceadr[k], m.mesh_facenum[k]
        assert n == len(mesh.vertices) and nf == len(mesh.faces), mesh.name
        np.testing.assert_array_equal(m.mesh_face[fadr : fadr + nf], mesh.faces)
        # MuJoCo stores the mesh about its centroid and principal axes: undo that frame to compare
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, m.mesh_quat[k])
        world = m.mesh_vert[adr : adr + n].astype(np.float64) @ rot.reshape(3, 3).T + m.mesh_pos[k]
        np.testing.assert_allclose(world, np.round(mesh.vertices, 5), atol=1e-7)  # float32 of the 5-decimal text


def test_build_mjcf_takes_the_motor_layout_as_a_parameter(parts):
    """The layout is data passed in: a layout with other ranges gives other ctrlranges, the default one the
    committed model; without parts the default robot YAML is read at call time."""
    from dataclasses import replace

    motors = parts.motors
    jaw = motors.motor("jaw_open")
    wider = replace(jaw, range_deg=(jaw.range_deg[0], jaw.range_deg[1] + 10.0))
    other = replace(motors, motors=tuple(wider if m.name == "jaw_open" else m for m in motors.motors))
    xml = build_mjcf(replace(parts, motors=other))
    lo, hi = np.deg2rad(wider.range_deg)
    assert f'<position name="jaw_open" joint="jaw_open_horn" class="servo_jaw" ctrlrange="{lo:.6f} {hi:.6f}"/>' in xml
    assert xml != build_mjcf(parts)
    assert build_mjcf() == (MODEL_DIR / "hobbs.xml").read_text()


def test_committed_texture_matches_generator(parts, tmp_path):
    from PIL import Image

    committed = np.asarray(Image.open(MODEL_DIR / ASSETS / TEXTURE_NAME).convert("RGB"))
    assert np.array_equal(committed, np.asarray(paint_skin(parts.mesh.uv)))


def test_canonical_mesh_shape_and_symmetry():
    mesh = canonical_mesh.load_canonical_mesh()
    assert mesh.vertices.shape == (468, 3) and mesh.triangles.shape == (898, 3)
    # centimetre-scale human face, in metres: about 15.5 cm ear to ear, 17.7 cm forehead to chin
    width = np.ptp(mesh.vertices[:, 0])
    height = np.ptp(mesh.vertices[:, 1])
    assert 0.15 < width < 0.16 and 0.17 < height < 0.18
    assert (
        mesh.vertices[152, 1] < mesh.vertices[13, 1] < mesh.vertices[1, 1] < mesh.vertices[10, 1]
    )  # chin<lip<nose<forehead


# sha256 of the arrays the hand-written wire-format parser returned (float64 vertices/uv, int64 triangles): the
# protobuf library must read the same numbers, bit for bit
CANONICAL_SHA256 = {
    "vertices": "2a58d94f30a7ffdcadd06d4940ba17d4dddf3afd4a7598a3bf80264b6f35b1f2",
    "uv": "e31b2cd8ce78bcd6002f206551daf9e9d9a1c8e450d0cb4f3e5d9034d6322fbb",
    "triangles": "589b531b274837485e803be9f8cf1266ecac6a3e6ef48fac14117ec58f240b88",
}


def _metadata_blob() -> bytes:
    import io
    import zipfile

    with zipfile.ZipFile(io.BytesIO(canonical_mesh.verified_task_bytes())) as bundle:
        return bundle.read(canonical_mesh.TASK_MEMBER)


def test_canonical_mesh_arrays_equal_the_wire_format_parser_s():
    import hashlib

    mesh = canonical_mesh.load_canonical_mesh()
    assert (mesh.vertices.dtype, mesh.uv.dtype, mesh.triangles.dtype) == (np.float64, np.float64, np.int64)
    got = {k: hashlib.sha256(getattr(mesh, k).tobytes()).hexdigest() for k in CANONICAL_SHA256}
    assert got == CANONICAL_SHA256


def test_geometry_metadata_schema_covers_every_field():
    """The message built from MediaPipe's .proto reads the whole file: no unknown fields, and it serializes back to
    the same bytes; 33 Procrustes landmarks, the landmark pipeline as input, 468 x (x, y, z, u, v) floats."""
    from google.protobuf.unknown_fields import UnknownFieldSet

    blob = _metadata_blob()
    message = canonical_mesh._geometry_metadata_class()()
    message.ParseFromString(blob)
    assert message.SerializeToString() == blob
    assert len(UnknownFieldSet(message)) == 0 and len(UnknownFieldSet(message.canonical_mesh)) == 0
    assert len(message.procrustes_landmark_basis) == 33 and message.input_source == 1
    assert len(message.canonical_mesh.vertex_buffer) == 468 * 5 and len(message.canonical_mesh.index_buffer) == 898 * 3


def test_damaged_geometry_metadata_is_a_clear_error():
    blob = _metadata_blob()
    with pytest.raises(MissingResourceError, match=r"binarypb: not a GeometryPipelineMetadata protobuf"):
        canonical_mesh.parse_geometry_metadata(blob[: len(blob) // 2])
    with pytest.raises(MissingResourceError, match=r"binarypb: no canonical_mesh \(protobuf field 1\) found"):
        canonical_mesh.parse_geometry_metadata(b"")


def test_task_checksum_mismatch_is_a_clear_error(tmp_path):
    fake = tmp_path / "face_landmarker.task"
    fake.write_bytes(b"not a task bundle")
    with pytest.raises(MissingResourceError, match=r"face_landmarker.task: sha256 [0-9a-f]{16}\.\.\. differs"):
        canonical_mesh.verified_task_bytes(fake)


def test_openings_cut_for_eyes_and_mouth(parts):
    # 898 canonical triangles; 18 close the mouth and 14 close each eye
    assert len(parts.skin.triangles) == 898 - 18 - 2 * 14


def test_actuators_are_the_motor_names_with_config_ranges():
    m = load_mjmodel()
    robot = load_motor_layout()
    assert (
        tuple(mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, i) for i in range(m.nu))
        == default_layout().motor_names
    )
    for i, motor in enumerate(robot.motors):
        assert np.allclose(m.actuator_ctrlrange[i], np.deg2rad(motor.range_deg), atol=1e-6), motor.name
        assert m.actuator_forcerange[i, 1] > 0 and m.actuator_gainprm[i, 0] > 0
    neck = [
        mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, m.actuator_trnid[default_layout().motor_index[n], 0])
        for n in default_layout().neck_motors
    ]
    assert neck == list(default_layout().neck_motors)
    assert m.nflex == 1 and m.flex_dim[0] == 2 and m.flex_vertnum[0] == 468


def test_every_face_motor_moves_skin_through_a_linkage():
    m = load_mjmodel()
    eq_horns = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, m.eq_obj2id[k]) for k in range(m.neq)}
    for name in default_layout().motor_names:
        if name not in default_layout().neck_motors:
            assert f"{name}_horn" in eq_horns, f"{name} drives no linkage"


def test_substeps_divide_the_frame():
    assert substeps_for(30.0) == (4, pytest.approx(1 / 120))
    n, dt = substeps_for(25.0)
    assert n == 5 and n * dt == pytest.approx(1 / 25)


def _kinetic_energy(m, d):
    mv = np.zeros(m.nv)
    mujoco.mj_mulM(m, d, mv, d.qvel)
    return 0.5 * float(d.qvel @ mv)


def _run(sim, commands, hold_seconds=1.0):
    """Play ``commands`` then hold the last one; return (kinetic energy per frame, energy at the end of the hold)."""
    energy = []
    for cmd in commands:
        sim.send_action(cmd)
        assert np.isfinite(sim.data.qpos).all() and np.isfinite(sim.data.qvel).all()
        energy.append(_kinetic_energy(sim.model, sim.data))
    sim.settle(commands[-1], seconds=hold_seconds)
    return np.array(energy), _kinetic_energy(sim.model, sim.data)


# A 3.5 kg head swung at the neck servos' 240 deg/s plus the face mechanism holds a few joules at most;
# a numerical blow-up grows without bound and does not die out when the commands stop.
ENERGY_BOUND_J = 20.0
SETTLED_J = 1e-3


def test_random_commands_with_noise_are_stable():
    rng = np.random.default_rng(7)
    with SimHobbs(render=False, fps=30.0) as sim:
        targets = rng.random((4, 32))  # a new random pose every 0.5 s ...
        cmds = np.repeat(targets, 15, axis=0)
        cmds = np.clip(cmds + rng.normal(0, 0.05, cmds.shape), 0, 1)  # ... with noise on every motor, every frame
        energy, settled = _run(sim, cmds)
        assert sim.warnings() == {}
    assert energy.max() < ENERGY_BOUND_J, f"kinetic energy blew up: {energy.max():.3g} J"
    assert settled < SETTLED_J, f"still moving after a 1 s hold: {settled:.3g} J"


def test_jaw_square_wave_8hz_is_stable():
    robot = load_motor_layout()
    fps = 120.0  # a true 8 Hz square wave needs frames shorter than its half period
    t = np.arange(int(2.0 * fps)) / fps
    cmds = np.repeat(robot.rest[None], len(t), axis=0)
    cmds[:, default_layout().motor_index["jaw_open"]] = np.where(np.sin(2 * np.pi * 8 * t) >= 0, 1.0, 0.0)
    with SimHobbs(render=False, fps=fps) as sim:
        energy, settled = _run(sim, cmds)
        assert sim.warnings() == {}
        pos = []
        for cmd in cmds[:60]:
            sim.send_action(cmd)
            pos.append(sim.motor_positions()[default_layout().motor_index["jaw_open"]])
    assert energy.max() < ENERGY_BOUND_J and settled < SETTLED_J
    # the jaw servo (400 deg/s over 90 deg, torque-limited) cannot follow 8 Hz fully, but it must swing
    # at 8 Hz: a visible amplitude and the spectral peak at the drive frequency
    pos = np.asarray(pos) - np.mean(pos)
    jaw = robot.motor("jaw_open")
    slew_swing = jaw.max_speed_deg_s / 16.0 / jaw.span_deg  # the most the set-point can travel in a half period
    assert 0.05 < np.ptp(pos) < 1.5 * slew_swing
    freqs = np.fft.rfftfreq(len(pos), 1 / fps)
    assert freqs[np.argmax(np.abs(np.fft.rfft(pos))[1:]) + 1] == pytest.approx(8.0, abs=2.0)


def test_servo_reaches_a_held_command_and_respects_its_speed():
    robot = load_motor_layout()
    j = default_layout().motor_index["mouth_corner_pull_l"]
    with SimHobbs(render=False) as sim:
        cmd = robot.rest.copy()
        cmd[j] = 1.0
        sim.send_action(cmd)
        first = sim.motor_positions()[j]
        sim.settle(cmd, seconds=0.5)
        final = sim.motor_positions()[j]
    m = robot.motor("mouth_corner_pull_l")
    max_first = m.max_speed_deg_s / m.span_deg / 30.0  # normalized travel in one frame at rated speed
    assert first <= max_first + 1e-6
    assert final == pytest.approx(1.0, abs=0.05)


def test_send_action_rejects_bad_commands():
    with SimHobbs(render=False) as sim:
        with pytest.raises(InvalidTrackError, match=r"motor command: expected shape \(32,\), got \(31,\)"):
            sim.send_action(np.zeros(31))
        bad = sim.robot.rest.copy()
        bad[default_layout().motor_index["jaw_open"]] = 1.5
        with pytest.raises(InvalidTrackError, match="motor command: jaw_open is outside \\[0, 1\\]"):
            sim.send_action(bad)
        bad[default_layout().motor_index["jaw_open"]] = np.nan
        with pytest.raises(InvalidTrackError, match="motor command: contains NaN or infinite values"):
            sim.send_action(bad)


def test_missing_model_file_is_a_clear_error(tmp_path):
    with pytest.raises(
        MissingResourceError, match="Hobbs model not found; regenerate it with python scripts/build_hobbs.py"
    ):
        load_mjmodel(tmp_path / "nope.xml")


@pytest.mark.parametrize(
    ("motor", "body", "axis", "component", "sign"),
    [
        ("eye_yaw", "eye_l", 2, 0, +1),  # 1 = eyes turn to the subject's left (+x)
        ("eye_pitch", "eye_r", 2, 1, +1),  # 1 = eyes look up (+y)
        ("neck_yaw", "head_mount", 2, 0, +1),  # 1 = face turns to the subject's left
        ("neck_pitch", "head_mount", 2, 1, -1),  # 1 = nod down
        ("neck_roll", "head_mount", 1, 0, +1),  # 1 = top of the head tilts to the subject's left
    ],
)
def test_bidirectional_motor_directions(motor, body, axis, component, sign):
    """Command 1 moves the named body's local axis (column of its rotation) the way hobbs.yaml says."""
    robot = load_motor_layout()
    with SimHobbs(render=False) as sim:
        cmd = robot.rest.copy()
        cmd[default_layout().motor_index[motor]] = 1.0
        sim.settle(cmd, seconds=0.6)
        bid = mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_BODY, body)
        direction = sim.data.xmat[bid].reshape(3, 3)[:, axis]
    assert sign * direction[component] > 0.2


def test_render_backend_error_lists_every_attempt(monkeypatch):
    from singingbot import gl_context as render
    from singingbot.errors import RenderBackendError

    monkeypatch.setattr(render, "_chosen", None)
    monkeypatch.delenv("MUJOCO_GL", raising=False)
    monkeypatch.setattr(render.sys, "modules", {k: v for k, v in render.sys.modules.items() if k != "OpenGL"})
    monkeypatch.setattr(render, "_probe", lambda backend: f"cannot open {backend} display")
    with pytest.raises(
        RenderBackendError,
        match=r"no off-screen OpenGL backend works \(egl: cannot open egl display; osmesa: cannot open osmesa display\)",
    ):
        render.select_backend()


def test_simulation_is_deterministic():
    rng = np.random.default_rng(3)
    cmds = np.clip(load_motor_layout().rest + rng.normal(0, 0.2, (20, 32)), 0, 1)
    runs = []
    for _ in range(2):
        with SimHobbs(render=False, seed=5) as sim:
            for cmd in cmds:
                sim.send_action(cmd)
            runs.append((sim.data.qpos.copy(), sim.motor_positions()))
    assert np.array_equal(runs[0][0], runs[1][0]) and np.array_equal(runs[0][1], runs[1][1])


def test_sensor_noise_is_seeded():
    def read(seed):
        with SimHobbs(render=False, seed=seed, sensor_noise=0.01) as sim:
            return sim.motor_positions()

    assert np.array_equal(read(1), read(1)) and not np.array_equal(read(1), read(2))


def test_close_lips_narrows_the_mouth_gap_and_moves_nothing_else():
    from singingbot.sim.face_regions import LIP_CLOSE, LIP_PAIRS, close_lips

    v = canonical_mesh.load_canonical_mesh().vertices
    closed = close_lips(v)
    moved = np.flatnonzero(np.abs(closed - v).max(axis=1) > 0)
    assert set(moved.tolist()) == {i for pair in LIP_PAIRS for i in pair}
    for (a, b), share in LIP_PAIRS.items():  # each pair's gap shrinks by 2 x fraction x share, along the gap
        assert np.allclose(closed[a] - closed[b], (v[a] - v[b]) * (1 - 2 * LIP_CLOSE * share))
    # the centre gap (5.5 mm in the canonical mesh) is under 3 mm when closed, and the lips still do not touch
    assert 0.001 < np.linalg.norm(closed[13] - closed[14]) < 0.003
