"""Write an output under a temporary name in its own folder, then rename it into place when complete."""

import os
import secrets
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from singingbot.study.errors import StudyInputError


def check_output(path: Path, *, inputs: tuple[Path, ...] = ()) -> None:
    """Refuse, before any work, an output that would overwrite an input or whose folder cannot take it."""
    resolved = path.resolve()
    for item in inputs:
        if item is not None and item.exists() and item.resolve() == resolved:
            raise StudyInputError(f"{path}: is also an input of this command; choose another output file")
    folder = resolved.parent
    if not folder.is_dir():
        raise StudyInputError(f"{path}: folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise StudyInputError(f"{path}: folder {folder} is not writable")
    if path.is_dir():
        raise StudyInputError(f"{path}: is a folder, expected a file name")


@contextmanager
def atomic_path(path: Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path`` (same suffix); rename it to ``path`` if the block succeeds."""
    tmp = path.with_name(f".{path.stem}.partial-{secrets.token_hex(4)}{path.suffix}")
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
