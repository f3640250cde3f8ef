"""Search one anchor's pose: derivative-free, bounded, on a budget (compass / coordinate search)."""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from singingbot.calibration.perception import Perception, Reading
from singingbot.calibration.targets import KEY_CHANNELS, AnchorTarget
from singingbot.motor_layout import default_layout
from singingbot.vocabulary import ARKIT_INDEX

NO_FACE_COST = 10.0
SIDE_EFFECT_WEIGHT = 0.5
STAY_WEIGHT = 0.002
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


def score_pose(
    perception: Perception, target: AnchorTarget, command: np.ndarray, rest_weights: np.ndarray
) -> Evaluation:
    """Pose the face, read it, score it.

    ``cost = mean((input - intensity)^2) + 0.5 * sum((side - side_at_rest)^2)`` over the target's
    inputs (both sides of a pair must read the intensity, not just their mean) and the other key
    channels; a pose in which no face is found costs 10. ``achieved`` (reported) is the inputs' mean
    reading, the side effect the largest ``|side - side_at_rest|``.
    """
    reading = perception.observe(command)
    if reading is None:
        return Evaluation(command, float("nan"), float("nan"), NO_FACE_COST, None)
    achieved = float(reading.weights[target.input_columns].mean())
    side = side_channels(target)
    drift = np.abs(reading.weights[side] - rest_weights[side]) if len(side) else np.zeros(1)
    miss = float(np.mean((reading.weights[target.input_columns] - target.intensity) ** 2))
    cost = miss + SIDE_EFFECT_WEIGHT * float(np.sum(drift**2))
    return Evaluation(command, achieved, float(drift.max()), cost, reading)


def is_symmetric(target: AnchorTarget) -> bool:
    """A Left/Right pair posed together, or a midline channel (``jawOpen``, ``mouthFunnel``, ``browInnerUp``)."""
    return len(target.functions) == 2 or not target.functions[0].endswith(("Left", "Right"))


def mirrored_groups(target: AnchorTarget) -> list[np.ndarray]:
    """Positions in ``target.motors`` that move together: a symmetric target ties ``x_l`` to ``x_r``.

    A one-sided function (``mouthSmileLeft`` calibrated alone) moves each motor on its own.
    """
    names = [default_layout().motor_names[m] for m in target.motors]
    tie = is_symmetric(target)
    groups: dict[str, list[int]] = {}
    for i, name in enumerate(names):
        key = name[:-2] if tie and name.endswith(("_l", "_r")) else name
        groups.setdefault(key, []).append(i)
    return [np.array(g) for g in groups.values()]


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
    the search's objective: the evaluation cost plus ``0.002 * |pose - search origin|^2``, a
    tie-breaker; the origin is the start pose or the better of ``target.alternatives``).
    """
    before = score_pose(perception, target, target.start, rest_weights)
    best = before
    evaluations = 1
    cache: dict[bytes, float] = {}

    # A lower anchor whose hand-made pose reads nothing (a flat start: every compass step reads nothing
    # too) may start instead from the strongest anchor's pose scaled down to its intensity.
    origin = target.start
    for alternative in target.alternatives:
        if evaluations >= budget - 1 or before.cost <= 1e-6:
            break
        ev = score_pose(perception, target, alternative, rest_weights)
        evaluations += 1
        if ev.cost < best.cost:
            best, origin = ev, alternative

    # Search offsets from the start pose, one per mirrored group (a symmetric pair moves its left
    # and right motors together), bounded so every motor stays in [0, 1].
    start = origin[target.motors]
    # The motors the anchor moves most are tried first: on a budget the compass search may not get
    # round to the last coordinate at a given step size.
    groups = mirrored_groups(target)
    if target.rest is not None:
        travel = np.abs(origin[target.motors] - target.rest[target.motors])
        groups = sorted(groups, key=lambda g: -float(travel[g].max()))
    lower = np.array([-start[g].min() for g in groups])
    upper = np.array([1.0 - start[g].max() for g in groups])
    best_total = best.cost

    def cost(offsets: np.ndarray) -> float:
        # A small pull toward the hand-made pose keeps motors that do not help where they were.
        nonlocal best, best_total, evaluations
        x = start.copy()
        for g, d in zip(groups, offsets, strict=True):
            x[g] = np.clip(start[g] + d, 0.0, 1.0)
        command = origin.copy()
        command[target.motors] = x
        key = np.round(command, 4).tobytes()
        if key in cache:
            return cache[key]
        if evaluations >= budget:
            return best_total + 1.0  # out of budget: steer the optimizer nowhere new
        evaluations += 1
        ev = score_pose(perception, target, command, rest_weights)
        total = ev.cost + STAY_WEIGHT * float(np.sum((x - start) ** 2))
        if total < best_total:
            best, best_total = ev, total
        cache[key] = total
        return total

    if len(target.motors) and best.cost > 1e-6:
        compass_search(cost, np.zeros(len(groups)), budget=budget - 1, lower=lower, upper=upper)
    return before, best


def compass_search(
    cost: Callable[[np.ndarray], float],
    x0: np.ndarray,
    budget: int,
    *,
    step: float = 0.25,
    min_step: float = 0.01,
    lower: np.ndarray | None = None,
    upper: np.ndarray | None = None,
) -> tuple[np.ndarray, float]:
    """Bounded coordinate search in the box [lower, upper] (default [0, 1]^n).

    Tries ``x +- step`` along each coordinate, keeps any improvement (and doubles the step along a
    direction that keeps improving), halves the step when a full sweep finds nothing, and stops at
    ``min_step`` or after ``budget`` calls of ``cost``. Deterministic; suited to a handful of
    motors and an expensive, noise-free objective.

    Returns
    -------
    (best x, its cost)
    """
    lower = np.zeros(len(x0)) if lower is None else np.asarray(lower, dtype=np.float64)
    upper = np.ones(len(x0)) if upper is None else np.asarray(upper, dtype=np.float64)
    x = np.clip(np.asarray(x0, dtype=np.float64), lower, upper)
    fx = cost(x)
    calls = 1
    while step >= min_step and calls < budget:
        improved = False
        for i in range(len(x)):
            for sign in (1.0, -1.0):
                stride = step
                while calls < budget:
                    y = x.copy()
                    y[i] = np.clip(x[i] + sign * stride, lower[i], upper[i])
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
