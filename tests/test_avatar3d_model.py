"""ICT avatar: name mapping, identities, the OBJ folder reader and face-model errors (no ICT data needed)."""

import numpy as np
import pytest

from singingbot.avatar3d.face_model import FaceModelError, load_face_model, locate_face_model
from singingbot.avatar3d.identity import MAX_IDENTITY, IdentityError, identity_coefficients
from singingbot.avatar3d.names import ICT_EXPRESSION_NAMES, UNSUPPORTED, arkit_to_ict_matrix, ict_names_for
from singingbot.errors import MissingResourceError
from singingbot.vocabulary import ARKIT_INDEX, ARKIT_NAMES


def test_ict_names_are_the_53_shapes():
    assert len(ICT_EXPRESSION_NAMES) == 53 and len(set(ICT_EXPRESSION_NAMES)) == 53
    assert ict_names_for("eyeBlinkLeft") == ("eyeBlink_L",)
    assert ict_names_for("mouthSmileRight") == ("mouthSmile_R",)
    assert ict_names_for("jawLeft") == ("jawLeft",) and ict_names_for("mouthRight") == ("mouthRight",)
    assert ict_names_for("browInnerUp") == ("browInnerUp_L", "browInnerUp_R")
    assert ict_names_for("cheekPuff") == ("cheekPuff_L", "cheekPuff_R")
    assert ict_names_for("tongueOut") == () and "tongueOut" in UNSUPPORTED


def test_mapping_matrix_covers_every_ict_shape_once():
    m = arkit_to_ict_matrix(ICT_EXPRESSION_NAMES)
    assert m.shape == (52, 53)
    assert (m.sum(axis=0) == 1).all()  # each ICT shape driven by exactly one ARKit channel
    per_arkit = m.sum(axis=1)
    assert per_arkit[ARKIT_INDEX["browInnerUp"]] == 2 and per_arkit[ARKIT_INDEX["cheekPuff"]] == 2
    assert per_arkit[ARKIT_INDEX["tongueOut"]] == 0
    assert sum(per_arkit == 1) == len(ARKIT_NAMES) - 3


def test_identity_is_seeded_and_bounded():
    assert not identity_coefficients(0, 10).any()
    a, b = identity_coefficients(7, 10), identity_coefficients(7, 10)
    assert np.array_equal(a, b) and not np.array_equal(a, identity_coefficients(8, 10))
    assert np.abs(a).max() <= 2.0 and a.dtype == np.float32
    for bad in (-1, MAX_IDENTITY + 1, 1.5, True):
        with pytest.raises(IdentityError, match=r"--identity: expected an integer in 0\.\.999"):
            identity_coefficients(bad, 10)


def _write_obj(path, verts, faces=(), materials=None):
    lines = [f"v {x:.4f} {y:.4f} {z:.4f}" for x, y, z in verts]
    for k, f in enumerate(faces):
        if materials is not None:
            lines.append(f"usemtl {materials[k]}")
        lines.append("f " + " ".join(f"{i + 1}/{i + 1}" for i in f))
    path.write_text("\n".join(lines) + "\n")


@pytest.fixture
def facekit(tmp_path):
    """A tiny synthetic ICT-FaceKit clone: a quad and a triangle, every expression moves one vertex."""
    root = tmp_path / "ICT-FaceKit"
    folder = root / "FaceXModel"
    folder.mkdir(parents=True)
    neutral = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0]], float)
    _write_obj(folder / "generic_neutral_mesh.obj", neutral, [(0, 1, 2, 3), (1, 4, 2)], ["M_Face", "M_Teeth"])
    for k, name in enumerate(ICT_EXPRESSION_NAMES):
        moved = neutral.copy()
        moved[k % 5] += [0, 0, 0.01 * (k + 1)]
        _write_obj(folder / f"{name}.obj", moved)
    for k in range(2):
        _write_obj(folder / f"identity{k:03d}.obj", neutral * (1 + 0.5 * (k + 1)))
    return root, neutral


def test_facekit_folder_is_read_like_the_npz(facekit, tmp_path):
    root, neutral = facekit
    face = load_face_model(root)
    assert face.materials == ("M_Face", "M_Teeth")
    assert face.triangles.tolist() == [[0, 1, 2], [0, 2, 3], [1, 4, 2]]  # the quad split as a fan
    assert face.triangle_material.tolist() == [0, 0, 1]
    assert face.expression_names == ICT_EXPRESSION_NAMES
    k = ICT_EXPRESSION_NAMES.index("jawOpen")
    expected = np.zeros_like(neutral)
    expected[k % 5, 2] = 0.01 * (k + 1)
    np.testing.assert_allclose(face.expression_deltas[k], expected, atol=1e-6)
    np.testing.assert_allclose(face.identity_deltas[1], neutral * 1.0, atol=1e-6)
    # the same numbers packed as our npz load to the same model
    npz = tmp_path / "packed.npz"
    np.savez(
        npz,
        neutral=face.neutral,
        triangles=face.triangles,
        triangle_material=face.triangle_material,
        materials=np.array(face.materials),
        expression_names=np.array(face.expression_names),
        expression_deltas=face.expression_deltas,
        identity_deltas=face.identity_deltas,
    )
    packed = load_face_model(npz)
    for key in ("neutral", "triangles", "triangle_material", "expression_deltas", "identity_deltas"):
        assert np.array_equal(getattr(packed, key), getattr(face, key)), key
    assert load_face_model(root / "FaceXModel").expression_names == face.expression_names


def test_facekit_folder_missing_shapes(facekit):
    root, _ = facekit
    (root / "FaceXModel" / "eyeBlink_L.obj").unlink()
    with pytest.raises(FaceModelError, match=r"FaceXModel: expression OBJ files missing: eyeBlink_L$"):
        load_face_model(root)


def test_missing_face_model_says_where_to_get_it(tmp_path, monkeypatch):
    monkeypatch.delenv("SINGINGBOT_FACE_MODEL", raising=False)
    with pytest.raises(MissingResourceError) as err:
        locate_face_model(tmp_path / "nope.npz")
    msg = str(err.value)
    assert msg.startswith(f"{tmp_path / 'nope.npz'}: face model not found (--face-model); get ICT-FaceKit from ")
    assert "https://github.com/ICT-VGL/ICT-FaceKit" in msg
    monkeypatch.setenv("SINGINGBOT_FACE_MODEL", str(tmp_path / "env.npz"))
    with pytest.raises(MissingResourceError, match=r"env\.npz: face model not found \(SINGINGBOT_FACE_MODEL\)"):
        locate_face_model()


def test_corrupt_and_incomplete_npz(tmp_path):
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"PK\x03\x04 not really a zip")
    with pytest.raises(
        FaceModelError, match=r"junk\.npz: not an npz face model \(not a zip archive; truncated or another format\?\)$"
    ):
        load_face_model(junk)
    truncated = tmp_path / "truncated.npz"
    np.savez(truncated, neutral=np.zeros((300, 3), np.float32))
    truncated.write_bytes(truncated.read_bytes()[:-40])
    with pytest.raises(FaceModelError, match=r"truncated\.npz: "):
        load_face_model(truncated)
    partial = tmp_path / "partial.npz"
    np.savez(partial, neutral=np.zeros((3, 3), np.float32))
    with pytest.raises(FaceModelError, match=r"partial\.npz: not an ICT face model npz; missing arrays: triangles, "):
        load_face_model(partial)


def _fan_polygons(triangles, uv_index, material):
    """The ICT npz's triangles merged back into the OBJ's polygons: a quad (a, b, c, d) was split into the fan
    (a, b, c), (a, c, d) with the same material and matching UV corners."""
    polys, i = [], 0
    while i < len(triangles):
        t, u = triangles[i], uv_index[i]
        if i + 1 < len(triangles):
            t2, u2 = triangles[i + 1], uv_index[i + 1]
            if (t2[0], t2[1], u2[0], u2[1]) == (t[0], t[2], u[0], u[2]) and material[i + 1] == material[i]:
                polys.append(([*t, t2[2]], [*u, u2[2]], material[i]))
                i += 2
                continue
        polys.append((list(t), list(u), material[i]))
        i += 1
    return polys


def test_obj_reader_round_trips_the_ict_neutral_mesh(tmp_path):
    """The ICT npz's neutral mesh written as ICT-FaceKit writes its OBJ (quads and triangles, v/vt corners, usemtl
    groups) reads back as the same arrays: vertices in file order bit for bit, polygons split as a fan."""
    from singingbot.avatar3d.obj_reader import read_obj_faces, read_obj_vertices

    try:
        path = locate_face_model()
    except MissingResourceError:
        pytest.skip("the ICT face model npz is not available")
    if path.is_dir():
        pytest.skip("SINGINGBOT_FACE_MODEL names an ICT-FaceKit folder, not the npz")
    with np.load(path) as z:
        neutral, uv, tri, tri_uv = z["neutral"], z["uv"], z["triangles"], z["triangle_uv"]
        material, materials = z["triangle_material"], [str(m) for m in z["materials"]]
    lines = [f"v {float(x)!r} {float(y)!r} {float(w)!r}" for x, y, w in neutral]
    lines += [f"vt {float(a)!r} {float(b)!r}" for a, b in uv]
    current = None
    polys = _fan_polygons(tri, tri_uv, material)
    assert sum(len(p) == 4 for p, _, _ in polys) > 20000  # the mesh is mostly quads
    for poly, corners, m in polys:
        if m != current:
            lines.append(f"usemtl {materials[m]}")
            current = m
        lines.append("f " + " ".join(f"{a + 1}/{b + 1}" for a, b in zip(poly, corners, strict=True)))
    obj = tmp_path / "generic_neutral_mesh.obj"
    obj.write_text("\n".join(lines) + "\n")
    assert read_obj_vertices(obj).tobytes() == neutral.astype(np.float32).tobytes()
    triangles, tri_material, names = read_obj_faces(obj)
    np.testing.assert_array_equal(triangles, tri)
    np.testing.assert_array_equal(tri_material, material)
    assert list(names) == materials
