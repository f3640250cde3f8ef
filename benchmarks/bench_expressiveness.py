"""How much of the expression space MediaPipe reads on the simulated Hobbs face.

For each probe blendshape (or L/R pair), the robot is posed at the mapping's strongest anchor for it
(``singingbot/data/configs/bs2action.yaml``: rest + the last anchor's delta, L and R together), held for ``--settle``
seconds, rendered at ``--size`` px and read by :class:`singingbot.sources.face_extractor.FaceExtractor`.
Printed per probe: the reading of the target channel(s) at full actuation (L/R averaged), the rest
reading, their difference, the reading at half actuation (the anchor delta x 0.5, to see whether the
response is graded or step-like), and the largest side effects (other key channels that move by more
than 0.1). A summary line lists the targets of the expressiveness work and whether each is met.

One VIDEO-mode extractor reads all poses with timestamps 1 s apart, returning to rest between probes,
as a closed-loop calibration does. MediaPipe's tracker converges over a few frames on an unchanged
image (the very first reading of the neutral face is an outlier: browInnerUp 0.55 on the first frame,
0.40 after four), so the rest pose is read ``--warmup`` times first and every pose is read twice
(the second reading is kept). The first-frame rest reading is printed too.

Usage: ``MUJOCO_GL=egl GLOG_minloglevel=2 python benchmarks/bench_expressiveness.py [--size 256] [--settle 0.5]``
"""

import argparse
import os
import time
from dataclasses import dataclass

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("GLOG_minloglevel", "2")

from singingbot.calibration.targets import CHANNEL_GROUPS, KEY_CHANNELS  # noqa: E402  (side effects: drift of these from rest)
from singingbot.mapping import load_mapping_config  # noqa: E402
from singingbot.sim import SimHobbs  # noqa: E402
from singingbot.sources.face_extractor import FaceExtractor  # noqa: E402
from singingbot.vocabulary import ARKIT_INDEX  # noqa: E402

PROBES: dict[str, tuple[str, ...]] = {
    **CHANNEL_GROUPS,
    "noseSneer": ("noseSneer",),
    "mouthFrown": ("mouthFrownLeft", "mouthFrownRight"),
    "cheekSquint": ("cheekSquintLeft", "cheekSquintRight"),
    "mouthUpperUp": ("mouthUpperUpLeft", "mouthUpperUpRight"),
    "mouthLowerDown": ("mouthLowerDownLeft", "mouthLowerDownRight"),
    "eyeWide": ("eyeWideLeft", "eyeWideRight"),
}
"""Probe name -> mapping functions posed together (their anchors' deltas are summed)."""

TARGETS: dict[str, float] = {
    "jawOpen": 0.6,
    "mouthSmile": 0.7,
    "eyeBlink": 0.7,
    "mouthFunnel": 0.3,
    "mouthStretch": 0.3,
    "browDown": 0.3,
    "browOuterUp": 0.4,
    "noseSneer": 0.2,
}
"""Probe -> minimum rise (full-actuation reading minus rest reading, L/R averaged)."""


@dataclass
class ProbeResult:
    """Readings of one probe; values are MediaPipe blendshape scores in [0, 1]."""

    name: str
    full: float
    half: float
    rest: float
    side: dict[str, float]


class Reader:
    """Poses the sim, renders and reads it with one VIDEO-mode extractor (timestamps 1 s apart)."""

    def __init__(self, sim: SimHobbs, extractor: FaceExtractor, settle_s: float):
        self.sim, self.extractor, self.settle_s = sim, extractor, settle_s
        self.now_ms = 0

    def read(self, command: np.ndarray, repeats: int = 2) -> np.ndarray:
        """ARKit weights (52,) of ``command`` held for ``settle_s``; the last of ``repeats`` readings."""
        self.sim.settle(np.clip(command, 0.0, 1.0), seconds=self.settle_s)
        image = self.sim.get_observation()["image"]
        weights = None
        for _ in range(repeats):
            self.now_ms += 1000
            obs = self.extractor.detect(image, self.now_ms)
            weights = None if obs is None else obs.weights
        if weights is None:
            return np.full(len(ARKIT_INDEX), np.nan)
        return weights


def run(size: int, settle_s: float, warmup: int) -> tuple[list[ProbeResult], np.ndarray, np.ndarray]:
    """Measure every probe; returns (results, converged rest weights, first-frame rest weights)."""
    cfg = load_mapping_config()
    functions = {f.name: f for f in cfg.functions}
    results = []
    with SimHobbs(size=size) as sim, FaceExtractor() as extractor:
        reader = Reader(sim, extractor, settle_s)
        first = reader.read(cfg.rest, repeats=1)
        rest = reader.read(cfg.rest, repeats=warmup)
        for name, funcs in PROBES.items():
            delta = sum(functions[f].function.deltas[-1] for f in funcs)
            inputs = [i for f in funcs for i in functions[f].inputs]
            full = reader.read(cfg.rest + delta)
            reader.read(cfg.rest)
            half = reader.read(cfg.rest + 0.5 * delta)
            reader.read(cfg.rest)

            def mean(w: np.ndarray, names: list[str] = inputs) -> float:
                return float(np.mean([w[ARKIT_INDEX[i]] for i in names]))

            side = {
                k: round(float(full[ARKIT_INDEX[k]] - rest[ARKIT_INDEX[k]]), 2)
                for k in KEY_CHANNELS
                if k not in inputs and abs(full[ARKIT_INDEX[k]] - rest[ARKIT_INDEX[k]]) > 0.1
            }
            results.append(ProbeResult(name, mean(full), mean(half), mean(rest), side))
        assert not sim.warnings(), f"MuJoCo warnings: {sim.warnings()}"
    return results, rest, first


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=256, help="rendered frame size, px")
    parser.add_argument("--settle", type=float, default=0.5, help="seconds of physics per pose")
    parser.add_argument("--warmup", type=int, default=5, help="readings of the rest pose before measuring")
    args = parser.parse_args()
    t0 = time.perf_counter()
    results, rest, first = run(args.size, args.settle, args.warmup)
    print(f"# Hobbs expressiveness as read by MediaPipe ({args.size} px, settle {args.settle} s)")
    show = ("jawOpen", "browInnerUp", "browOuterUpLeft", "eyeBlinkLeft", "eyeSquintLeft")
    print("rest (converged): " + ", ".join(f"{k} {rest[ARKIT_INDEX[k]]:.2f}" for k in show))
    print("rest (1st frame): " + ", ".join(f"{k} {first[ARKIT_INDEX[k]]:.2f}" for k in show))
    print(f"| {'probe':14s} | full | half | rest | rise | target | largest side effects (> 0.1) |")
    print(f"|{'-' * 16}|------|------|------|------|--------|------|")
    met = []
    for r in results:
        rise = r.full - r.rest
        target = TARGETS.get(r.name)
        mark = "" if target is None else f">={target:.1f} {'ok' if rise >= target else 'NO'}"
        if target is not None:
            met.append(rise >= target)
        side = ", ".join(f"{k} {v:+.2f}" for k, v in sorted(r.side.items(), key=lambda kv: -abs(kv[1]))[:4])
        print(
            f"| {r.name:14s} | {r.full:.2f} | {r.half:.2f} | {r.rest:.2f} | {rise:+.2f} | {mark:8s} | {side or '-'} |"
        )
    n_side = sum(len(r.side) for r in results)
    print(f"targets met: {sum(met)}/{len(met)}; side effects > 0.1: {n_side}; {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
