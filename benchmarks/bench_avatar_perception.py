"""Perception ground truth: render the ICT avatar at known ARKit weights and read it back with MediaPipe.

The first measurement of how well the extractor (``singingbot.sources.face_extractor``) reads a *human*
face whose answers are known. Three sets of frames, each rendered at 256 px:

1. single channels: every ARKit channel alone at 0, 0.25, 0.5, 0.75, 1 (identity 0, facing the camera);
2. random mixtures: ``--mixtures`` frames, each with ``--active`` random channels at uniform weights;
3. the same mixtures again on other identities and head poses (``--identities``, yaw/pitch/roll up to
   ``--max-angle`` radians).

Per channel it reports Pearson r, mean absolute error and the slope of the reading against the truth
(single-channel sweep and all frames pooled), and writes a JSON. Run by hand (not in CI)::

    SINGINGBOT_FACE_MODEL=../shared/data/ict-facekit/ict_face_model.npz MUJOCO_GL=egl \\
        python benchmarks/bench_avatar_perception.py --json out/avatar_perception.json
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402

from singingbot.avatar3d.face_model import load_face_model  # noqa: E402
from singingbot.avatar3d.names import UNSUPPORTED  # noqa: E402
from singingbot.avatar3d.renderer import AvatarRenderer  # noqa: E402
from singingbot.avatar3d.scene import MSAA_SAMPLES  # noqa: E402
from singingbot.progress import progress  # noqa: E402
from singingbot.sources.face_extractor import FaceExtractor  # noqa: E402
from singingbot.vocabulary import ARKIT_NAMES  # noqa: E402

LEVELS = (0.0, 0.25, 0.5, 0.75, 1.0)
CARRIED_R, CARRIED_SLOPE = 0.8, 0.3
"""A channel is 'carried' when its single-channel sweep reads back with r >= 0.8 and slope >= 0.3."""


def stats(truth: np.ndarray, read: np.ndarray) -> dict:
    """Pearson r, MAE and least-squares slope of ``read`` on ``truth`` (NaN r when either is constant)."""
    ok = np.isfinite(read)
    t, r = truth[ok], read[ok]
    if len(t) < 3 or t.std() == 0 or r.std() == 0:
        corr = float("nan")
    else:
        corr = float(np.corrcoef(t, r)[0, 1])
    slope = float(np.polyfit(t, r, 1)[0]) if len(t) >= 2 and t.std() > 0 else float("nan")
    return {
        "r": corr,
        "mae": float(np.abs(r - t).mean()) if len(t) else float("nan"),
        "slope": slope,
        "n": int(ok.sum()),
    }


def read_frames(
    face,
    identity: int,
    weights: np.ndarray,
    poses: np.ndarray,
    fx: FaceExtractor,
    clock: list,
    quiet: bool,
    desc: str,
    *,
    msaa: int,
) -> np.ndarray:
    """Render each (weights, pose) row and return MediaPipe's 52 readings per frame (NaN when no face)."""
    out = np.full((len(weights), len(ARKIT_NAMES)), np.nan)
    with AvatarRenderer(face, 256, identity, samples=msaa) as renderer:
        for i in progress(range(len(weights)), total=len(weights), desc=desc, quiet=quiet):
            img = renderer.render(weights[i], poses[i])
            clock[0] += 1000  # far apart: each frame is judged on its own
            obs = fx.detect(img, clock[0])
            if obs is not None:
                out[i] = obs.weights
    return out


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--face-model", type=Path, default=None)
    p.add_argument("--mixtures", type=int, default=60, help="random mixture frames per identity (default 60)")
    p.add_argument("--active", type=int, default=6, help="channels active in each mixture (default 6)")
    p.add_argument("--identities", default="0,5,17", help="identities for the mixtures (default 0,5,17)")
    p.add_argument("--max-angle", type=float, default=0.25, help="head pose range for identities > 0, radians")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--msaa", type=int, default=MSAA_SAMPLES, help=f"anti-aliasing samples (default {MSAA_SAMPLES})")
    p.add_argument("--json", type=Path, default=None)
    p.add_argument("--quiet", action="store_true")
    return p


def _channel_rows(single_w: np.ndarray, single_r: np.ndarray, truth: np.ndarray, read: np.ndarray) -> dict:
    """Per channel: its sweep's and the pooled frames' stats, its sweep readings, whether it is carried."""
    rows = {}
    for c, name in enumerate(ARKIT_NAMES):
        sl = slice(c * len(LEVELS), (c + 1) * len(LEVELS))
        sweep = stats(single_w[sl, c], single_r[sl, c])
        pooled = stats(truth[:, c], read[:, c])
        carried = bool(np.isfinite(sweep["r"]) and sweep["r"] >= CARRIED_R and sweep["slope"] >= CARRIED_SLOPE)
        rows[name] = {"sweep": sweep, "sweep_readings": single_r[sl, c].round(3).tolist(), "pooled": pooled,
                      "carried": carried, "note": UNSUPPORTED.get(name, "")}  # fmt: skip
    return rows


def _table_lines(rows: dict) -> list[str]:
    """The per-channel table under its column header."""
    lines = [
        f"{'channel':22s} {'sweep r':>8s} {'slope':>6s} {'MAE':>6s}  readings at 0..1 in 0.25 steps      "
        f"{'pooled r':>8s} {'slope':>6s} {'MAE':>6s} carried",
    ]
    for name, row in rows.items():
        s, q = row["sweep"], row["pooled"]
        readings = " ".join(f"{v:4.2f}" for v in row["sweep_readings"])
        lines.append(
            f"{name:22s} {s['r']:8.3f} {s['slope']:6.2f} {s['mae']:6.3f}  {readings:34s} "
            f"{q['r']:8.3f} {q['slope']:6.2f} {q['mae']:6.3f} {'yes' if row['carried'] else 'no'}"
            + (f"  ({row['note']})" if row["note"] else "")
        )
    return lines


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    t_start = time.perf_counter()
    face = load_face_model(args.face_model)
    rng = np.random.default_rng(args.seed)
    n = len(ARKIT_NAMES)
    clock = [0]
    single_w = np.zeros((n * len(LEVELS), n))
    for c in range(n):
        single_w[c * len(LEVELS) : (c + 1) * len(LEVELS), c] = LEVELS
    truth_parts, read_parts = [], []
    with FaceExtractor() as fx:
        single_r = read_frames(
            face, 0, single_w, np.zeros((len(single_w), 3)), fx, clock, args.quiet, "single", msaa=args.msaa
        )
        truth_parts.append(single_w)
        read_parts.append(single_r)
        for k, identity in enumerate(int(x) for x in args.identities.split(",")):
            w = np.zeros((args.mixtures, n))
            for row in w:
                chosen = rng.choice(
                    [c for c in range(n) if ARKIT_NAMES[c] not in UNSUPPORTED], args.active, replace=False
                )
                row[chosen] = rng.uniform(0.0, 1.0, args.active)
            angle = 0.0 if k == 0 else args.max_angle
            poses = rng.uniform(-angle, angle, (args.mixtures, 3))
            read_parts.append(
                read_frames(face, identity, w, poses, fx, clock, args.quiet, f"mix id {identity}", msaa=args.msaa)
            )
            truth_parts.append(w)
    truth, read = np.concatenate(truth_parts), np.concatenate(read_parts)
    found = np.isfinite(read[:, 0])
    rows = _channel_rows(single_w, single_r, truth, read)
    wall = time.perf_counter() - t_start
    lines = [
        f"ICT avatar -> MediaPipe read-back: {len(truth)} frames, face found in {int(found.sum())} "
        f"({found.mean():.1%}); identities {args.identities}; msaa {args.msaa}; {wall:.0f} s",
        *_table_lines(rows),
    ]
    carried = [k for k, v in rows.items() if v["carried"]]
    lines.append(
        f"carried (sweep r >= {CARRIED_R}, slope >= {CARRIED_SLOPE}): {len(carried)} of 52: {', '.join(carried)}"
    )
    print("\n".join(lines))
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        tmp = args.json.with_name(args.json.name + ".partial")
        tmp.write_text(json.dumps({"msaa": args.msaa, "frames": len(truth), "face_found": int(found.sum()), "wall_seconds": wall,
                                   "channels": rows, "carried": carried}, indent=1))  # fmt: skip
        tmp.replace(args.json)
    return 0


if __name__ == "__main__":
    from singingbot.cli import run_guarded

    sys.exit(run_guarded("bench_avatar_perception", lambda _: main(), None))
