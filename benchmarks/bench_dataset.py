"""Dataset samples: IMAGE running mode vs re-opening the VIDEO-mode extractor per sample, on the same images.

Usage: MUJOCO_GL=egl python benchmarks/bench_dataset.py [--n 200] [--size 256] [--settle 0.5 | --settle still]
       MUJOCO_GL=egl python benchmarks/bench_dataset.py --orders generated chain [--n 100] [--repeat 2]
       MUJOCO_GL=egl python benchmarks/bench_dataset.py --cli --orders generated chain [--n 200] [--workers 2]
       MUJOCO_GL=egl python benchmarks/bench_dataset.py --orders generated chain --n 100 --held-only 2 3 4 5

For ``--n`` random commands (the dataset's own ``chunk_commands``) the head is settled and rendered once, and
the one image is read by both methods, so any difference is the extractor's. Prints detection counts, the
largest and mean |difference| of the 52 weights and of the head pose, seconds per sample of each stage
(settle, render, read by each method) and the machine's load. ``--settle still`` holds each command as
``singingbot dataset`` does by default (until the face is still) and also prints the physics seconds held and
the physics steps' cost. Nothing is asserted.

``--orders`` holds one chunk's commands (``chunk_commands(0, --chunk, n)``) in each named order
(:func:`singingbot.dataset.order.visiting_order`), as ``singingbot dataset`` does (until still, render, IMAGE-mode
read), the orders interleaved in one process for ``--repeat`` rounds, and prints per order: the physics held a
sample, split into the slew ramp (whole frames until every set-point reached its command) and the wait after it
for the skin to be still, then the wall ms a sample of the hold, the render and the read, with the machine
reference (``machine_speed.py``) before each round. ``--cli`` instead runs the whole command
``singingbot dataset --n N --workers W --order O`` for each order, interleaved, and prints its wall time.
``--held-only CHUNK ...`` prints only the physics held a sample (deterministic: whole frames), chunk by chunk.
"""

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

sys.path.insert(0, str(Path(__file__).resolve().parent))
from machine_speed import describe, machine_speed  # noqa: E402

from singingbot.dataset.collect import chunk_commands  # noqa: E402
from singingbot.dataset.order import ramp_lengths, ramp_seconds, visiting_order  # noqa: E402
from singingbot.dataset.pairs import load_pairs  # noqa: E402
from singingbot.dataset.rig import IndependentFrames  # noqa: E402
from singingbot.motor_layout import default_layout  # noqa: E402
from singingbot.native_logs import silence_native_stderr  # noqa: E402
from singingbot.sim import SimHobbs  # noqa: E402
from singingbot.sources.face_extractor import FaceExtractor, FaceExtractorOptions  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=200)
    parser.add_argument("--size", type=int, default=256)
    parser.add_argument("--settle", default="0.5", help='seconds, or "still" (the dataset default)')
    parser.add_argument("--orders", nargs="+", choices=("generated", "chain"), help="compare holding orders")
    parser.add_argument("--repeat", type=int, default=2, help="--orders: interleaved rounds")
    parser.add_argument("--chunk", type=int, default=0, help="--orders: the chunk index (seed 0)")
    parser.add_argument(
        "--held-only", type=int, nargs="+", metavar="CHUNK", help="--orders: physics held only, over these chunks"
    )
    parser.add_argument("--cli", action="store_true", help="--orders: time the whole `singingbot dataset` command")
    parser.add_argument("--workers", type=int, default=2, help="--cli: worker processes")
    args = parser.parse_args()
    if args.orders and args.cli:
        return compare_cli(args.orders, n=args.n, workers=args.workers, size=args.size, repeat=args.repeat)
    if args.orders and args.held_only:
        return compare_held(args.orders, chunks=args.held_only, n=args.n)
    if args.orders:
        return compare_orders(args.orders, n=args.n, size=args.size, repeat=args.repeat, chunk=args.chunk)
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


def _hold_read(sim: SimHobbs, image: FaceExtractor, commands: np.ndarray) -> dict[str, float]:
    """Hold, render and read ``commands`` in a chain from the sim's reset state; seconds summed over samples."""
    sim.reset()
    out = {"held": 0.0, "settle": 0.0, "render": 0.0, "read": 0.0, "faces": 0, "cpu": 0.0}
    for cmd in commands:
        t0, c0 = time.perf_counter(), time.process_time()
        out["held"] += sim.settle_until_still(cmd)
        t1, c1 = time.perf_counter(), time.process_time()
        rgb = sim.render()
        t2 = time.perf_counter()
        out["faces"] += image.detect(rgb) is not None
        t3 = time.perf_counter()
        out["settle"] += t1 - t0
        out["render"] += t2 - t1
        out["read"] += t3 - t2
        out["cpu"] += c1 - c0
    return out


def compare_orders(orders: list[str], *, n: int, size: int, repeat: int, chunk: int = 0) -> int:
    """Interleaved in one process: each order's hold (ramp + skin), render and read of the same commands."""
    commands = chunk_commands(0, chunk, n)
    rest, ramp = default_layout().rest, ramp_seconds()
    runs: dict[str, list[dict[str, float]]] = {o: [] for o in orders}
    with silence_native_stderr():
        image = FaceExtractor(options=FaceExtractorOptions(running_mode="image")).open()
    with SimHobbs(size=size) as sim:
        for r in range(repeat):
            print(f"round {r + 1}: {describe(machine_speed())}", flush=True)
            for o in orders:
                runs[o].append(_hold_read(sim, image, commands[visiting_order(commands, o)]))
    with silence_native_stderr():
        image.close()
    print(f"bench_dataset --orders: chunk {chunk} (seed 0), {n} commands at {size} px, {repeat} interleaved rounds")
    for o in orders:
        held_commands = commands[visiting_order(commands, o)]
        ramp_frames = np.ceil(ramp_lengths(held_commands, rest, ramp) * sim.fps - 1e-9) / sim.fps
        held = runs[o][0]["held"] / n
        ms = {k: [1000 * run[k] / n for run in runs[o]] for k in ("settle", "render", "read")}
        med = {k: statistics.median(v) for k, v in ms.items()}
        print(
            f"  {o:9s} held {held:.3f} s a sample = ramp {ramp_frames.mean():.3f} s + skin still after it "
            f"{held - ramp_frames.mean():.3f} s; faces {runs[o][0]['faces']}/{n}"
        )
        print(
            f"            ms a sample (median of rounds): hold {med['settle']:.1f} "
            f"({', '.join(f'{x:.1f}' for x in ms['settle'])}), render {med['render']:.1f}, read {med['read']:.1f}; "
            f"total {sum(med.values()):.1f}; hold process CPU "
            f"{statistics.median(1000 * run['cpu'] / n for run in runs[o]):.1f}"
        )
    print(f"  load average {os.getloadavg()[0]:.1f}")
    return 0


def compare_held(orders: list[str], *, chunks: list[int], n: int) -> int:
    """The physics held a sample (until still; no render, no read) of each chunk in each order, seed 0."""
    held: dict[str, list[float]] = {o: [] for o in orders}
    with SimHobbs(render=False) as sim:
        for chunk in chunks:
            commands = chunk_commands(0, chunk, n)
            for o in orders:
                sim.reset()
                held[o].append(sum(sim.settle_until_still(c) for c in commands[visiting_order(commands, o)]) / n)
            print(f"  chunk {chunk}: " + ", ".join(f"{o} {held[o][-1]:.3f} s" for o in orders), flush=True)
    print(f"bench_dataset --held-only: {len(chunks)} chunks of {n} (seed 0), physics held a sample")
    for o in orders:
        print(f"  {o:9s} mean {statistics.mean(held[o]):.3f} s (chunks {min(held[o]):.3f}-{max(held[o]):.3f})")
    return 0


def _children_cpu_seconds() -> float:
    """User + system CPU of the finished child processes (and the workers they waited for), seconds."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def compare_cli(orders: list[str], *, n: int, workers: int, size: int, repeat: int) -> int:
    """Interleaved: the wall time of the whole ``singingbot dataset`` command for each order."""
    walls: dict[str, list[float]] = {o: [] for o in orders}
    cpus: dict[str, list[float]] = {o: [] for o in orders}
    held: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(repeat):
            print(f"round {r + 1}: {describe(machine_speed())}", flush=True)
            for o in orders:
                out = Path(tmp) / f"{o}_{r}.npz"
                cmd = [sys.executable, "-m", "singingbot", "dataset", "--n", str(n), "--workers", str(workers)]
                cmd += ["--size", str(size), "--order", o, "-o", str(out), "-q"]
                t0, c0 = time.perf_counter(), _children_cpu_seconds()
                subprocess.run(cmd, check=True)
                walls[o].append(time.perf_counter() - t0)
                cpus[o].append(_children_cpu_seconds() - c0)
                held[o] = load_pairs(out).meta["held_mean_s"]
                print(
                    f"  {o:9s} {walls[o][-1]:.1f} s wall, {cpus[o][-1]:.1f} s CPU (load {os.getloadavg()[0]:.1f})",
                    flush=True,
                )
    print(f"bench_dataset --cli: `singingbot dataset --n {n} --workers {workers}`, {repeat} interleaved rounds")
    for o in orders:
        print(
            f"  {o:9s} held {held[o]:.3f} s a sample; wall median {statistics.median(walls[o]):.1f} s "
            f"({', '.join(f'{w:.1f}' for w in walls[o])}); CPU (all processes) median "
            f"{statistics.median(cpus[o]):.1f} s ({', '.join(f'{c:.1f}' for c in cpus[o])})"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
