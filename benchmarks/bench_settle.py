"""How long the dataset's holds must be: fixed settle times vs a stillness criterion, against a 2 s hold.

Usage: MUJOCO_GL=egl python benchmarks/bench_settle.py [--n 40] [--tols 4 2 1] [--fixed 0.5 1.0]

The dataset's commands (``chunk_commands(seed 0, chunk 0)``, uniform in [0, 1] per motor) are held one after the
other on the sim, as ``singingbot dataset`` holds them. For every sample the state before the hold is kept, and the
hold is run with each method from that same state: a fixed time (``--fixed``) or
:meth:`SimHobbs.settle_until_still` with a vertex-speed tolerance (``--tols``, mm/s; horn speed 10x that in
mrad/s). Each face is compared with the same command held 2 s (the reference): max and median over samples of
the largest skin-vertex distance (mm). The chain continues from the reference state, so every method starts from
the same place. Prints the mean hold per sample (s) and the errors. Nothing is asserted.

``--order`` instead holds one chunk's commands twice, each time in a chain as the dataset does: in the generated
order and in the nearest-neighbour order (:func:`singingbot.dataset.order.chain_order`). Before every hold the state
is kept and the same command is also held 2 s from it. It prints, per command, the mean hold, the slew ramp and the
largest skin-vertex distance (mm) between: each order's still face and its own 2 s face (the criterion's error);
the two orders' still faces (what the order changes in the data); the two orders' 2 s faces (the skin's own
dependence on where it came from); and the achieved motors (max |difference|, normalized). With ``--read`` each
still face is also rendered and read by the dataset's extractor, and the blendshapes (max |difference|) compared.
"""

import argparse
import os
import statistics
import sys

import mujoco
import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

from singingbot.dataset.collect import chunk_commands  # noqa: E402
from singingbot.sim.hobbs import SimHobbs  # noqa: E402

REFERENCE_S = 2.0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=40)
    parser.add_argument("--tols", type=float, nargs="+", default=[4.0, 2.0, 1.0], help="vertex speeds, mm/s")
    parser.add_argument("--fixed", type=float, nargs="+", default=[0.5, 1.0], help="fixed holds, s")
    parser.add_argument("--order", action="store_true", help="compare the generated and nearest-neighbour orders")
    parser.add_argument("--chunk", type=int, default=0, help="--order: the chunk index (seed 0)")
    parser.add_argument("--read", action="store_true", help="--order: render and read each still face")
    args = parser.parse_args()
    if args.order:
        return compare_orders(args.n, args.chunk, read=args.read)
    commands = chunk_commands(0, 0, args.n)
    methods = [f"fixed {s:g} s" for s in args.fixed] + [f"still < {t:g} mm/s" for t in args.tols]
    held = {k: [] for k in methods}
    err = {k: [] for k in methods}
    with SimHobbs(render=False) as sim:
        m, d = sim.model, sim.data
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        state = np.empty(mujoco.mj_stateSize(m, spec))

        def save():
            mujoco.mj_getState(m, d, state, spec)
            return state.copy(), sim._setpoint.copy(), sim._target.copy()

        def load(saved):
            mujoco.mj_setState(m, d, saved[0], spec)
            sim._setpoint[:], sim._target[:] = saved[1], saved[2]
            mujoco.mj_forward(m, d)

        for cmd in commands:
            start = save()
            faces = {}
            for s, name in zip(args.fixed, methods, strict=False):
                load(start)
                sim.settle(cmd, seconds=s)
                held[name].append(s)
                faces[name] = d.flexvert_xpos.copy()
            for t, name in zip(args.tols, methods[len(args.fixed) :], strict=True):
                load(start)
                held[name].append(sim.settle_until_still(cmd, vertex_speed=t / 1000, horn_speed=t / 100))
                faces[name] = d.flexvert_xpos.copy()
            load(start)
            sim.settle(cmd, seconds=REFERENCE_S)
            ref = d.flexvert_xpos.copy()
            for name, face in faces.items():
                err[name].append(1000 * float(np.max(np.linalg.norm(face - ref, axis=1))))
            assert sim.warnings() == {}, sim.warnings()
    print(
        f"bench_settle: {args.n} dataset commands held in a chain; error = max vertex distance to a {REFERENCE_S:g} s hold"
    )
    for name in methods:
        h, e = held[name], err[name]
        print(
            f"  {name:18s} hold mean {statistics.mean(h):.3f} s (max {max(h):.3f}) | error median {statistics.median(e):.3f} mm, "
            f"p90 {np.percentile(e, 90):.3f}, max {max(e):.3f} mm | load {os.getloadavg()[0]:.1f}"
        )
    return 0


class _Chain:
    """A sim whose state can be kept and restored (the integration state and the servo set-points)."""

    def __init__(self, sim: SimHobbs):
        self.sim, self.spec = sim, mujoco.mjtState.mjSTATE_INTEGRATION
        self.state = np.empty(mujoco.mj_stateSize(sim.model, self.spec))

    def save(self):
        mujoco.mj_getState(self.sim.model, self.sim.data, self.state, self.spec)
        return self.state.copy(), self.sim._setpoint.copy(), self.sim._target.copy()

    def load(self, saved) -> None:
        mujoco.mj_setState(self.sim.model, self.sim.data, saved[0], self.spec)
        self.sim._setpoint[:], self.sim._target[:] = saved[1], saved[2]
        mujoco.mj_forward(self.sim.model, self.sim.data)


def _hold_chain(sim: SimHobbs, commands: np.ndarray, order: np.ndarray, extractor) -> dict[str, np.ndarray]:
    """Hold ``commands[order]`` in a chain from rest; results indexed by command (not by visit)."""
    chain = _Chain(sim)
    n, d = len(commands), sim.data
    out = {
        "held": np.zeros(n),
        "still": np.zeros((n, *d.flexvert_xpos.shape)),
        "ref": np.zeros((n, *d.flexvert_xpos.shape)),
        "achieved": np.zeros((n, len(commands[0]))),
        "weights": np.full((n, 52), np.nan),
    }
    sim.reset()
    for j in order:
        start = chain.save()
        sim.settle(commands[j], seconds=REFERENCE_S)
        out["ref"][j] = d.flexvert_xpos
        chain.load(start)
        out["held"][j] = sim.settle_until_still(commands[j])
        out["still"][j] = d.flexvert_xpos
        out["achieved"][j] = sim.motor_positions()
        if extractor is not None:
            face = extractor.detect(sim.render())
            if face is not None:
                out["weights"][j] = face.weights
        assert sim.warnings() == {}, sim.warnings()
    return out


def _mm(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return 1000 * np.max(np.linalg.norm(a - b, axis=2), axis=1)


def _stats(e: np.ndarray) -> str:
    e = e[np.isfinite(e)]
    return f"median {np.median(e):.3f}, p90 {np.percentile(e, 90):.3f}, max {e.max():.3f}"


def compare_orders(n: int, chunk: int, *, read: bool) -> int:
    """Print the holds and the faces of one chunk held in the generated and in the nearest-neighbour order."""
    from singingbot.dataset.order import chain_order, ramp_lengths, ramp_seconds
    from singingbot.motor_layout import default_layout

    commands = chunk_commands(0, chunk, n)
    rest, ramp = default_layout().rest, ramp_seconds()
    orders = {
        "generated": np.arange(n),
        "chain": chain_order(commands, rest, ramp),
        "shuffled": np.random.default_rng(1).permutation(n),
    }
    extractor = None
    if read:
        from singingbot.sources.face_extractor import FaceExtractor, FaceExtractorOptions

        extractor = FaceExtractor(options=FaceExtractorOptions(running_mode="image")).open()
    with SimHobbs(render=read) as sim:
        res = {k: _hold_chain(sim, commands, o, extractor) for k, o in orders.items()}
    if extractor is not None:
        extractor.close()
    g = res["generated"]
    print(f"bench_settle --order: chunk {chunk} (seed 0), {n} commands held in a chain from rest, each order")
    for k, o in orders.items():
        r = res[k]
        print(
            f"  {k:9s} hold mean {r['held'].mean():.3f} s (median {np.median(r['held']):.3f}, "
            f"max {r['held'].max():.3f})"
            f", slew ramp mean {ramp_lengths(commands[o], rest, ramp).mean():.3f} s"
            f" | still vs own 2 s face (mm): {_stats(_mm(r['still'], r['ref']))}"
        )
    for k in ("chain", "shuffled"):
        c = res[k]
        far = np.linalg.norm(c["still"] - g["still"], axis=2) > 1e-3
        print(f"  {k} vs generated, per command:")
        print(f"    still faces (mm, largest vertex distance): {_stats(_mm(c['still'], g['still']))}")
        print(f"    vertices more than 1 mm apart (of {far.shape[1]}): {_stats(far.sum(axis=1).astype(float))}")
        print(f"    2 s faces (mm): {_stats(_mm(c['ref'], g['ref']))}")
        print(f"    achieved motors: {_stats(np.max(np.abs(c['achieved'] - g['achieved']), axis=1))}")
        if read:
            dw = np.max(np.abs(c["weights"] - g["weights"]), axis=1)
            mw = np.mean(np.abs(c["weights"] - g["weights"]), axis=1)
            print(
                f"    blendshapes ({int(np.isfinite(dw).sum())} read in both), largest: {_stats(dw)}; "
                f"mean: {_stats(mw)}"
            )
    print(f"  load {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
