"""The order a chunk's commands are held in: a nearest-neighbour chain, so each slew ramp is short.

The head holds a chunk's commands one after the other, each starting from the face the last one left. The servos
slew at their rated speed, so the ramp into a command lasts ``max_i |c_i - p_i| * ramp_i`` seconds, where ``p`` is
the previous command and ``ramp_i`` the seconds motor ``i`` takes over its whole range (range / rated speed).
:func:`chain_order` visits the commands greedily, each time the not yet visited command whose ramp from the current
one is shortest, starting from the rest pose. The set of commands is unchanged; only their order is. Measured
(docs/performance.md, "The dataset's order"): the ramp halves, but the skin's own settling takes most of that
back, 2 % less physics a sample over 18 chunks; ``singingbot dataset`` holds commands as drawn unless asked.
"""

import numpy as np

from singingbot.motor_layout import MotorLayout, default_layout


def ramp_seconds(layout: MotorLayout | None = None) -> np.ndarray:
    """(n_motors,) seconds each motor takes to slew over its whole range at its rated speed (range / speed)."""
    layout = layout or default_layout()
    return np.array([(m.range_deg[1] - m.range_deg[0]) / m.max_speed_deg_s for m in layout.motors], dtype=np.float64)


def ramp_lengths(commands: np.ndarray, start: np.ndarray, ramp: np.ndarray) -> np.ndarray:
    """(N,) seconds of slew ramp into each of ``commands`` (N, n_motors), held in that order from ``start``."""
    path = np.vstack([np.asarray(start, dtype=np.float64)[None], np.asarray(commands, dtype=np.float64)])
    return np.max(np.abs(np.diff(path, axis=0)) * ramp, axis=1)


def chain_order(commands: np.ndarray, start: np.ndarray, ramp: np.ndarray) -> np.ndarray:
    """The greedy nearest-neighbour visiting order of ``commands``: (N,) int64, a permutation of ``range(N)``.

    Parameters
    ----------
    commands : np.ndarray, shape (N, n_motors)
        Normalized commands in [0, 1].
    start : np.ndarray, shape (n_motors,)
        Where the chain starts (the head's rest pose).
    ramp : np.ndarray, shape (n_motors,)
        Seconds each motor takes over its whole range (:func:`ramp_seconds`); the distance between two commands is
        the slew ramp between them, ``max_i |a_i - b_i| * ramp_i``.

    Returns
    -------
    np.ndarray
        ``order`` such that ``commands[order]`` is the visiting order. Deterministic: ties go to the lower index.
    """
    commands = np.asarray(commands, dtype=np.float64)
    n = len(commands)
    scaled = commands * ramp
    left = np.ones(n, dtype=bool)
    order = np.empty(n, dtype=np.int64)
    here = np.asarray(start, dtype=np.float64) * ramp
    for k in range(n):
        dist = np.max(np.abs(scaled - here), axis=1)
        dist[~left] = np.inf
        j = int(np.argmin(dist))
        order[k], left[j], here = j, False, scaled[j]
    return order


ORDERS = ("chain", "generated")


def visiting_order(commands: np.ndarray, order: str = "generated", *, layout: MotorLayout | None = None) -> np.ndarray:
    """The (N,) int64 order a chunk's ``commands`` (N, n_motors) are held in.

    ``order``: ``"chain"`` (:func:`chain_order` from the rest pose of ``layout``, default the default head) or
    ``"generated"`` (as drawn, ``arange(N)``). Raises ValueError for another name.
    """
    if order not in ORDERS:
        raise ValueError(f"order {order!r}: expected one of {', '.join(ORDERS)}")
    if order == "generated":
        return np.arange(len(commands), dtype=np.int64)
    layout = layout or default_layout()
    return chain_order(commands, layout.rest, ramp_seconds(layout))
