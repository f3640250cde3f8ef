"""The cells of a track CSV: rows read, header columns checked, cells parsed as finite numbers.

Every message names the file, the column as the file spells it and the position as ``row N`` (the file's
line; the header is row 1).
"""

import csv
from pathlib import Path

import numpy as np

from singingbot.errors import InvalidTrackError, TrackFormatError

_NAME_CHARS = 40


def read_rows(path: Path) -> tuple[list[str], list[list[str]]]:
    """The header (cells stripped) and the non-blank data rows of a comma-separated file.

    Raises
    ------
    TrackFormatError
        Missing or unreadable file, no data row, or a header that is one column of names split by another
        delimiter.
    """
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:
            rows = [r for r in csv.reader(f) if r and any(c.strip() for c in r)]
    except FileNotFoundError:
        raise TrackFormatError(f"{path}: file not found") from None
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise TrackFormatError(f"{path}: cannot read as CSV: {exc}") from None
    if not rows:
        raise TrackFormatError(f"{path}: empty file; expected a header row and at least one data row")
    header = [c.strip() for c in rows[0]]
    if len(header) == 1:
        for delimiter, name in ((";", "semicolon"), ("\t", "tab"), ("|", "pipe")):
            if header[0].count(delimiter) >= 2:
                raise TrackFormatError(
                    f"{path}: the header is one column of {name}-separated names; this reader needs "
                    f"comma-separated values (save the file with ',' as the delimiter)"
                )
    if len(rows) < 2:
        raise TrackFormatError(f"{path}: header only; expected at least one data row")
    return header, rows[1:]


def short_name(name: str) -> str:
    """``name`` cut to 40 characters for a message."""
    return name if len(name) <= _NAME_CHARS else name[: _NAME_CHARS - 3] + "..."


def some_names(names: list[str]) -> str:
    """The first five of ``names``, comma-separated, ``...`` when there are more."""
    return ", ".join(short_name(n) for n in names[:5]) + (" ..." if len(names) > 5 else "")


def check_duplicates(path: Path, header: list[str]) -> None:
    """Refuse a header that names one column twice."""
    seen: dict[str, int] = {}
    for j, name in enumerate(header):
        if name in seen:
            raise TrackFormatError(
                f"{path}: duplicated column '{short_name(name)}' (columns {seen[name] + 1} and {j + 1}); "
                "each column may appear once"
            )
        seen[name] = j


def to_float(path: Path, header: list[str], rows: list[list[str]], *, first_col: int = 0) -> np.ndarray:
    """Cells from column ``first_col`` on as float64, shape (rows, columns - first_col); every cell finite."""
    n = len(header)
    out = np.empty((len(rows), n - first_col))
    for i, row in enumerate(rows):
        if len(row) != n:
            raise TrackFormatError(f"{path}: row {i + 2} has {len(row)} cells, expected {n}")
        for j in range(first_col, n):
            try:
                out[i, j - first_col] = float(row[j])
            except ValueError:
                raise TrackFormatError(
                    f"{path}: row {i + 2}, column '{header[j]}': expected a number, got {row[j]!r}"
                ) from None
    bad = ~np.isfinite(out)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise TrackFormatError(
            f"{path}: row {i + 2}, column '{header[j + first_col]}': value is {out[i, j]}, expected a finite number"
        )
    return out


def check_unit_rows(path: Path, header: list[str], data: np.ndarray, cols: list[int], *, tol: float = 1e-6) -> None:
    """Values of ``cols`` outside [0, 1]: refused naming the file's row and column (before any resampling)."""
    block = data[:, cols]
    bad = (block < -tol) | (block > 1 + tol)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise InvalidTrackError(
            f"{path}: row {i + 2}, column '{header[cols[j]]}': value {block[i, j]:.6g} is outside [0, 1]"
        )
