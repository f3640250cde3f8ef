"""Per-(method, clip) result cache: a run's eval JSON is reused only when its key matches.

The key is the SHA-256 of a canonical JSON of everything that fixes the result (method spec, input file
hashes, sim model hash, metric options), so changing a model, the sim or a song reruns just what it affects.
"""

import hashlib
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from singingbot.io.json_file import write_json


def file_sha256(path: str | Path | None) -> str | None:
    """Hex SHA-256 of a file's bytes; None for None or a missing file."""
    if path is None or not Path(path).is_file():
        return None
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def run_key(parts: Mapping[str, Any]) -> str:
    """Hex SHA-256 of ``parts`` as canonical JSON (sorted keys, no spaces); paths are stringified."""
    text = json.dumps(parts, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def load_cached(path: str | Path, key: str) -> dict | None:
    """The stored result at ``path`` if it exists, parses, and was saved with ``key``; else None."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("bench", {}).get("key") != key:
        return None
    return data


def save_result(path: str | Path, result: Mapping[str, Any], key: str, **info: Any) -> dict:
    """Store ``result`` with ``{"bench": {"key": key, **info}}`` added; returns the stored dict."""
    data = dict(result)
    data["bench"] = {"key": key, **info}
    write_json(data, path, make_parents=True)
    return data
