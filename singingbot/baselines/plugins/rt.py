"""Random training samples: motor vectors drawn from the training pairs, held a syllable each (input ignored)"""

import numpy as np

from singingbot.baselines.base import Baseline
from singingbot.dataset.pairs import PairedData


class RandomTrainingSamples(Baseline):
    """Random motor vectors drawn (with replacement) from the training pairs, held for ``hold_s`` seconds each.

    Parameters
    ----------
    seed : int
        The draws of one call are a function of ``seed`` and the number of frames only (same track, same output).
    hold_s : float
        Seconds each drawn vector is held (0.1 s ~ a sung syllable; ``0`` draws a new vector every frame).
    """

    kind = "rt"
    label = "RT"

    def __init__(self, *, seed: int = 0, hold_s: float = 0.1, include_head_pose: bool = True):
        super().__init__(include_head_pose=include_head_pose)
        self.seed = int(seed)
        self.hold_s = float(hold_s)
        self.motors: np.ndarray | None = None

    def fit(self, data: PairedData) -> dict:
        _, self.motors = self._training_set(data)
        self.report = {"n_train": int(len(self.motors))}
        return self.report

    def predict_values(self, features: np.ndarray, fps: float) -> np.ndarray:
        if self.motors is None:
            raise RuntimeError("RT baseline used before fit()")
        n = len(features)
        hold = max(1, int(round(self.hold_s * fps)))
        rng = np.random.default_rng(self.seed)
        draws = rng.integers(0, len(self.motors), size=(n + hold - 1) // hold)
        return self.motors[np.repeat(draws, hold)[:n]]

    def _arrays(self) -> dict[str, np.ndarray]:
        return {"motors": self.motors}

    def _params(self) -> dict:
        return {"seed": self.seed, "hold_s": self.hold_s, "include_head_pose": self.include_head_pose}

    @classmethod
    def _restore(cls, params: dict, arrays: dict[str, np.ndarray]) -> "RandomTrainingSamples":
        m = cls(**params)
        m.motors = arrays["motors"]
        return m


PLUGIN = RandomTrainingSamples
