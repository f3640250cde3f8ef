"""Dataset samples: IMAGE running mode vs re-opening the VIDEO-mode extractor per sample, on the same images.

Usage: MUJOCO_GL=egl python benchmarks/bench_dataset.py [--n 200] [--size 256] [--settle 0.5 | --settle still]

For ``--n`` random commands (the dataset's own ``chunk_commands``) the head is settled and rendered once, and
the one image is read by both methods, so any difference is the extractor's. Prints detection counts, the
largest and mean |difference| of the 52 weights and of the head pose, seconds per sample of each stage
(settle, render, read by each method) and the machine's load. ``--settle still`` holds each command as
``singingbot dataset`` does by default (until the face is still) and also prints the physics seconds held and
the physics steps' cost. Nothing is asserted.
"""

import argparse
import os
import sys
import time

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

from singingbot.dataset.collect import chunk_commands  # noqa: E402
from singingbot.dataset.rig import IndependentFrames  # noqa: E402
from singingbot.native_logs import silence_native_stderr  # noqa: E402
from singingbot.sim import SimHobbs  # noqa: E402
from singingbot.sources.face_extractor import FaceExtractor, FaceExtractorOptions  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=200)
    parser.add_argument("--size", type=int, default=256)
    parser.add_argument("--settle", default="0.5", help='seconds, or "still" (the dataset default)')
    args = parser.parse_args()
    still = args.settle == "still"
    commands = chunk_commands(0, 0, args.n)
    held = 0.0
    busy = {"settle": 0.0, "render": 0.0, "reopen": 0.0, "image": 0.0}
    found = {"reopen": [], "image": []}
    with silence_native_stderr():
        reopen = IndependentFrames(FaceExtractor().open())
        image = FaceExtractor(options=FaceExtractorOptions(running_mode="image")).open()
    with SimHobbs(size=args.size) as sim:
        timestep = float(sim.model.opt.timestep)
        for i, cmd in enumerate(commands):
            t0 = time.perf_counter()
            if still:
                held += sim.settle_until_still(cmd)
            else:
                sim.settle(cmd, seconds=float(args.settle))
                held += float(args.settle)
            t1 = time.perf_counter()
            rgb = sim.render()
            t2 = time.perf_counter()
            a = reopen.detect(rgb, 1000 * (i + 1))
            t3 = time.perf_counter()
            b = image.detect(rgb)
            t4 = time.perf_counter()
            busy["settle"] += t1 - t0
            busy["render"] += t2 - t1
            busy["reopen"] += t3 - t2
            busy["image"] += t4 - t3
            found["reopen"].append(a)
            found["image"].append(b)
    reopen.close()
    with silence_native_stderr():
        image.close()
    both = [(a, b) for a, b in zip(found["reopen"], found["image"], strict=True) if a is not None and b is not None]
    dw = np.array([np.abs(a.weights - b.weights) for a, b in both])
    dp = np.array([np.abs(a.head_pose - b.head_pose) for a, b in both])
    dc = np.array([abs(a.confidence - b.confidence) for a, b in both])
    n_a = sum(x is not None for x in found["reopen"])
    n_b = sum(x is not None for x in found["image"])
    per = {k: 1000 * v / args.n for k, v in busy.items()}
    steps = held / timestep
    print(
        f"bench_dataset: {args.n} samples at {args.size} px, settle {args.settle}, {os.cpu_count()} CPUs; physics "
        f"held {held / args.n:.3f} s a sample ({steps / args.n:.0f} steps, {1000 * busy['settle'] / max(steps, 1):.2f} ms a step)"
    )
    print(f"  faces found: re-open {n_a}, IMAGE mode {n_b}, both {len(both)}")
    if both:
        print(
            f"  |IMAGE - re-open| over {len(both)} samples: weights max {dw.max():.2e} mean {dw.mean():.2e}; "
            f"head pose max {dp.max():.2e} rad; confidence max {dc.max():.2e}"
        )
    print(
        f"  ms per sample: settle {per['settle']:.1f}, render {per['render']:.1f}, read re-open {per['reopen']:.1f}, "
        f"read IMAGE {per['image']:.1f} (re-open / IMAGE = {per['reopen'] / max(per['image'], 1e-9):.1f}x); "
        f"load average {os.getloadavg()[0]:.1f}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
