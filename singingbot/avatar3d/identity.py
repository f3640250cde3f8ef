"""A face identity from ICT's PCA identity modes, chosen by an integer (``--identity K``).

``K = 0`` is ICT's generic neutral face. ``K`` in ``1..MAX_IDENTITY`` draws one coefficient per mode from
a normal distribution (standard deviation :data:`IDENTITY_SPREAD`, clipped to +-2 of it), seeded by ``K``,
so the same ``K`` is always the same person.
"""

from __future__ import annotations

import numpy as np

from singingbot.errors import SingingBotError

MAX_IDENTITY = 999
IDENTITY_SPREAD = 1.0
"""Standard deviation of the coefficients: ICT's mode files are the mean face plus one mode unit."""


class IdentityError(SingingBotError):
    """An identity index outside ``0..MAX_IDENTITY``."""


def identity_coefficients(identity: int, n_modes: int) -> np.ndarray:
    """Coefficients of the identity modes for ``identity``, shape (n_modes,) float32 (zeros for 0).

    Raises
    ------
    IdentityError
        ``identity`` is not an integer in ``0..MAX_IDENTITY``.
    """
    if isinstance(identity, bool) or not isinstance(identity, (int, np.integer)) or not 0 <= identity <= MAX_IDENTITY:
        raise IdentityError(
            f"--identity: expected an integer in 0..{MAX_IDENTITY} (0 = ICT's generic face), got {identity!r}"
        )
    if identity == 0 or n_modes == 0:
        return np.zeros(n_modes, dtype=np.float32)
    rng = np.random.default_rng([int(identity), 12])
    return np.clip(rng.normal(0.0, IDENTITY_SPREAD, n_modes), -2 * IDENTITY_SPREAD, 2 * IDENTITY_SPREAD).astype(
        np.float32
    )
