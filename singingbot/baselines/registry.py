"""Name -> class of every baseline (the ``kind`` stored in saved models)."""

from singingbot.baselines.base import BASELINES
from singingbot.baselines.plugins.nnr import NearestNeighbor
from singingbot.baselines.plugins.rt import RandomTrainingSamples
from singingbot.baselines.plugins.zhu import DirectRegression

# Filled in here, not in base.py, so that base.py (whose load_baseline reads it) imports no baseline module
BASELINES.update(rt=RandomTrainingSamples, nnr=NearestNeighbor, zhu=DirectRegression)
# Row labels as in the paper's Table I
LABELS: dict[str, str] = {"rt": "RT", "nnr": "NNR", "zhu": "Zhu et al."}
