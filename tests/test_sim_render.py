"""Rendered frames of the simulated Hobbs: golden images (128 px) and what MediaPipe reads in them (256 px).

Regenerate the goldens after an intended model change with
``SINGINGBOT_UPDATE_GOLDEN=1 MUJOCO_GL=egl pytest tests/test_sim_render.py``.
"""

import os

import numpy as np
import pytest

pytest.importorskip("mujoco")
os.environ.setdefault("MUJOCO_GL", "egl")

from singingbot.paths import project_root  # noqa: E402
from singingbot.sim.poses import POSES  # noqa: E402
from singingbot.sim.reference_runs import pose_frames  # noqa: E402
from singingbot.vocabulary import ARKIT_INDEX  # noqa: E402

GOLDEN = project_root() / "tests" / "golden" / "sim"
UPDATE = os.environ.get("SINGINGBOT_UPDATE_GOLDEN") == "1"
# Mesa/llvmpipe versions differ by a few grey levels in shading and by single pixels along edges; an
# expression changes a compact patch of the face. So: a small budget for the whole image plus a bound on
# the worst 8x8 tile, which edge noise cannot reach but a missing expression always exceeds (>= 22 here).
MEAN_TOL = 2.0  # mean absolute difference over the image, grey levels (0-255)
TILE, TILE_TOL = 8, 10.0  # worst 8x8-tile mean absolute difference, grey levels


def render_poses(size: int) -> dict[str, np.ndarray]:
    frames, warnings = pose_frames(size, fps=30.0)
    assert warnings == {}
    return frames


@pytest.fixture(scope="module")
def frames128():
    return render_poses(128)


@pytest.fixture(scope="module")
def frames256():
    return render_poses(256)


def image_distance(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """(mean absolute difference, worst TILE x TILE tile's mean absolute difference), grey levels."""
    diff = np.abs(a.astype(np.float64) - b.astype(np.float64)).mean(axis=2)
    h, w = diff.shape[0] // TILE, diff.shape[1] // TILE
    tiles = diff[: h * TILE, : w * TILE].reshape(h, TILE, w, TILE).mean(axis=(1, 3))
    return float(diff.mean()), float(tiles.max())


@pytest.mark.parametrize("pose", list(POSES))
def test_golden_frame(frames128, pose):
    from PIL import Image

    path = GOLDEN / f"{pose}.png"
    frame = frames128[pose]
    assert frame.shape == (128, 128, 3) and frame.dtype == np.uint8
    if UPDATE or not path.exists():
        if not UPDATE:
            pytest.fail(f"{path} missing; regenerate with SINGINGBOT_UPDATE_GOLDEN=1")
        GOLDEN.mkdir(parents=True, exist_ok=True)
        Image.fromarray(frame).save(path)
    golden = np.asarray(Image.open(path).convert("RGB"))
    mean, tile = image_distance(frame, golden)
    assert mean <= MEAN_TOL and tile <= TILE_TOL, f"{pose}: mean diff {mean:.2f}, worst tile {tile:.1f}"


@pytest.mark.parametrize("pose", [p for p in POSES if p != "rest"])
def test_golden_tolerance_can_tell_poses_apart(frames128, pose):
    """The tolerance is loose enough for Mesa noise but would catch a pose that did not move."""
    mean, tile = image_distance(frames128[pose], frames128["rest"])
    assert mean > MEAN_TOL or tile > 2 * TILE_TOL, f"{pose} is indistinguishable from rest (worst tile {tile:.1f})"


@pytest.fixture(scope="module")
def observations(frames256):
    fx_mod = pytest.importorskip("singingbot.sources.face_extractor")
    obs = {}
    for name, frame in frames256.items():
        with fx_mod.FaceExtractor() as fx:  # a fresh VIDEO-mode graph per pose: no tracking carry-over
            for k in range(3):
                ob = fx.detect(frame, 33 * (k + 1))
        obs[name] = ob
    return obs


def test_every_pose_is_detected_as_a_face(observations):
    missing = [name for name, ob in observations.items() if ob is None]
    assert not missing, f"MediaPipe found no face in: {missing}"
    assert min(ob.confidence for ob in observations.values()) > 0.5


@pytest.mark.parametrize(
    ("pose", "channels"),
    [
        ("jaw_open", ("jawOpen",)),
        ("smile", ("mouthSmileLeft", "mouthSmileRight")),
        ("blink", ("eyeBlinkLeft", "eyeBlinkRight")),
        ("brow_raise", ("browInnerUp",)),
        ("stretch", ("mouthStretchLeft", "mouthStretchRight")),
        ("brow_down", ("browDownLeft", "browDownRight")),
    ],
)
def test_mediapipe_reads_the_expression(observations, pose, channels):
    rest, ob = observations["rest"], observations[pose]
    # minimum rise per pose; measured on this model: jaw 0.70, smile 0.85, blink 0.59, brow 0.83, stretch 0.70,
    # brow down 0.30
    need = {"jaw_open": 0.5, "smile": 0.55, "blink": 0.45, "brow_raise": 0.55, "stretch": 0.35, "brow_down": 0.15}[pose]
    for ch in channels:
        rise = ob.weights[ARKIT_INDEX[ch]] - rest.weights[ARKIT_INDEX[ch]]
        print(f"{pose}: {ch} {rest.weights[ARKIT_INDEX[ch]]:.2f} -> {ob.weights[ARKIT_INDEX[ch]]:.2f}")
        assert rise >= need, f"{pose}: {ch} rose only {rise:.2f} from rest"


def test_neutral_face_reads_neutral(observations):
    """The neutral brows and closed lips read as neutral (the canonical brows read half raised, the parted
    canonical lips as a slightly open jaw)."""
    rest = observations["rest"].weights
    assert rest[ARKIT_INDEX["browInnerUp"]] <= 0.3 and rest[ARKIT_INDEX["jawOpen"]] <= 0.13


def test_neck_turn_reads_as_head_yaw(observations):
    yaw = np.rad2deg(observations["neck_turn"].head_pose[1] - observations["rest"].head_pose[1])
    # neck_yaw 0.8 commands +36 deg (towards the subject's left); MediaPipe's + yaw is the same direction
    assert 25 < yaw < 45, f"head yaw {yaw:.1f} deg"
