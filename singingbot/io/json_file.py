"""One JSON writer: ``write_json(obj, path)``, atomic, strict JSON (NaN and infinities written as null)."""

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from singingbot.io.outputs import atomic_output


def _finite_or_none(obj: Any) -> Any:
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, Mapping):
        return {str(k): _finite_or_none(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite_or_none(v) for v in obj]
    return obj


def write_json(obj: Any, path: str | Path, *, indent: int = 1, make_parents: bool = False) -> Path:
    """Write ``obj`` as indented UTF-8 JSON to ``path`` (temporary file + rename); returns the path.

    Parameters
    ----------
    obj : JSON-like
        Mappings (keys written as strings), lists/tuples, numbers, strings, None; NaN and +-inf become null.
    path : str or Path
    indent : int
        Spaces per nesting level.
    make_parents : bool
        Create missing parent folders first (benchmark result trees); otherwise the folder must exist.
    """
    path = Path(path)
    if make_parents:
        path.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(_finite_or_none(obj), indent=indent, allow_nan=False, ensure_ascii=False) + "\n"
    with atomic_output(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return path
