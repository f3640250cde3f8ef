"""Does another MuJoCo version make the same face? Flex vertices, rendered poses and calibrated holds, side by side.

Usage: MUJOCO_GL=egl python benchmarks/engine_equivalence.py --other /tmp/mujoco40 [--json OUT.json]

``--other DIR`` is a folder holding another ``mujoco`` (e.g. ``pip install --no-deps --target DIR mujoco==4.0.0
mujoco-core==4.0.0``). The script runs itself twice as child processes, once with ``DIR`` first on
``PYTHONPATH`` and once with the installed MuJoCo, and compares what each produced:

- the skin's flex vertex positions after each of 6 x 20 frames of a seeded random command sequence
  (max |difference| in m);
- the 8 reference poses (``singingbot.sim.poses``) held 0.8 s from rest and rendered at 256 px (equal bytes,
  or the max grey-level difference);
- the calibrated mapping's anchors (``configs/bs2action_calibrated.yaml``) held as ``singingbot calibrate``
  holds them (rest, then 0.4 s on the pose, read twice by the blendshape extractor): the reading of each
  anchor and the mean |reading - target|.

Nothing is asserted; the figures go to docs/performance.md.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")


def flex_vertices(*, n_frames: int = 120, every: int = 20, seed: int = 22) -> list:
    """flexvert_xpos (m) after every ``every``-th frame of a seeded random command sequence, as nested lists."""
    from singingbot.sim.reference_runs import flex_trajectory, seeded_commands

    xpos, _ = flex_trajectory(seeded_commands(n_frames, every=every, seed=seed), every=every, fps=30.0)
    return xpos.tolist()


def pose_frames(size: int = 256) -> dict[str, list]:
    """The reference poses held 0.8 s after 0.5 s of rest, rendered at ``size`` px (uint8 as nested lists)."""
    from singingbot.sim import reference_runs

    frames, _ = reference_runs.pose_frames(size, fps=30.0)
    return {name: frame.tolist() for name, frame in frames.items()}


def calibrated_holds(*, size: int = 256, settle: float = 0.4) -> dict[str, dict[str, float]]:
    """Each calibrated anchor's pose held as ``singingbot calibrate`` holds it: {anchor: {target, reading}}."""
    from singingbot.calibration.perception import SimPerception
    from singingbot.calibration.search import score_pose
    from singingbot.calibration.targets import anchor_targets
    from singingbot.mapping.config import load_mapping_config
    from singingbot.paths import configs_dir
    from singingbot.robots import make_robot
    from singingbot.sources.face_extractor import FaceExtractor

    config = load_mapping_config(configs_dir() / "bs2action_calibrated.yaml")
    sim = make_robot("sim", size=size, realtime=False)
    sim.connect()
    out = {}
    try:
        with FaceExtractor() as extractor:
            perception = SimPerception(sim, extractor, settle, rest_command=config.rest)
            rest = perception.observe(config.rest)
            for target in anchor_targets(config):
                ev = score_pose(perception, target, target.start, rest.weights)
                name = "+".join(target.functions) + f"@{target.intensity:g}"
                out[name] = {"target": target.intensity, "reading": ev.achieved}
    finally:
        sim.disconnect()
    return out


def run_here() -> dict:
    import mujoco

    t0 = time.perf_counter()
    result = {"mujoco": mujoco.__version__, "flex": flex_vertices(), "frames": pose_frames()}
    result["holds"] = calibrated_holds()
    result["seconds"] = time.perf_counter() - t0
    return result


def _child(extra_path: str | None, out: Path) -> dict:
    here = str(Path(__file__).resolve().parents[1])
    path = [p for p in (extra_path, here, os.environ.get("PYTHONPATH")) if p]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(path))
    subprocess.run([sys.executable, __file__, "--child", str(out)], env=env, check=True)
    return json.loads(out.read_text())


def compare(a: dict, b: dict) -> dict:
    flex = np.abs(np.array(a["flex"]) - np.array(b["flex"])).max(axis=(1, 2))
    frames = {}
    for name in a["frames"]:
        fa, fb = np.array(a["frames"][name], np.int16), np.array(b["frames"][name], np.int16)
        frames[name] = int(np.abs(fa - fb).max())
    holds = {k: (a["holds"][k]["reading"], b["holds"][k]["reading"]) for k in a["holds"]}
    mae = {
        x["mujoco"]: float(np.nanmean([abs(v["reading"] - v["target"]) for v in x["holds"].values()])) for x in (a, b)
    }
    return {"flex_max_m": flex.tolist(), "frame_max_grey": frames, "holds": holds, "holds_mae": mae}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--other", type=Path, help="folder holding the other mujoco (first on PYTHONPATH)")
    parser.add_argument("--json", type=Path, default=None, help="also write the comparison here")
    parser.add_argument("--child", type=Path, default=None, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child is not None:
        args.child.write_text(json.dumps(run_here()))
        return 0
    if args.other is None:
        parser.error("--other DIR is required")
    with tempfile.TemporaryDirectory() as tmp:
        load = [os.getloadavg()[0]]
        other = _child(str(args.other), Path(tmp) / "other.json")
        load.append(os.getloadavg()[0])
        installed = _child(None, Path(tmp) / "installed.json")
        load.append(os.getloadavg()[0])
    result = compare(other, installed)
    va, vb = other["mujoco"], installed["mujoco"]
    print(f"engine_equivalence: MuJoCo {va} vs {vb}, load average {min(load):.1f}-{max(load):.1f}")
    print(f"  flex vertices, max |diff| per checkpoint (m): {', '.join(f'{x:.2e}' for x in result['flex_max_m'])}")
    print(f"  poses at 256 px, max grey-level diff: {result['frame_max_grey']}")
    for k, (ra, rb) in result["holds"].items():
        print(f"  hold {k}: {va} {ra:.4f}  {vb} {rb:.4f}  diff {abs(ra - rb):.4f}")
    print(
        f"  calibrated holds, mean |reading - target|: {va} {result['holds_mae'][va]:.4f}, {vb} {result['holds_mae'][vb]:.4f}"
    )
    print(f"  run time: {va} {other['seconds']:.1f} s, {vb} {installed['seconds']:.1f} s")
    if args.json:
        args.json.write_text(json.dumps({"versions": [va, vb], **result}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
