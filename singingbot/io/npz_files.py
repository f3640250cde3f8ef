"""Tell an .npz file from what users pass instead (a CSV, a text file, junk) before numpy reads it.

``np.load(..., allow_pickle=False)`` on a non-zip file answers with pickle advice, which is wrong for a
CSV passed where an npz belongs; :func:`not_npz_reason` says what the file looks like instead.
"""

from pathlib import Path

ZIP_MAGICS = (b"PK\x03\x04", b"PK\x05\x06")  # an npz is a zip archive (local file header / empty archive)
_PEEK = 64
_SHOWN = 24


def not_npz_reason(path: str | Path) -> str | None:
    """None if ``path`` starts like an npz (zip) archive (or cannot be opened: the caller's reader says why),
    else a few words on what it looks like."""
    try:
        with open(path, "rb") as f:
            head = f.read(_PEEK)
    except OSError:
        return None
    if head[:4] in ZIP_MAGICS:
        return None
    if not head:
        return "the file is empty"
    if head.startswith(b"\x93NUMPY"):
        return "it is a single-array .npy file"
    try:
        text = head.decode("utf-8")
    except UnicodeDecodeError:
        return "it is not a zip archive"
    first = text.splitlines()[0] if text.strip() else text
    shown = first[:_SHOWN] + ("..." if len(first) > _SHOWN else "")
    kind = "a CSV" if "," in first or ";" in first else "a text file"
    return f"it is {kind} starting {shown!r}"
