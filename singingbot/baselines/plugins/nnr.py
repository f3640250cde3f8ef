"""Nearest neighbour: the motor vector of the training sample nearest in blendshape space (k-d tree)"""

import numpy as np
from scipy.spatial import cKDTree

from singingbot.baselines.base import Baseline
from singingbot.dataset.pairs import PairedData


class NearestNeighbor(Baseline):
    """1-nearest-neighbour retrieval over (52 ARKit weights [+ 3 head-pose radians]) features.

    Fitting stores the training pairs; the k-d tree is rebuilt from them on load (deterministic, ~10 ms for
    10,000 pairs), so a saved model gives identical answers without retraining anything.
    """

    kind = "nnr"
    label = "NNR"

    def __init__(self, *, include_head_pose: bool = True):
        super().__init__(include_head_pose=include_head_pose)
        self.features: np.ndarray | None = None
        self.motors: np.ndarray | None = None
        self._tree: cKDTree | None = None

    def fit(self, data: PairedData) -> dict:
        self.features, self.motors = self._training_set(data)
        self._tree = cKDTree(self.features)
        self.report = {"n_train": int(len(self.motors)), "feature_dim": int(self.features.shape[1])}
        return self.report

    def nearest(self, features: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(distances (T,), indices (T,))`` of the nearest training sample to each query row."""
        if self._tree is None:
            raise RuntimeError("NNR baseline used before fit()")
        dist, idx = self._tree.query(np.asarray(features, dtype=np.float64), k=1)
        return dist, idx

    def predict_values(self, features: np.ndarray, fps: float) -> np.ndarray:
        return self.motors[self.nearest(features)[1]]

    def _arrays(self) -> dict[str, np.ndarray]:
        return {"features": self.features, "motors": self.motors}

    def _params(self) -> dict:
        return {"include_head_pose": self.include_head_pose}

    @classmethod
    def _restore(cls, params: dict, arrays: dict[str, np.ndarray]) -> "NearestNeighbor":
        m = cls(**params)
        m.features, m.motors = arrays["features"], arrays["motors"]
        m._tree = cKDTree(m.features)
        return m


PLUGIN = NearestNeighbor
