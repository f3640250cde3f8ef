"""The paper's baselines (RT, NNR, Zhu et al.): BlendshapeTrack -> MotorTrack learned from paired sim data."""

from singingbot.baselines.base import Baseline, load_baseline
from singingbot.baselines.plugins.nnr import NearestNeighbor
from singingbot.baselines.registry import BASELINES, LABELS
from singingbot.baselines.plugins.rt import RandomTrainingSamples
from singingbot.baselines.train import train_baselines
from singingbot.baselines.plugins.zhu import DirectRegression

__all__ = [
    "BASELINES",
    "LABELS",
    "Baseline",
    "DirectRegression",
    "NearestNeighbor",
    "RandomTrainingSamples",
    "load_baseline",
    "train_baselines",
]
