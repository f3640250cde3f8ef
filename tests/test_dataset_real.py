"""The real rig (SimHobbs + FaceExtractor): chunks independent of what the worker ran before, faces found."""

import functools
import os

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

try:
    from singingbot.sim import SimHobbs  # noqa: F401
    from singingbot.sources.face_extractor import FaceExtractor  # noqa: F401

    HAVE_RIG = True
except ImportError as exc:  # the sim or extractor is not built yet
    HAVE_RIG, WHY = False, str(exc)

pytestmark = [pytest.mark.slow, pytest.mark.skipif(not HAVE_RIG, reason="SimHobbs/FaceExtractor unavailable")]


def test_chunk_does_not_depend_on_previous_chunk(tmp_path):
    from singingbot.dataset import build_dataset
    from singingbot.dataset.rig import SimRig

    factory = functools.partial(SimRig, size=192)
    both = build_dataset(6, tmp_path / "both.npz", factory, workers=1, seed=4, chunk_size=3, quiet=True)
    # compute chunk 1 alone in a fresh rig: delete it and resume
    (tmp_path / "both.chunks" / "chunk_00001.npz").unlink()
    alone = build_dataset(6, tmp_path / "both.npz", factory, workers=1, seed=4, chunk_size=3, resume=True, quiet=True)
    assert alone.meta["chunks_computed"] == 1
    for k in ("motors", "weights", "head_pose", "detected", "achieved"):
        np.testing.assert_array_equal(getattr(both, k), getattr(alone, k))
    assert both.n_detected >= 3  # random poses: most renders still show a face MediaPipe finds
    # the sim reached the held commands (settled): mean error well under 5 % of range
    assert np.mean(np.abs(both.achieved - both.motors)) < 0.05
