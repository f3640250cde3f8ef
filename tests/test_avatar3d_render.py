"""Rendered ICT avatar frames: measured properties, a golden of region statistics, and MediaPipe read-back.

Needs the ICT face model (``SINGINGBOT_FACE_MODEL`` or ``../shared/data/ict-facekit/ict_face_model.npz``);
skipped with the reason (where to get ICT-FaceKit) without it. No image derived from the ICT data is
committed (its licence notice aside, the project never commits data derived from it): the golden file
holds only a few statistics per image region (numbers: mean grey, mean red - blue, grey spread,
coverage), regenerated with
``SINGINGBOT_UPDATE_GOLDEN=1 MUJOCO_GL=egl pytest tests/test_avatar3d_render.py``.
"""

import json
import os

import numpy as np
import pytest

pytest.importorskip("mujoco")
os.environ.setdefault("MUJOCO_GL", "egl")

from singingbot.avatar3d.face_model import load_face_model  # noqa: E402
from singingbot.errors import MissingResourceError  # noqa: E402
from singingbot.paths import project_root  # noqa: E402
from singingbot.vocabulary import ARKIT_INDEX  # noqa: E402

GOLDEN_DIR = project_root() / "tests" / "golden" / "avatar"
GOLDEN = {4: GOLDEN_DIR / "region_stats.json", 0: GOLDEN_DIR / "region_stats_msaa0.json"}
"""Per multisampling setting. The 4x golden was made with MuJoCo's renderer (the first version), which the
OpenGL renderer must still match."""
UPDATE = os.environ.get("SINGINGBOT_UPDATE_GOLDEN") == "1"
SIZE = 128
STAT_TOL = 1.0  # grey levels: Mesa versions differ by a few levels on edge pixels, far less on a region mean
# regions of the frame (fractions of the size: y0, y1, x0, x1) for a face looking at the camera
REGIONS = {
    "mouth": (0.60, 0.80, 0.36, 0.64),
    "eye_image_left": (0.34, 0.45, 0.25, 0.45),  # the subject's right eye
    "eye_image_right": (0.34, 0.45, 0.55, 0.75),  # the subject's left eye
    "brows": (0.24, 0.34, 0.22, 0.78),
    "left_half": (0.0, 1.0, 0.0, 0.5),
    "right_half": (0.0, 1.0, 0.5, 1.0),
}
POSES = {
    "neutral": ({}, (0, 0, 0)),
    "jawOpen": ({"jawOpen": 1.0}, (0, 0, 0)),
    "smile": ({"mouthSmileLeft": 1.0, "mouthSmileRight": 1.0}, (0, 0, 0)),
    "blink": ({"eyeBlinkLeft": 1.0, "eyeBlinkRight": 1.0}, (0, 0, 0)),
    "funnel": ({"mouthFunnel": 1.0}, (0, 0, 0)),
    "head_turn": ({}, (0, 0.35, 0)),
}


@pytest.fixture(scope="module")
def face():
    try:
        return load_face_model()
    except MissingResourceError as exc:
        pytest.skip(str(exc))


@pytest.fixture(scope="module")
def renderer(face):
    from singingbot.avatar3d.renderer import AvatarRenderer

    with AvatarRenderer(face, SIZE, 0) as r:
        yield r


def weights(spec):
    w = np.zeros(52)
    for name, value in spec.items():
        w[ARKIT_INDEX[name]] = value
    return w


def region(img, name):
    y0, y1, x0, x1 = (int(round(f * img.shape[0])) for f in REGIONS[name])
    return img[y0:y1, x0:x1].astype(np.float64)


def grey(img):
    return img.astype(np.float64).mean(axis=2)


def iris_pixels(img, name):
    """Saturated brown, darker than skin: the iris colour (lashes are neutral grey, skin is light)."""
    c = region(img, name)
    return ((c[..., 0] - c[..., 2]) > 40) & (c.mean(axis=2) < 120)


def sclera_pixels(img, name):
    """Light and neutral (skin is light but red): the eye white."""
    c = region(img, name)
    return (c.min(axis=2) > 150) & ((c.max(axis=2) - c.min(axis=2)) < 30)


def region_stats(img, name):
    """Mean grey level, mean red - blue, grey standard deviation, and mean grey of the whole region x 1."""
    c = region(img, name)
    g = c.mean(axis=2)
    return [round(float(g.mean()), 2), round(float((c[..., 0] - c[..., 2]).mean()), 2), round(float(g.std()), 2),
            round(float((g > 20).mean() * 100), 2)]  # fmt: skip


def test_mouth_opens_with_jaw(renderer):
    neutral = renderer.render(weights({}))
    changed = [
        int(
            (
                np.abs(grey(region(renderer.render(weights({"jawOpen": v})), "mouth")) - grey(region(neutral, "mouth")))
                > 30
            ).sum()
        )
        for v in (0.25, 0.5, 1.0)
    ]
    assert changed[0] < changed[1] < changed[2] and changed[0] > 0, changed
    assert np.array_equal(renderer.render(weights({})), neutral)  # back to neutral exactly


def test_irises_show_and_close_with_blink(renderer):
    eyes = ("eye_image_left", "eye_image_right")
    iris, sclera = {}, {}
    for v in (0.0, 0.5, 1.0):
        img = renderer.render(weights({"eyeBlinkLeft": v, "eyeBlinkRight": v}))
        iris[v] = [int(iris_pixels(img, e).sum()) for e in eyes]
        sclera[v] = [int(sclera_pixels(img, e).sum()) for e in eyes]
    assert min(iris[0.0]) >= 12 and min(sclera[0.0]) >= 10, (iris, sclera)  # both eyes open, irises showing
    for k in range(2):
        assert iris[0.0][k] > iris[0.5][k] > iris[1.0][k], iris
        assert sclera[0.0][k] > sclera[0.5][k] >= sclera[1.0][k], sclera
    assert max(sclera[1.0]) <= 2


def test_gaze_moves_the_irises(renderer):
    def iris_x(img, eye):
        ys, xs = np.nonzero(iris_pixels(img, eye))
        return xs.mean()

    rest = renderer.render(weights({}))
    # both eyes look to the subject's left (+x, the image right): left eye out, right eye in
    look = renderer.render(weights({"eyeLookOutLeft": 1.0, "eyeLookInRight": 1.0}))
    away = renderer.render(weights({"eyeLookInLeft": 1.0, "eyeLookOutRight": 1.0}))
    for eye in ("eye_image_left", "eye_image_right"):
        assert iris_x(look, eye) > iris_x(rest, eye) + 1.0 > iris_x(away, eye) + 2.0


def test_head_turn_moves_the_face_by_its_sign(renderer):
    def centroid_x(img):
        ys, xs = np.nonzero(grey(img) > 20)
        return xs.mean()

    x0 = centroid_x(renderer.render(weights({}), np.zeros(3)))
    assert centroid_x(renderer.render(weights({}), np.array([0, 0.3, 0]))) > x0 + 2  # + yaw: subject's left
    assert centroid_x(renderer.render(weights({}), np.array([0, -0.3, 0]))) < x0 - 2


def test_frames_are_deterministic_per_identity(face):
    from singingbot.avatar3d.renderer import AvatarRenderer

    w = weights({"jawOpen": 0.4, "mouthSmileLeft": 0.6, "browInnerUp": 0.3})
    frames = {}
    for key, identity in (("a", 3), ("b", 3), ("c", 4)):
        with AvatarRenderer(face, 64, identity) as r:
            frames[key] = r.render(w, np.array([0.05, 0.1, 0.0]))
    assert np.array_equal(frames["a"], frames["b"])
    assert np.abs(frames["a"].astype(int) - frames["c"]).mean() > 1.0


@pytest.mark.parametrize("samples", [0, 4])
def test_only_camera_facing_triangles_are_sent_and_the_frame_is_the_same(face, samples):
    """The CPU's facing test drops what OpenGL's back-face culling would: the same frame with ~40 % fewer triangles.

    Byte-equal without multisampling; with it, a triangle seen exactly edge-on may cover one sample that
    float32 rounding gives to the other side (measured: 1 pixel of 9,216 in one of the poses)."""
    import dataclasses

    from singingbot.avatar3d.renderer import AvatarRenderer

    w = weights({"jawOpen": 0.7, "eyeLookOutLeft": 0.5, "mouthSmileRight": 0.4})
    with AvatarRenderer(face, 96, 0, samples=samples) as r:
        for pose in ([0.0, 0.0, 0.0], [0.0, 0.35, 0.0], [0.3, -0.4, 0.2]):
            posed = r.pose(w, np.array(pose))
            r.upload(posed)
            culled = r.draw()
            r.upload(dataclasses.replace(posed, faces=r._draw_faces))  # every triangle, culled by OpenGL
            differ = int((culled != r.draw()).any(axis=2).sum())
            assert differ == 0 if samples == 0 else differ <= 3, (pose, differ)
            assert 0.5 < len(posed.faces) / len(r._draw_faces) < 0.7, len(posed.faces)


def test_multisampling_only_softens_edges(face):
    from singingbot.avatar3d.renderer import AvatarRenderer

    with AvatarRenderer(face, SIZE, 0, samples=0) as plain, AvatarRenderer(face, SIZE, 0, samples=4) as smooth:
        assert (plain.samples, smooth.samples) == (0, 4)
        a, b = plain.render(weights({})).astype(float), smooth.render(weights({})).astype(float)
    assert 0.3 < np.abs(a - b).mean() < 3.0  # the same picture, different edge pixels
    partial = [int(((g > 5) & (g < 60)).sum()) for g in (a.mean(axis=2), b.mean(axis=2))]  # face against black
    assert partial[1] > 1.3 * partial[0], partial


@pytest.mark.parametrize("samples", [0, 4])
def test_region_statistics_match_golden(face, samples):
    from singingbot.avatar3d.renderer import AvatarRenderer

    stats = {}
    with AvatarRenderer(face, SIZE, 0, samples=samples) as renderer:
        for name, (spec, pose) in POSES.items():
            img = renderer.render(weights(spec), np.array(pose, float))
            stats[name] = {r: region_stats(img, r) for r in REGIONS}
    if UPDATE:
        GOLDEN_DIR.mkdir(parents=True, exist_ok=True)
        GOLDEN[samples].write_text(json.dumps(stats, indent=1, sort_keys=True) + "\n")
    golden = json.loads(GOLDEN[samples].read_text())
    for name in POSES:
        for r in REGIONS:
            diff = np.abs(np.subtract(stats[name][r], golden[name][r])).max()
            assert diff <= STAT_TOL, (name, r, stats[name][r], golden[name][r])

    # and the golden itself says each expression changes its own region (by more than the tolerance)
    def change(pose, r):
        return np.abs(np.subtract(golden[pose][r], golden["neutral"][r])).max()

    assert change("jawOpen", "mouth") > 8 and change("smile", "mouth") > 2 * STAT_TOL
    assert change("funnel", "mouth") > 2 * STAT_TOL
    assert change("blink", "eye_image_left") > 2 * STAT_TOL and change("blink", "eye_image_right") > 2 * STAT_TOL
    assert change("blink", "mouth") <= STAT_TOL and change("jawOpen", "eye_image_left") <= STAT_TOL
    turn, rest = golden["head_turn"], golden["neutral"]
    assert turn["right_half"][3] - turn["left_half"][3] > rest["right_half"][3] - rest["left_half"][3] + 8


MONOTONE = ("jawOpen", "mouthSmileLeft", "mouthSmileRight", "eyeBlinkLeft", "eyeBlinkRight", "browInnerUp",
            "mouthFunnel", "mouthPucker")  # fmt: skip
STRONG = ("jawOpen", "mouthSmileLeft", "mouthSmileRight", "eyeBlinkLeft", "eyeBlinkRight", "browInnerUp")
LEVELS = (0.0, 0.25, 0.5, 0.75, 1.0)


@pytest.mark.slow
def test_mediapipe_reads_the_avatar(face):
    """A face in every frame; key channels rise monotonically with the weight, r >= 0.9 for the strong ones."""
    from singingbot.avatar3d.renderer import AvatarRenderer
    from singingbot.sources.face_extractor import FaceExtractor

    readings = {}
    with AvatarRenderer(face, 256, 0) as r, FaceExtractor() as fx:
        t = 0
        for name in MONOTONE:
            got = []
            for v in LEVELS:
                t += 1000
                obs = fx.detect(r.render(weights({name: v})), t)
                assert obs is not None, f"no face at {name}={v}"
                got.append(obs.weights[ARKIT_INDEX[name]])
            readings[name] = np.array(got)
    for name, got in readings.items():
        assert (np.diff(got) > -0.03).all(), (name, got.round(3))  # rises (MediaPipe jitters by ~0.01)
        assert got[-1] - got[0] > 0.15, (name, got.round(3))
    for name in STRONG:
        r = np.corrcoef(LEVELS, readings[name])[0, 1]
        assert r >= 0.9, (name, r, readings[name].round(3))
