"""EDR of cached ``table1.py`` runs under another emotion backend, beside the backend they were scored with.

Reads ``OUT/runs/<method>/<clip>.{json,mp4}`` (what ``benchmarks/table1.py --out OUT`` left), scores each
video's EDR again with ``--backend`` (default ``fer``, the offline CNN beside the ``facs`` default) and prints,
per method, the mean +- std over clips of both. The runs' own numbers are not changed; ``--json`` writes the per-clip values.

    MUJOCO_GL=egl python benchmarks/table1_edr_backends.py out/table1_quick --backend fer
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from singingbot.metrics.emotion_recognition.registry import backend_names


def select_runs(out: Path, methods: list[str] | None, *, complete_clips: bool) -> list[Path]:
    """The cached run JSONs under ``out/runs`` (of ``methods`` only; with ``complete_clips``, of the clips every
    method finished)."""
    runs = sorted((out / "runs").glob("*/*.json"))
    if methods:
        runs = [r for r in runs if r.parent.name in methods]
    if complete_clips:
        names = {r.parent.name for r in runs}
        by_clip: dict[str, set] = {}
        for r in runs:
            by_clip.setdefault(r.stem, set()).add(r.parent.name)
        complete = {c for c, m in by_clip.items() if m == names}
        runs = [r for r in runs if r.stem in complete]
        print(f"{len(complete)} clips finished by all of {len(names)} methods", file=sys.stderr)
    return runs


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out", type=Path, help="the --out folder of a table1.py run")
    p.add_argument(
        "--backend",
        default="fer",
        help=f"emotion backend to rescore with: {', '.join(backend_names())} (default fer; 'none': do not)",
    )
    p.add_argument(
        "--complete-clips",
        action="store_true",
        help="only clips every listed method has finished (a partial run: paired comparison)",
    )
    p.add_argument("--methods", nargs="+", help="only these methods (folder names under runs/)")
    p.add_argument("--json", type=Path, help="write per-clip values here")
    args = p.parse_args(argv)

    from singingbot.metrics import evaluate

    runs = select_runs(args.out, args.methods, complete_clips=args.complete_clips)
    if not runs:
        print(f"{args.out}: no cached runs (runs/<method>/<clip>.json)", file=sys.stderr)
        return 2
    table: dict[str, dict[str, list]] = {}
    backends = {}
    for run in runs:
        data = json.loads(run.read_text())
        video = run.with_suffix(".mp4")
        if not video.is_file() or data.get("edr") is None:
            continue
        if args.backend != "none":
            res = evaluate(video, data["audio"], metrics=("edr",), emotion_backend=args.backend).to_dict()
        else:
            res = {"edr": None, "edr_backend": "none"}
        row = table.setdefault(run.parent.name, {"clip": [], "own": [], "other": [], "envelope_sync_r0": []})
        row["clip"].append(run.stem)
        row["own"].append(float(data["edr"]))
        row["other"].append(res["edr"])
        row["envelope_sync_r0"].append((data.get("envelope_sync") or {}).get("correlation_at_zero"))
        backends["own"], backends["other"] = data.get("edr_backend"), res["edr_backend"]
    print(f"| method | EDR [{backends.get('own')}] | EDR [{backends.get('other')}] | env-sync r@0 | clips |")
    print("|---|---|---|---|---|")
    for method, row in table.items():
        own, other = np.array(row["own"]), np.array([np.nan if v is None else v for v in row["other"]], float)
        sync = np.array([np.nan if v is None else v for v in row["envelope_sync_r0"]], float)
        spread = own.std(ddof=1) if len(own) > 1 else 0.0
        alt = "-" if np.isnan(other).all() else f"{np.nanmean(other):.4f} ± {np.nanstd(other, ddof=1):.4f}"
        print(f"| {method} | {own.mean():.4f} ± {spread:.4f} | {alt} | {np.nanmean(sync):.3f} | {len(own)} |")
    if args.json:
        args.json.write_text(json.dumps({"backends": backends, "methods": table}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
