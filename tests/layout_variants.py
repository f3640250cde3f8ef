"""Robot YAMLs made for a test from the bundled Hobbs layout, changed in one place."""

from collections.abc import Callable
from pathlib import Path

import yaml

from singingbot.paths import configs_dir


def hobbs_variant(tmp_path: Path, edit: Callable[[dict], object], *, name: str = "robot.yaml") -> Path:
    """``singingbot/data/configs/hobbs.yaml`` with ``edit(doc)`` applied to its parsed document, written to
    ``tmp_path / name``; returns that path."""
    doc = yaml.safe_load((configs_dir() / "hobbs.yaml").read_text())
    edit(doc)
    path = tmp_path / name
    path.write_text(yaml.safe_dump(doc))
    return path
