"""Fig. 3-style comparison: several ``singingbot eval --json`` results in one valence-arousal plot."""

import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from singingbot.errors import ConfigError
from singingbot.metrics.edr_math import EdrResult, emotion_dynamic_range
from singingbot.metrics.edr_plot import plot_edr


def load_edr_json(path: str | Path) -> tuple[EdrResult, str]:
    """``(EdrResult, backend)`` recomputed from the ``edr_va_points`` of an eval JSON file.

    The area is the file's own ``edr`` when it has one (what ``eval`` printed; a file with rounded points would
    recompute a slightly different area from them).

    Raises
    ------
    ConfigError
        Unreadable file, not JSON, or no ``edr_va_points`` (EDR was unavailable for that video).
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise ConfigError(f"{path}: eval JSON not found") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ConfigError(f"{path}: not a readable JSON file ({exc.__class__.__name__})") from None
    points = data.get("edr_va_points") if isinstance(data, dict) else None
    if not points:
        raise ConfigError(f"{path}: key 'edr_va_points' is missing or empty (was EDR available for this video?)")
    res = emotion_dynamic_range(np.asarray(points, dtype=np.float64))
    stored = data.get("edr")
    if isinstance(stored, (int, float)) and not isinstance(stored, bool) and np.isfinite(stored):
        res = replace(res, area=float(stored))
    return res, str(data.get("edr_backend") or "unknown")


def compare_plot(json_paths: list[Path], out: Path, *, labels: list[str] | None = None) -> dict[str, float]:
    """Plot every file's VA points and hull in one PNG; return ``{label: EDR}``.

    Raises
    ------
    ConfigError
        A file is unusable, label count mismatches, or the files come from different emotion backends.
    """
    labels = labels or [p.stem for p in json_paths]
    if len(labels) != len(json_paths):
        raise ConfigError(f"--labels: got {len(labels)} labels for {len(json_paths)} JSON files")
    results, backends = {}, set()
    for label, path in zip(labels, json_paths, strict=True):
        res, backend = load_edr_json(path)
        results[label] = res
        backends.add(backend)
    if len(backends) > 1:
        raise ConfigError(f"EDR values from different emotion backends are not comparable: {sorted(backends)}")
    plot_edr(results, out, backend=backends.pop())
    return {k: v.area for k, v in results.items()}
