"""How long the dataset's holds must be: fixed settle times vs a stillness criterion, against a 2 s hold.

Usage: MUJOCO_GL=egl python benchmarks/bench_settle.py [--n 40] [--tols 4 2 1] [--fixed 0.5 1.0]

The dataset's commands (``chunk_commands(seed 0, chunk 0)``, uniform in [0, 1] per motor) are held one after the
other on the sim, as ``singingbot dataset`` holds them. For every sample the state before the hold is kept, and the
hold is run with each method from that same state: a fixed time (``--fixed``) or
:meth:`SimHobbs.settle_until_still` with a vertex-speed tolerance (``--tols``, mm/s; horn speed 10x that in
mrad/s). Each face is compared with the same command held 2 s (the reference): max and median over samples of
the largest skin-vertex distance (mm). The chain continues from the reference state, so every method starts from
the same place. Prints the mean hold per sample (s) and the errors. Nothing is asserted.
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
    args = parser.parse_args()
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


if __name__ == "__main__":
    sys.exit(main())
