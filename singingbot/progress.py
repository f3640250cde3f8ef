"""Progress bars on stderr (tqdm), silenced by ``--quiet`` or when ``SINGINGBOT_QUIET=1``."""

import os
from collections.abc import Iterable, Iterator
from typing import TypeVar

from tqdm import tqdm

T = TypeVar("T")


def progress(
    items: Iterable[T], *, total: int | None = None, desc: str = "", quiet: bool = False, unit: str = "frame"
) -> Iterator[T]:
    """Wrap ``items`` in a progress bar unless quiet."""
    quiet = quiet or os.environ.get("SINGINGBOT_QUIET") == "1"
    return iter(tqdm(items, total=total, desc=desc, disable=quiet, unit=unit, leave=False, dynamic_ncols=True))
