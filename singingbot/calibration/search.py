"""Search one anchor's pose: derivative-free, bounded, on a budget (compass / coordinate search)."""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from singingbot.calibration.perception import Perception, Reading
from singingbot.calibration.targets import KEY_CHANNELS, AnchorTarget
from singingbot.vocabulary import ARKIT_INDEX

NO_FACE_COST = 10.0
SIDE_EFFECT_WEIGHT = 0.5
STAY_WEIGHT = 0.02
_KEY_COLUMNS = np.array([ARKIT_INDEX[n] for n in KEY_CHANNELS])


@dataclass(frozen=True)
class Evaluation:
    """The perceived face for one pose and what it scores against the target."""

    command: np.ndarray
    achieved: float
    side_effect: float
    cost: float
    reading: Reading | None


def side_channels(target: AnchorTarget) -> np.ndarray:
    """Key channels other than the target's inputs (their drift from rest is penalized)."""
    return np.array([c for c in _KEY_COLUMNS if c not in set(target.input_columns.tolist())])


def evaluate(perception: Perception, target: AnchorTarget, command: np.ndarray, rest_weights: np.ndarray) -> Evaluation:
    """Pose the face, read it, score it.

    ``cost = (achieved - intensity)^2 + 0.5 * sum((side - side_at_rest)^2)``, where ``achieved``
    is the mean reading of the target's inputs and ``side`` the other key channels; a pose in which
    no face is found costs 10. The reported side effect is the largest ``|side - side_at_rest|``.
    """
    reading = perception.observe(command)
    if reading is None:
        return Evaluation(command, float("nan"), float("nan"), NO_FACE_COST, None)
    achieved = float(reading.weights[target.input_columns].mean())
    side = side_channels(target)
    drift = np.abs(reading.weights[side] - rest_weights[side]) if len(side) else np.zeros(1)
    cost = (achieved - target.intensity) ** 2 + SIDE_EFFECT_WEIGHT * float(np.sum(drift**2))
    return Evaluation(command, achieved, float(drift.max()), cost, reading)


def search_anchor(
    perception: Perception, target: AnchorTarget, rest_weights: np.ndarray, budget: int = 40
) -> tuple[Evaluation, Evaluation]:
    """Find the pose of ``target.motors`` (others held at the start pose) that reads as the target.

    Parameters
    ----------
    perception : Perception
    target : AnchorTarget
    rest_weights : np.ndarray, shape (52,)
        The reading of the rest pose (side effects are measured from it).
    budget : int
        Most face readings to spend, the start pose included.

    Returns
    -------
    (before, after) : the start pose's evaluation and the best one found (never worse than before by
    the search's objective: the evaluation cost plus ``0.02 * |pose - start pose|^2``).
    """
    before = evaluate(perception, target, target.start, rest_weights)
    best = before
    evaluations = 1
    cache: dict[bytes, float] = {}

    x0 = target.start[target.motors]
    best_total = before.cost

    def cost(x: np.ndarray) -> float:
        # A small pull toward the hand-made pose keeps motors that do not help where they were.
        nonlocal best, best_total, evaluations
        x = np.clip(x, 0.0, 1.0)
        command = target.start.copy()
        command[target.motors] = x
        key = np.round(command, 4).tobytes()
        if key in cache:
            return cache[key]
        if evaluations >= budget:
            return best_total + 1.0  # out of budget: steer the optimizer nowhere new
        evaluations += 1
        ev = evaluate(perception, target, command, rest_weights)
        total = ev.cost + STAY_WEIGHT * float(np.sum((x - x0) ** 2))
        if total < best_total:
            best, best_total = ev, total
        cache[key] = total
        return total

    if len(target.motors) and before.cost > 1e-6:
        compass_search(cost, x0, budget=budget - 1)
    return before, best


def compass_search(
    cost: Callable[[np.ndarray], float], x0: np.ndarray, budget: int, step: float = 0.25, min_step: float = 0.01
) -> tuple[np.ndarray, float]:
    """Bounded coordinate search on [0, 1]^n.

    Tries ``x +- step`` along each coordinate, keeps any improvement (and doubles the step along a
    direction that keeps improving), halves the step when a full sweep finds nothing, and stops at
    ``min_step`` or after ``budget`` calls of ``cost``. Deterministic; suited to a handful of
    motors and an expensive, noise-free objective.

    Returns
    -------
    (best x, its cost)
    """
    x = np.clip(np.asarray(x0, dtype=np.float64), 0.0, 1.0)
    fx = cost(x)
    calls = 1
    while step >= min_step and calls < budget:
        improved = False
        for i in range(len(x)):
            for sign in (1.0, -1.0):
                stride = step
                while calls < budget:
                    y = x.copy()
                    y[i] = np.clip(x[i] + sign * stride, 0.0, 1.0)
                    if y[i] == x[i]:
                        break
                    fy = cost(y)
                    calls += 1
                    if fy >= fx:
                        break
                    x, fx, improved = y, fy, True
                    stride *= 2
        if not improved:
            step /= 2
    return x, fx
