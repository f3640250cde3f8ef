"""MediaPipe's ceiling on a human face: the ICT avatar holding each channel group, read back as the robot is.

For each channel group the mapping drives (``singingbot.calibration.targets.CHANNEL_GROUPS``: jaw, funnel, pucker,
smile, stretch, blink, inner brow, outer brow, brow down), the ICT Face Model is posed with the group's ARKit
weights at each intensity (others 0), rendered at 256 px and read by the project's ``FaceExtractor`` as
``singingbot calibrate`` reads a robot pose: the rest face read ``--prime`` times first, then the pose read twice,
the last reading counts; the group's mean reading is reported. Run over several identities, it says what
MediaPipe reads of a *human* face whose channels are exactly at 1, which is the realistic target for the robot.
``--scale`` multiplies the expression shapes (the renderer clips weights to [0, 1]): 1.5 asks whether MediaPipe
would read more of a face that moved further than the scan's full expression.

Run by hand (not in CI)::

    SINGINGBOT_FACE_MODEL=../shared/data/ict-facekit/ict_face_model.npz MUJOCO_GL=egl \\
        python benchmarks/bench_reach_ceiling.py --identities 0,41,77,310,602 --json out/reach_ceiling.json
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402

from singingbot.avatar3d.face_model import load_face_model  # noqa: E402
from singingbot.avatar3d.renderer import AvatarRenderer  # noqa: E402
from singingbot.calibration.perception import ExtractorClock  # noqa: E402
from singingbot.calibration.targets import CHANNEL_GROUPS  # noqa: E402
from singingbot.io.json_file import write_json  # noqa: E402
from singingbot.sources.face_extractor import FaceExtractor  # noqa: E402
from singingbot.vocabulary import ARKIT_INDEX, ARKIT_NAMES  # noqa: E402


def group_weights(channels: tuple[str, ...], intensity: float) -> np.ndarray:
    """ARKit-52 weights (52,) with ``channels`` at ``intensity`` in [0, 1] and every other channel 0."""
    w = np.zeros(len(ARKIT_NAMES))
    for c in channels:
        w[ARKIT_INDEX[c]] = intensity
    return w


def read_ceiling(face, identities: list[int], intensities: list[float], *, size: int = 256, prime: int = 3) -> dict:
    """{identity: {"group@b": mean reading of the group's channels, or None if no face}} for every group and b."""
    out: dict = {}
    with FaceExtractor() as fx:
        clock = ExtractorClock(fx)  # the stamps calibrate's perception feeds the extractor, 1 s apart
        for identity in identities:
            table = {}
            with AvatarRenderer(face, size, identity) as renderer:
                rest = renderer.render(np.zeros(len(ARKIT_NAMES)))
                for group, channels in CHANNEL_GROUPS.items():
                    cols = [ARKIT_INDEX[c] for c in channels]
                    for b in intensities:
                        for _ in range(prime):
                            clock.read(rest)
                        img = renderer.render(group_weights(channels, b))
                        clock.read(img)
                        weights = clock.read(img)
                        table[f"{group}@{b:g}"] = None if weights is None else float(weights[cols].mean())
            out[identity] = table
    return out


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--face-model", type=Path, default=None)
    p.add_argument("--identities", default="0,41,77,310,602", help="0 = ICT's generic face, 1..999 seeded")
    p.add_argument("--intensities", default="0.5,1", help="comma-separated intensities (default 0.5,1)")
    p.add_argument("--size", type=int, default=256)
    p.add_argument("--prime", type=int, default=3, help="readings of the rest face before each pose")
    p.add_argument(
        "--scale",
        type=float,
        default=1.0,
        help="multiply every expression shape (1.5: past the scan's full expression)",
    )
    p.add_argument("--json", type=Path, default=None)
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    identities = [int(x) for x in args.identities.split(",")]
    intensities = [float(x) for x in args.intensities.split(",")]
    t0, load0 = time.perf_counter(), os.getloadavg()[0]
    face = load_face_model(args.face_model)
    if args.scale != 1.0:
        face = dataclasses.replace(face, expression_deltas=face.expression_deltas * np.float32(args.scale))
    result = read_ceiling(face, identities, intensities, size=args.size, prime=args.prime)
    print(
        f"bench_reach_ceiling: shapes x{args.scale:g}, {time.perf_counter() - t0:.0f} s, "
        f"load average {load0:.1f}-{os.getloadavg()[0]:.1f}"
    )
    keys = list(next(iter(result.values())))
    print("| hold | " + " | ".join(f"id {i}" for i in result) + " | mean | min |")
    print("|---" * (len(result) + 3) + "|")
    for k in keys:
        vals = [t[k] for t in result.values()]
        cells = ["no face" if v is None else f"{v:.2f}" for v in vals]
        found = [v for v in vals if v is not None]
        stats = f"{np.mean(found):.2f} | {np.min(found):.2f}" if found else "- | -"
        print(f"| {k} | " + " | ".join(cells) + f" | {stats} |")
    if args.json is not None:
        write_json(result, args.json, make_parents=True)
    return 0


if __name__ == "__main__":
    from singingbot.cli import run_guarded

    sys.exit(run_guarded("bench_reach_ceiling", lambda _: main(), None))
