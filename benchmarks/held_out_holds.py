"""Held-out holds: each key channel group held at intensities between or off the anchors, read back by MediaPipe.

For each of the 9 channel groups the mapping drives (jaw, funnel, pucker, smile, stretch, blink, inner brow,
outer brow, brow down), a blendshape frame with the group's channels at intensity ``b`` (others 0) is mapped by
BS2Action (Eq. 4, no smoothing: a hold), held on the MuJoCo head as ``singingbot calibrate`` holds a pose (from
rest, 0.4 s, read twice by the blendshape extractor), and the group's mean reading is compared with ``b``.
The intensities (default 0.5 and 1.0) are not the calibration's targets for most groups (blink 0.4/0.8,
jaw 0.15/0.5/1, ...), and the anchors a calibration moved are read where the mapping interpolates them.

Run: ``MUJOCO_GL=egl python benchmarks/held_out_holds.py [--config A.yaml --config B.yaml] [--intensities 0.5,1]``
(default: the hand-made and the calibrated bundled mappings). Prints one table per mapping and the MAE / max.
With ``--ceiling out/reach_ceiling.json`` (from ``benchmarks/bench_reach_ceiling.py``) it also scores each hold
against what MediaPipe reads of a human face (the ICT scans) at the same group's full expression: a reading
between ``min(b, ceiling)`` and ``b`` counts as on target.
"""

import argparse
import json
import os
import time
from pathlib import Path

import numpy as np

from singingbot.calibration.targets import CHANNEL_GROUPS
from singingbot.paths import configs_dir

GROUPS = CHANNEL_GROUPS
"""The channel groups the mapping drives, each held with all its channels at one intensity."""


def hold_command(mapper, channels: tuple[str, ...], intensity: float) -> np.ndarray:
    """The mapping's command (32,) for a frame with ``channels`` at ``intensity`` and every other blendshape 0."""
    from singingbot.tracks.blendshape_track import BlendshapeTrack
    from singingbot.vocabulary import ARKIT_INDEX, ARKIT_NAMES

    weights = np.zeros((1, len(ARKIT_NAMES)))
    for c in channels:
        weights[0, ARKIT_INDEX[c]] = intensity
    return mapper.unlimited(BlendshapeTrack(weights, np.zeros((1, 3)), 30.0))[0]


def read_holds(configs: list[Path], intensities: list[float], *, size: int = 256, settle: float = 0.4) -> dict:
    """{config: {"group@b": reading}} for every group and intensity, read on one sim and extractor."""
    from singingbot.calibration.perception import SimPerception
    from singingbot.mapping import load_mapping
    from singingbot.robots import SimHeadConfig, make_robot
    from singingbot.sources.face_extractor import FaceExtractor
    from singingbot.vocabulary import ARKIT_INDEX

    sim = make_robot("sim", SimHeadConfig(size=size, realtime=False))
    sim.connect()
    out: dict = {}
    try:
        with FaceExtractor() as extractor:
            clock = None
            for path in configs:
                mapper = load_mapping(path)
                perception = SimPerception(sim, extractor, settle, rest_command=mapper.config.rest)
                clock = perception.clock = clock or perception.clock  # timestamps keep increasing across configs
                perception.observe(mapper.config.rest)
                table = {}
                for group, channels in GROUPS.items():
                    cols = [ARKIT_INDEX[c] for c in channels]
                    for b in intensities:
                        reading = perception.observe(hold_command(mapper, channels, b))
                        table[f"{group}@{b:g}"] = None if reading is None else float(reading.weights[cols].mean())
                out[str(path)] = table
    finally:
        sim.disconnect()
    return out


def hold_error(hold: str, reading: float | None, ceiling: dict[str, float] | None = None) -> float:
    """Error of one ``"group@b"`` hold's reading (no face = reading 0).

    Without ``ceiling``: ``|reading - b|``. With it (group -> what MediaPipe reads of a human face holding the
    group at 1, from ``benchmarks/bench_reach_ceiling.py``), any reading in ``[min(b, ceiling), b]`` is on
    target (error 0): the hold asked for no more than a human face gives MediaPipe and no more than ``b``.
    """
    group, b = hold.rsplit("@", 1)
    target, r = float(b), reading if reading is not None else 0.0
    low = min(target, ceiling[group]) if ceiling is not None else target
    return low - r if r < low else max(0.0, r - target)


def summary(table: dict, ceiling: dict[str, float] | None = None) -> tuple[float, float, str]:
    """(MAE, max error, the hold with the max error) of one mapping's readings, see :func:`hold_error`."""
    errors = {k: hold_error(k, v, ceiling) for k, v in table.items()}
    worst = max(errors, key=errors.get)
    return float(np.mean(list(errors.values()))), errors[worst], worst


def human_ceiling(path: Path) -> dict[str, float]:
    """group -> mean reading at intensity 1 over the identities of a ``bench_reach_ceiling.py --json`` file."""
    data = json.loads(path.read_text())
    groups = {k.rsplit("@", 1)[0] for table in data.values() for k in table if k.endswith("@1")}
    return {g: float(np.mean([t[f"{g}@1"] for t in data.values() if t.get(f"{g}@1") is not None])) for g in groups}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, action="append", default=None, help="mapping(s) to hold (repeat)")
    parser.add_argument("--intensities", default="0.5,1", help="comma-separated intensities (default 0.5,1)")
    parser.add_argument("--size", type=int, default=256)
    parser.add_argument("--json", type=Path, default=None, help="also write the readings here")
    parser.add_argument(
        "--ceiling",
        type=Path,
        default=None,
        help="a bench_reach_ceiling.py --json file: also score against the human face's reading at 1",
    )
    args = parser.parse_args()
    configs = args.config or [configs_dir() / "bs2action.yaml", configs_dir() / "bs2action_calibrated.yaml"]
    intensities = [float(x) for x in args.intensities.split(",")]
    t0, load0 = time.perf_counter(), os.getloadavg()[0]
    result = read_holds(configs, intensities, size=args.size)
    print(f"held_out_holds: {time.perf_counter() - t0:.0f} s, load average {load0:.1f}-{os.getloadavg()[0]:.1f}")
    keys = list(next(iter(result.values())))
    print("| hold | " + " | ".join(Path(c).name for c in result) + " |")
    print("|---" * (len(result) + 1) + "|")
    for k in keys:
        cells = ["no face" if t[k] is None else f"{t[k]:.3f}" for t in result.values()]
        print(f"| {k} | " + " | ".join(cells) + " |")
    for c, t in result.items():
        mae, worst, where = summary(t)
        print(f"{Path(c).name}: MAE {mae:.3f}, max error {worst:.3f} ({where})")
    if args.ceiling:
        ceiling = human_ceiling(args.ceiling)
        print("human ceiling (mean reading at 1): " + ", ".join(f"{g} {v:.2f}" for g, v in sorted(ceiling.items())))
        for c, t in result.items():
            mae, worst, where = summary(t, ceiling)
            print(f"{Path(c).name} against min(b, human ceiling): MAE {mae:.3f}, max error {worst:.3f} ({where})")
    if args.json:
        args.json.write_text(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
