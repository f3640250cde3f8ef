"""Direct regression (Zhu et al.): an MLP from blendshapes (+ head pose) to motor values

Architecture: 55 inputs (52 ARKit weights + 3 head-pose radians; standardized with training statistics)
-> 128 tanh -> 128 tanh -> 32 linear outputs (clipped to [0, 1] at use). Training: MSE, Adam (lr 1e-3,
beta 0.9/0.999), mini-batches of 128, L2 weight decay 1e-5, up to 300 epochs, early stopping with patience 25
on a held-out validation split (10 % of the detected pairs, chosen by the seed); the best-validation weights
are kept. The validation RMSE/MAE (normalized motor units) is kept in ``report`` and saved with the model.
"""

import numpy as np

from singingbot.baselines.base import Baseline
from singingbot.baselines.mlp import MLP, TrainingSettings, train_mlp
from singingbot.dataset.pairs import PairedData


class DirectRegression(Baseline):
    """MLP regressor blendshapes -> motors (see the module docstring for architecture and training).

    The training options are :class:`~singingbot.baselines.mlp.TrainingSettings`' fields; ``val_fraction`` of the
    detected pairs (chosen by ``seed``) is the early-stopping split.
    """

    kind = "zhu"
    label = "Zhu et al."

    def __init__(
        self,
        *,
        hidden: tuple[int, ...] = (128, 128),
        epochs: int = 300,
        batch_size: int = 128,
        lr: float = 1e-3,
        weight_decay: float = 1e-5,
        patience: int = 25,
        val_fraction: float = 0.1,
        seed: int = 0,
        include_head_pose: bool = True,
    ):
        super().__init__(include_head_pose=include_head_pose)
        self.training = TrainingSettings(
            hidden=hidden,
            epochs=epochs,
            batch_size=batch_size,
            lr=lr,
            weight_decay=weight_decay,
            patience=patience,
            seed=seed,
        )
        self.val_fraction = float(val_fraction)
        self.net: MLP | None = None

    def fit(self, data: PairedData) -> dict:
        x, y = self._training_set(data)
        rng = np.random.default_rng(self.training.seed)
        order = rng.permutation(len(x))
        n_val = int(round(self.val_fraction * len(x))) if len(x) >= 10 else 0
        val, tr = order[:n_val], order[n_val:]
        self.net, best_epoch = train_mlp(x[tr], y[tr], x[val], y[val], settings=self.training)
        err_tr = np.clip(self.net.predict(x[tr]), 0, 1) - y[tr]
        err_val = np.clip(self.net.predict(x[val]), 0, 1) - y[val] if n_val else np.zeros((0, y.shape[1]))
        per_motor = np.sqrt(np.mean(err_val**2, axis=0)) if n_val else np.full(y.shape[1], np.nan)
        self.report = {
            "n_train": int(len(tr)),
            "n_val": int(n_val),
            "epochs_run": len(self.net.history),
            "best_epoch": int(best_epoch),
            "train_rmse": float(np.sqrt(np.mean(err_tr**2))),
            "val_rmse": float(np.sqrt(np.mean(err_val**2))) if n_val else None,
            "val_mae": float(np.mean(np.abs(err_val))) if n_val else None,
            "val_rmse_per_motor": {name: float(v) for name, v in zip(self.layout.motor_names, per_motor, strict=True)},
            "architecture": f"{x.shape[1]}-"
            + "-".join(f"{h}tanh" for h in self.training.hidden)
            + f"-{y.shape[1]}linear",
        }
        return self.report

    def predict_values(self, features: np.ndarray, fps: float) -> np.ndarray:
        if self.net is None:
            raise RuntimeError("Zhu et al. baseline used before fit()")
        return self.net.predict(features)

    def _arrays(self) -> dict[str, np.ndarray]:
        out = {"x_mean": self.net.x_mean, "x_scale": self.net.x_scale}
        for i, (W, b) in enumerate(zip(self.net.W, self.net.b, strict=True)):
            out[f"W{i}"], out[f"b{i}"] = W, b
        return out

    def _params(self) -> dict:
        return {
            **self.training.as_dict(),
            "val_fraction": self.val_fraction,
            "include_head_pose": self.include_head_pose,
        }

    @classmethod
    def _restore(cls, params: dict, arrays: dict[str, np.ndarray]) -> "DirectRegression":
        m = cls(**params)
        n = len(m.training.hidden) + 1
        m.net = MLP(
            [arrays[f"W{i}"] for i in range(n)],
            [arrays[f"b{i}"] for i in range(n)],
            arrays["x_mean"],
            arrays["x_scale"],
        )
        return m


PLUGIN = DirectRegression
