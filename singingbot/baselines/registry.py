"""Name -> class of every baseline (the ``kind`` stored in saved models), and loading a saved one by its kind."""

import json
from pathlib import Path

import numpy as np

from singingbot.baselines.base import FORMAT_VERSION, Baseline
from singingbot.baselines.nnr import NearestNeighbor
from singingbot.baselines.rt import RandomTrainingSamples
from singingbot.baselines.zhu import DirectRegression
from singingbot.errors import ConfigError, MissingResourceError

BASELINES: dict[str, type[Baseline]] = {
    "rt": RandomTrainingSamples,
    "nnr": NearestNeighbor,
    "zhu": DirectRegression,
}
# Row labels as in the paper's Table I
LABELS: dict[str, str] = {"rt": "RT", "nnr": "NNR", "zhu": "Zhu et al."}


def load_baseline(path: str | Path) -> Baseline:
    """Load any saved baseline (the class is chosen by the file's ``kind``); no retraining."""
    path = Path(path)
    if not path.is_file():
        raise MissingResourceError(f"{path}: baseline model not found (train one with `singingbot baselines train`)")
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except (OSError, ValueError) as exc:
        raise ConfigError(f"{path}: not a readable baseline npz ({exc})") from None
    if "meta" not in arrays:
        raise ConfigError(f"{path}: key 'meta' missing; expected a file written by Baseline.save")
    meta = json.loads(str(arrays.pop("meta")))
    kind = meta.get("kind")
    if kind not in BASELINES:
        raise ConfigError(f"{path}: key 'kind' is {kind!r}; expected one of {', '.join(BASELINES)}")
    if meta.get("format") != FORMAT_VERSION:
        raise ConfigError(f"{path}: key 'format' is {meta.get('format')!r}; expected {FORMAT_VERSION}")
    model = BASELINES[kind]._restore(meta.get("params", {}), arrays)
    model.report = meta.get("report", {})
    return model
