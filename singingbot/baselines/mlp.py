"""A small numpy multilayer perceptron (tanh hidden layers, linear output), trained with Adam on MSE.

Deterministic given a seed (initialization, validation split, mini-batch order). No framework dependency.
"""

from dataclasses import asdict, dataclass, field

import numpy as np


@dataclass
class MLP:
    """Fully connected regressor ``x -> y``; weights ``W[i]`` (fan_in, fan_out), biases ``b[i]`` (fan_out,)."""

    W: list[np.ndarray]
    b: list[np.ndarray]
    x_mean: np.ndarray
    x_scale: np.ndarray
    history: list[tuple[float, float]] = field(default_factory=list)

    @classmethod
    def init(cls, sizes: list[int], rng: np.random.Generator, x_mean: np.ndarray, x_scale: np.ndarray) -> "MLP":
        """Glorot-uniform weights, zero biases, for layer sizes ``[in, hidden..., out]``."""
        W, b = [], []
        for fan_in, fan_out in zip(sizes[:-1], sizes[1:], strict=True):
            lim = np.sqrt(6.0 / (fan_in + fan_out))
            W.append(rng.uniform(-lim, lim, size=(fan_in, fan_out)))
            b.append(np.zeros(fan_out))
        return cls(W, b, x_mean, x_scale)

    def _forward(self, x: np.ndarray) -> list[np.ndarray]:
        acts = [(x - self.x_mean) / self.x_scale]
        for i, (W, b) in enumerate(zip(self.W, self.b, strict=True)):
            z = acts[-1] @ W + b
            acts.append(np.tanh(z) if i < len(self.W) - 1 else z)
        return acts

    def predict(self, x: np.ndarray) -> np.ndarray:
        """Outputs (N, out) for inputs (N, in) in the original (unstandardized) units."""
        return self._forward(np.asarray(x, dtype=np.float64))[-1]

    def _grads(self, x: np.ndarray, y: np.ndarray, weight_decay: float) -> tuple[list, list, float]:
        acts = self._forward(x)
        n = len(x)
        delta = 2.0 * (acts[-1] - y) / (n * y.shape[1])  # d mean-squared-error / d output
        loss = float(np.mean((acts[-1] - y) ** 2))
        gW, gb = [None] * len(self.W), [None] * len(self.W)
        for i in range(len(self.W) - 1, -1, -1):
            gW[i] = acts[i].T @ delta + weight_decay * self.W[i]
            gb[i] = delta.sum(axis=0)
            if i > 0:
                delta = (delta @ self.W[i].T) * (1.0 - acts[i] ** 2)
        return gW, gb, loss


@dataclass(frozen=True, kw_only=True)
class TrainingSettings:
    """How :func:`train_mlp` trains: layer widths, Adam step ``lr``, L2 ``weight_decay``, early-stopping ``patience``.

    ``epochs`` is the most epochs run; ``seed`` fixes initialization and mini-batch order.
    """

    hidden: tuple[int, ...] = (128, 128)
    epochs: int = 300
    batch_size: int = 128
    lr: float = 1e-3
    weight_decay: float = 1e-5
    patience: int = 25
    seed: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "hidden", tuple(int(h) for h in self.hidden))
        for name in ("epochs", "batch_size", "patience", "seed"):
            object.__setattr__(self, name, int(getattr(self, name)))
        object.__setattr__(self, "lr", float(self.lr))
        object.__setattr__(self, "weight_decay", float(self.weight_decay))

    def as_dict(self) -> dict:
        """JSON-ready fields (``hidden`` as a list)."""
        return {**asdict(self), "hidden": list(self.hidden)}


def train_mlp(
    x_train: np.ndarray,
    y_train: np.ndarray,
    x_val: np.ndarray,
    y_val: np.ndarray,
    *,
    settings: TrainingSettings | None = None,
) -> tuple[MLP, int]:
    """Adam on MSE with early stopping on validation MSE; returns (best model, best epoch).

    Inputs are standardized with the training mean and standard deviation (constant columns get scale 1).
    ``history`` holds (train MSE, validation MSE) per epoch. ``settings`` default: :class:`TrainingSettings()`.
    """
    cfg = settings or TrainingSettings()
    hidden, epochs, batch_size, lr = cfg.hidden, cfg.epochs, cfg.batch_size, cfg.lr
    weight_decay, patience = cfg.weight_decay, cfg.patience
    rng = np.random.default_rng(cfg.seed)
    mean = x_train.mean(axis=0)
    scale = x_train.std(axis=0)
    scale[scale < 1e-8] = 1.0
    net = MLP.init([x_train.shape[1], *hidden, y_train.shape[1]], rng, mean, scale)
    params = net.W + net.b
    m1 = [np.zeros_like(p) for p in params]
    m2 = [np.zeros_like(p) for p in params]
    beta1, beta2, eps, step = 0.9, 0.999, 1e-8, 0
    best = (np.inf, [p.copy() for p in params], 0)
    n = len(x_train)
    for epoch in range(1, epochs + 1):
        order = rng.permutation(n)
        losses = []
        for start in range(0, n, batch_size):
            idx = order[start : start + batch_size]
            gW, gb, loss = net._grads(x_train[idx], y_train[idx], weight_decay)
            losses.append(loss * len(idx))
            step += 1
            for k, (p, g) in enumerate(zip(params, gW + gb, strict=True)):
                m1[k] = beta1 * m1[k] + (1 - beta1) * g
                m2[k] = beta2 * m2[k] + (1 - beta2) * g * g
                p -= lr * (m1[k] / (1 - beta1**step)) / (np.sqrt(m2[k] / (1 - beta2**step)) + eps)
        val = float(np.mean((net.predict(x_val) - y_val) ** 2)) if len(x_val) else float(sum(losses) / n)
        net.history.append((float(sum(losses) / n), val))
        if val < best[0] - 1e-12:
            best = (val, [p.copy() for p in params], epoch)
        elif epoch - best[2] >= patience:
            break
    k = len(net.W)
    for i, p in enumerate(best[1]):
        (net.W if i < k else net.b)[i % k][...] = p
    return net, best[2]
