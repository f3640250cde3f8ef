"""Acceptance on the simulator: emotion of the smile/rest poses, envelope sync, closed-loop fidelity.

Skipped until ``singingbot.sim`` provides SimHobbs. Numbers are printed (``pytest -s``) for the record.
"""

from pathlib import Path

import numpy as np
import pytest
from scipy.ndimage import gaussian_filter1d

from singingbot.io.audio import load_audio, write_wav
from singingbot.io.video import Mp4Writer
from singingbot.paths import assets_dir
from singingbot.tracks import BlendshapeTrack, MotorTrack, write_blendshape_csv
from singingbot.vocabulary import ARKIT_INDEX

pytestmark = pytest.mark.slow
SONG = assets_dir() / "default_song.wav"


def _sim_class():
    import singingbot.sim as sim

    cls = getattr(sim, "SimHobbs", None)
    if cls is None:
        try:
            from singingbot.sim.hobbs import SimHobbs as cls
        except ImportError:
            pytest.skip("singingbot.sim.SimHobbs is not available yet")
    return cls


@pytest.fixture(autouse=True)
def _egl(monkeypatch):
    monkeypatch.setenv("MUJOCO_GL", "egl")


def _render(motors: MotorTrack, path: Path) -> Path:
    """The robot video, made by ``singingbot.sim.play`` when it exists (else a SimHobbs loop)."""
    import singingbot.sim as sim_pkg

    if hasattr(sim_pkg, "play_song"):
        sim_pkg.play_song(SONG, motors, path, size=256, quiet=True)
        return path
    with _sim_class()(size=256, fps=motors.fps) as sim, Mp4Writer(path, motors.fps, 256, 256) as writer:
        for cmd in motors.values:
            sim.send_action(cmd)
            writer.write(sim.get_observation()["image"])
    return path


def _pose(**weights: float) -> np.ndarray:
    from singingbot.mapping import retarget

    w = np.zeros((30, 52))
    for name, value in weights.items():
        w[:, ARKIT_INDEX[name]] = value
    return retarget(BlendshapeTrack(w, np.zeros((30, 3)), 30.0)).values[-1]


def test_fer_backend_happy_on_smile_pose_and_not_on_rest():
    pytest.importorskip("fer")
    from singingbot.metrics.emotion_recognition.backends.fer import FerEmotion
    from singingbot.motor_layout import load_motor_layout
    from singingbot.sources.face_extractor import FaceExtractor

    fer = FerEmotion()
    poses = {"rest": load_motor_layout().rest, "smile": _pose(mouthSmileLeft=1.0, mouthSmileRight=1.0)}
    frames = {}
    with _sim_class()(size=256) as sim:
        for name, cmd in poses.items():
            sim.settle(cmd, seconds=1.0)
            img = sim.get_observation()["image"]
            with FaceExtractor() as fx:
                obs = fx.detect(img, 0)
            assert obs is not None, f"no face on the {name} pose"
            frames[name] = fer.predict(img, obs.landmarks)
            print(name, frames[name].label, {k: round(v, 3) for k, v in frames[name].probabilities.items()})
    assert frames["smile"].label == "happy" and frames["smile"].probabilities["happy"] > 0.5
    assert frames["rest"].label != "happy"


def test_envelope_sync_separates_driven_shifted_and_rest(tmp_path):
    from singingbot.mapping import retarget
    from singingbot.metrics import evaluate
    from singingbot.motor_layout import load_motor_layout
    from singingbot.sources import drive_audio

    track = drive_audio(SONG, quiet=True)
    driven = _render(retarget(track), tmp_path / "driven.mp4")
    rest = _render(MotorTrack(np.tile(load_motor_layout().rest, (track.n_frames, 1)), track.fps), tmp_path / "rest.mp4")
    x = load_audio(SONG, sample_rate=16000)
    shifted = tmp_path / "shifted.wav"
    write_wav(shifted, np.concatenate([np.zeros(8000, np.float32), x])[: len(x)], 16000)  # audio 0.5 s late
    res = {
        name: evaluate(v, a, metrics=("sync",)).value("sync")
        for name, v, a in (("driven", driven, SONG), ("shifted", driven, shifted), ("rest", rest, SONG))
    }
    for name, s in res.items():
        print(name, f"r={s.correlation:.3f} offset={s.offset} conf={s.confidence:.3f} r0={s.correlation_at_zero:.3f}")
    assert res["driven"].correlation > res["rest"].correlation + 0.3
    assert res["driven"].correlation_at_zero > res["shifted"].correlation_at_zero + 0.3
    assert res["driven"].correlation_at_zero > res["rest"].correlation_at_zero + 0.3
    # the 0.5 s shift (12.5 frames) lies inside the +-15 search: it moves the best offset instead
    assert abs((res["driven"].offset - res["shifted"].offset) - 12.5) <= 1.5


def test_fidelity_on_a_jaw_smile_blink_brow_track(tmp_path):
    from singingbot.mapping import retarget
    from singingbot.metrics import evaluate

    fps, n = 30.0, 360
    rng = np.random.default_rng(0)

    def smooth(sigma_s: float, hi: float) -> np.ndarray:
        x = gaussian_filter1d(rng.normal(size=n), sigma_s * fps)
        return hi * (x - x.min()) / (x.max() - x.min())

    w = np.zeros((n, 52))
    w[:, ARKIT_INDEX["jawOpen"]] = smooth(0.15, 0.8)
    smile = smooth(0.4, 1.0)
    w[:, ARKIT_INDEX["mouthSmileLeft"]] = w[:, ARKIT_INDEX["mouthSmileRight"]] = smile
    blink = np.zeros(n)
    for c in range(20, n - 10, 37):
        blink[c - 3 : c + 4] = (0.3, 0.7, 1, 1, 1, 0.7, 0.3)
    w[:, ARKIT_INDEX["eyeBlinkLeft"]] = w[:, ARKIT_INDEX["eyeBlinkRight"]] = blink
    w[:, ARKIT_INDEX["browInnerUp"]] = smooth(0.5, 1.0)
    track = BlendshapeTrack(w, np.zeros((n, 3)), fps)
    write_blendshape_csv(track, tmp_path / "test_track.csv")
    video = _render(retarget(track), tmp_path / "test_track.mp4")
    fid = evaluate(video, SONG, track=tmp_path / "test_track.csv", metrics=("fidelity",)).value("fidelity")
    for name, c in fid.channels.items():
        print(name, "undefined" if c.r is None else f"r={c.r:.3f} lag={c.lag:+d}")
    print("mean", fid.mean_r)
    ch = fid.channels
    for name in ("jawOpen", "eyeBlinkLeft", "eyeBlinkRight"):
        assert ch[name].r > 0.8, name
    for name in ("mouthSmileLeft", "mouthSmileRight", "browInnerUp"):
        assert ch[name].r > 0.6, name
    assert ch["mouthPucker"].r is None
    assert all(0 <= ch[k].lag <= 8 for k in ("jawOpen", "eyeBlinkLeft", "browInnerUp"))  # the robot is late, not early
