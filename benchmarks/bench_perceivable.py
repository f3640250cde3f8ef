"""What MediaPipe's blendshape model can read at all: the ceiling for any face, sim or real.

MediaPipe computes the 52 blendshapes from 146 face landmarks alone
(:mod:`singingbot.sources.blendshape_head`). Starting from the landmarks MediaPipe finds on the
simulated head at rest, this script moves those landmarks freely (projected finite-difference
gradient ascent, every landmark kept within ``--max-move`` x face width of its rest position, the
irises fixed) to maximize each key channel (L/R pairs averaged), and prints the highest reading
found. No skin, servo or renderer is involved: a channel that stays low here cannot be reached by
moving a face, only by a different perceiver. It is an optimizer's lower bound on the ceiling, not
a proof, but a channel that stays near 0 under free landmark motion of 15 % of the face width is out of
reach for any face that still looks like one.

Usage: ``MUJOCO_GL=egl python benchmarks/bench_perceivable.py [--max-move 0.05 0.15] [--steps 80]``
"""

import argparse
import os
import time

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

from singingbot.calibration.targets import KEY_CHANNELS  # noqa: E402
from singingbot.mapping import load_mapping_config  # noqa: E402
from singingbot.sim import SimHobbs  # noqa: E402
from singingbot.sources.blendshape_head import LANDMARK_SUBSET, BlendshapeHead, subset_pixels  # noqa: E402
from singingbot.sources.face_extractor import FaceExtractor  # noqa: E402
from singingbot.vocabulary import ARKIT_INDEX  # noqa: E402

CHANNELS: dict[str, tuple[str, ...]] = {}
for _name in KEY_CHANNELS:  # L/R pairs under their stem
    _stem = _name.removesuffix("Left").removesuffix("Right")
    CHANNELS[_stem] = (*CHANNELS.get(_stem, ()), _name)
SIZE = 256
IRISES = [LANDMARK_SUBSET.index(i) for i in range(468, 478)]


def rest_landmarks() -> np.ndarray:
    """Subset landmarks (146, 2) px that MediaPipe finds on the rest face (5th reading of one image)."""
    with SimHobbs(size=SIZE) as sim, FaceExtractor() as extractor:
        sim.settle(load_mapping_config().rest, seconds=0.5)
        image = sim.get_observation()["image"]
        for k in range(5):
            obs = extractor.detect(image, 1000 * k)
    if obs is None:
        raise SystemExit("no face found on the rest render")
    return subset_pixels(obs.landmarks, SIZE, SIZE)


def ascend(head: BlendshapeHead, p0: np.ndarray, columns: list[int], radius: float, steps: int) -> float:
    """Maximize the mean of ``columns`` with every landmark within ``radius`` px of ``p0``; the best reading."""

    def score(p: np.ndarray) -> float:
        return float(head(p)[columns].mean())

    p, h, best = p0.copy(), 0.05, score(p0)
    for _ in range(steps):
        base = score(p)
        grad = np.zeros_like(p)
        for i in range(len(p)):
            for d in range(2):
                q = p.copy()
                q[i, d] += h
                grad[i, d] = (score(q) - base) / h
        grad[IRISES] = 0.0
        if not np.any(grad):
            break
        p = p + 0.5 * grad / np.abs(grad).max()
        move = p - p0
        norm = np.linalg.norm(move, axis=1, keepdims=True)
        p = p0 + move * np.minimum(1.0, radius / np.maximum(norm, 1e-12))
        best = max(best, score(p))
        if best > 0.99:
            break
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-move", type=float, nargs="+", default=[0.05, 0.15], help="fractions of face width")
    parser.add_argument("--steps", type=int, default=80)
    args = parser.parse_args()
    head = BlendshapeHead()
    p0 = rest_landmarks()
    width = float(np.linalg.norm(p0[LANDMARK_SUBSET.index(454)] - p0[LANDMARK_SUBSET.index(234)]))
    rest = head(p0)
    print(f"face width {width:.1f} px at {SIZE} px; highest reading under free landmark motion:")
    print("| channel | rest | " + " | ".join(f"moves <= {m:.0%} of face width" for m in args.max_move) + " |")
    print("|---|---|" + "---|" * len(args.max_move))
    t0 = time.perf_counter()
    for name, inputs in CHANNELS.items():
        columns = [ARKIT_INDEX[i] for i in inputs]
        cells = [f"{ascend(head, p0, columns, m * width, args.steps):.2f}" for m in args.max_move]
        print(f"| {name} | {float(rest[columns].mean()):.2f} | " + " | ".join(cells) + " |")
    print(f"({time.perf_counter() - t0:.1f} s)")


if __name__ == "__main__":
    main()
