"""The paper's baselines (RT, NNR, Zhu et al.): BlendshapeTrack -> MotorTrack learned from paired sim data.

Each baseline is one file of :mod:`singingbot.baselines.plugins` (:mod:`singingbot.baselines.registry`).
"""

from singingbot.baselines.base import Baseline
from singingbot.baselines.plugins.nnr import NearestNeighbor
from singingbot.baselines.plugins.rt import RandomTrainingSamples
from singingbot.baselines.plugins.zhu import DirectRegression
from singingbot.baselines.registry import BASELINES, baseline_class, baseline_labels, baseline_names
from singingbot.baselines.saved_model import load_baseline
from singingbot.baselines.train import train_baselines

__all__ = [
    "BASELINES",
    "Baseline",
    "DirectRegression",
    "NearestNeighbor",
    "RandomTrainingSamples",
    "baseline_class",
    "baseline_labels",
    "baseline_names",
    "load_baseline",
    "train_baselines",
]
