"""``singingbot baselines train`` / ``map`` round trip through files."""

import json

import numpy as np

from singingbot.cli import main
from singingbot.dataset.pairs import PairedData, save_pairs
from singingbot.motor_layout import load_motor_layout
from singingbot.tracks import BlendshapeTrack, read_motor_csv, write_blendshape_csv


def test_train_then_map_csv(tmp_path, capsys):
    rng = np.random.default_rng(0)
    n = 300
    data = PairedData(
        rng.uniform(0, 1, (n, 32)),
        rng.uniform(0, 1, (n, 52)),
        rng.uniform(-0.2, 0.2, (n, 3)),
        np.ones(n, bool),
        np.ones(n),
    )
    save_pairs(data, tmp_path / "pairs.npz")
    models = tmp_path / "models"
    assert main(["baselines", "train", "--pairs", str(tmp_path / "pairs.npz"), "-o", str(models)]) == 0
    err = capsys.readouterr().err
    assert "zhu: 270 training pairs, val RMSE" in err
    report = json.loads((models / "report.json").read_text())
    assert set(report) == {"rt", "nnr", "zhu"} and report["zhu"]["n_val"] == 30
    # a track made of training frames, held long enough for the slew limit to reach them
    frames = np.repeat([5, 9], 30)
    track = BlendshapeTrack(data.weights[frames], data.head_pose[frames], 30.0)
    write_blendshape_csv(track, tmp_path / "bs.csv")
    out = tmp_path / "motors.csv"
    assert (
        main(
            [
                "baselines",
                "map",
                "--model",
                str(models / "nnr.npz"),
                str(tmp_path / "bs.csv"),
                "-o",
                str(out),
                "--no-smooth",
            ]
        )
        == 0
    )
    motors = read_motor_csv(out)
    assert motors.n_frames == 60
    robot = load_motor_layout()
    reach = robot.max_slew_per_s / 30.0 * 30
    ok = np.abs(data.motors[9] - data.motors[5]) <= reach - 1e-6
    np.testing.assert_allclose(motors.values[-1, ok], data.motors[9, ok], atol=1e-5)  # CSV keeps 6 decimals


def test_unknown_method_is_one_line(tmp_path, capsys):
    d = PairedData(np.zeros((3, 32)), np.zeros((3, 52)), np.zeros((3, 3)), np.ones(3, bool), np.ones(3))
    save_pairs(d, tmp_path / "p.npz")
    assert (
        main(["baselines", "train", "--pairs", str(tmp_path / "p.npz"), "-o", str(tmp_path), "--methods", "svm"]) == 2
    )
    assert (
        capsys.readouterr().err.strip() == "singingbot baselines: error: baseline(s) svm: expected some of rt, nnr, zhu"
    )
