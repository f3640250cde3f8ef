"""Name -> class of every baseline (the ``kind`` stored in saved models)."""

from singingbot.baselines.base import Baseline
from singingbot.baselines.nnr import NearestNeighbor
from singingbot.baselines.rt import RandomTrainingSamples
from singingbot.baselines.zhu import DirectRegression

BASELINES: dict[str, type[Baseline]] = {
    "rt": RandomTrainingSamples,
    "nnr": NearestNeighbor,
    "zhu": DirectRegression,
}
# Row labels as in the paper's Table I
LABELS: dict[str, str] = {"rt": "RT", "nnr": "NNR", "zhu": "Zhu et al."}
