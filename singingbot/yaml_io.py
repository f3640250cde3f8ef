"""Strict YAML reading with one-line errors that name the file and the key."""

from pathlib import Path
from typing import Any

import yaml

from singingbot.errors import ConfigError


def load_yaml(path: str | Path) -> Any:
    """Parse a YAML file.

    Raises
    ------
    ConfigError
        If the file is missing, unreadable or not valid YAML (the message gives the line).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"{path}: file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: cannot read: {exc}") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ConfigError(f"{path}: malformed YAML{where}: {problem}") from None


def require_mapping(value: Any, path: Path, key: str) -> dict:
    """Return ``value`` if it is a YAML mapping, else raise a ConfigError naming ``key``."""
    if not isinstance(value, dict):
        raise ConfigError(f"{path}: key '{key}': expected a mapping, got {type(value).__name__}")
    return value


def require_number(value: Any, path: Path, key: str) -> float:
    """Return ``value`` as a finite float, else raise a ConfigError naming ``key``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{path}: key '{key}': expected a number, got {value!r}")
    value = float(value)
    if value != value or value in (float("inf"), float("-inf")):
        raise ConfigError(f"{path}: key '{key}': expected a finite number, got {value!r}")
    return value
