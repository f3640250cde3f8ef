"""One blendshape's piecewise-linear contribution to the motors (the paper's Eq. 3)."""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PiecewiseLinear:
    """``Psi_j``: intensity beta in [0, 1] -> motor command offsets, shape (M,).

    Defined by anchors ``(intensities[k], deltas[k])`` plus the implicit anchor ``(0, 0)``: zero
    intensity contributes nothing. Between anchors it is linear (slope ``w_k``, intercept ``c_k``
    on ``[tau_k, tau_k+1)``); beyond the last anchor it holds the last anchor's offsets.

    Attributes
    ----------
    intensities : np.ndarray, shape (K,)
        Strictly increasing anchor intensities in (0, 1].
    deltas : np.ndarray, shape (K, M)
        Motor offsets from the rest pose at each anchor (anchor pose minus rest).
    """

    intensities: np.ndarray
    deltas: np.ndarray

    @property
    def knots(self) -> np.ndarray:
        """Anchor intensities with the implicit 0 first, shape (K + 1,)."""
        return np.concatenate([[0.0], self.intensities])

    @property
    def knot_deltas(self) -> np.ndarray:
        """Offsets at :attr:`knots`, shape (K + 1, M); the first row is 0."""
        return np.vstack([np.zeros((1, self.deltas.shape[1])), self.deltas])

    def segments(self) -> tuple[np.ndarray, np.ndarray]:
        """Slopes ``w`` and intercepts ``c``, each shape (K, M): ``delta = w_k * beta + c_k`` on segment k."""
        tau, d = self.knots, self.knot_deltas
        w = np.diff(d, axis=0) / np.diff(tau)[:, None]
        c = d[:-1] - w * tau[:-1, None]
        return w, c

    def basis(self, beta: np.ndarray) -> np.ndarray:
        """Interpolation weights on the K + 1 knots, shape (T, K + 1); ``basis @ knot_deltas`` evaluates."""
        tau = self.knots
        b = np.clip(np.asarray(beta, dtype=np.float64), 0.0, tau[-1])
        seg = np.clip(np.searchsorted(tau, b, side="right") - 1, 0, len(tau) - 2)
        frac = (b - tau[seg]) / (tau[seg + 1] - tau[seg])
        out = np.zeros((len(b), len(tau)))
        rows = np.arange(len(b))
        out[rows, seg] = 1.0 - frac
        out[rows, seg + 1] = frac
        return out

    def __call__(self, beta: np.ndarray) -> np.ndarray:
        """Offsets for each intensity, shape (T, M)."""
        return self.basis(beta) @ self.knot_deltas
