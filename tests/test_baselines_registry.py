"""Baselines as plug-ins: one file each, found by the Registry; row labels and saved ``kind`` from the file."""

import numpy as np
import pytest
from plugin_support import plugin_file

from singingbot.baselines import BASELINES, baseline_class, baseline_labels, baseline_names, load_baseline
from singingbot.baselines.train import check_methods, train_baselines
from singingbot.dataset.pairs import PairedData
from singingbot.errors import ConfigError
from singingbot.registry import UnknownPluginError

MEAN_BASELINE = '''"""Mean motors: the training pairs' mean motor vector for every frame (a toy)"""

import numpy as np

from singingbot.baselines.base import Baseline


class MeanMotors(Baseline):
    kind = "mean"
    label = "Mean"

    def fit(self, data):
        _, motors = self._training_set(data)
        self.mean = motors.mean(axis=0)
        self.report = {"n_train": int(len(motors))}
        return self.report

    def predict_values(self, features, fps):
        return np.repeat(self.mean[None], len(features), axis=0)

    def _arrays(self):
        return {"mean": self.mean}

    def _params(self):
        return {"include_head_pose": self.include_head_pose}

    @classmethod
    def _restore(cls, params, arrays):
        m = cls(**params)
        m.mean = arrays["mean"]
        return m


PLUGIN = MeanMotors
'''


@pytest.fixture
def mean_baseline(tmp_path):
    with plugin_file(BASELINES, "mean", MEAN_BASELINE, tmp_path / "more_baselines") as name:
        yield name


def pairs(n=40, seed=0):
    rng = np.random.default_rng(seed)
    return PairedData(
        rng.uniform(0, 1, (n, 32)), rng.uniform(0, 1, (n, 52)), np.zeros((n, 3)), np.ones(n, bool), np.ones(n)
    )


def test_builtin_baselines_in_paper_order_with_their_labels():
    assert baseline_names() == ("rt", "nnr", "zhu")
    assert baseline_labels() == {"rt": "RT", "nnr": "NNR", "zhu": "Zhu et al."}
    assert [baseline_class(n).__module__ for n in baseline_names()] == [
        "singingbot.baselines.plugins.rt",
        "singingbot.baselines.plugins.nnr",
        "singingbot.baselines.plugins.zhu",
    ]
    assert BASELINES.entry("nnr").summary.startswith("Nearest neighbour: the motor vector")


def test_unknown_baseline_names_are_config_errors_with_the_choices():
    with pytest.raises(UnknownPluginError) as info:
        baseline_class("svm")
    assert str(info.value) == "unknown baseline 'svm'; expected one of rt, nnr, zhu"
    with pytest.raises(ConfigError) as info:
        check_methods(("rt", "svm", "knn"))
    assert str(info.value) == "baseline(s) svm, knn: expected some of rt, nnr, zhu"


def test_a_baseline_file_in_the_plugin_folder_trains_saves_and_loads(mean_baseline, tmp_path):
    assert baseline_names() == ("rt", "nnr", "zhu", "mean")
    assert baseline_labels()["mean"] == "Mean"
    data = pairs()
    reports = train_baselines(data, tmp_path, methods=("mean", "rt"), seed=3)
    assert reports["mean"]["n_train"] == 40 and reports["rt"]["n_train"] == 40
    model = load_baseline(tmp_path / "mean.npz")
    assert type(model).__name__ == "MeanMotors" and model.kind == "mean"
    np.testing.assert_allclose(model.mean, data.motors.mean(axis=0))
    assert load_baseline(tmp_path / "rt.npz").seed == 3  # a constructor that takes seed gets it


def test_help_of_train_methods_lists_the_registry(mean_baseline, capsys):
    from singingbot.cli import build_parser

    with pytest.raises(SystemExit):
        build_parser().parse_args(["baselines", "train", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "rt: Random training samples:" in text and "zhu: Direct regression (Zhu et al.)" in text
    assert "mean: Mean motors:" in text
