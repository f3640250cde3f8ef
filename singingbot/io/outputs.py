"""Output files: checked before the work starts, written to a temporary name, renamed only when complete.

Every command writes through this module:

- :func:`check_outputs` runs first, before any heavy work. It refuses an output that is the same file as one of
  the command's inputs (resolved paths, or ``os.path.samefile`` for links), an output named twice, a file output
  that is an existing folder, and a folder that does not exist and cannot be created or is not writable (a
  temporary probe file is really created and removed, so the check holds for root too).
- :func:`atomic_output` (or :class:`AtomicFile` for writers that stay open, like the mp4 and rerun writers)
  yields a temporary path in the same folder, with the same suffix (so tools that pick a format from the file
  name still work), and ``os.replace``-s it onto the final name only when the body finished. On any exception,
  ``KeyboardInterrupt`` included (and SIGTERM, which the CLI turns into :class:`Terminated`), the temporary file is
  removed: the final path holds the old complete file or nothing. A Ctrl-C or SIGTERM that some library swallowed
  (see :func:`singingbot.signals.raise_recorded_interrupt`) still stops the rename.

All problems raise :class:`OutputPathError`: one line naming the path and the option. A writer that fails
half-way (a full disk: ``ENOSPC`` from PyAV, a rerun file sink that shut down) is reported through
:meth:`AtomicFile.failed`: the temporary file is removed and the one line says why (``No space left on device``).

- :func:`outputs_together`: inside it, :meth:`AtomicFile.commit` only queues the rename; the queued temporary files
  are renamed one after the other when the block ends normally and all removed when it raises, so a command that
  fails (or is interrupted) after finishing one of its outputs leaves every older output byte-identical. The CLI
  runs commands with several outputs (``play``, ``perform``, ``mirror``, ``eval``) inside it.

Two runs writing the same output at once each write their own temporary name; ``os.replace`` is atomic, so
the final path holds one complete file, the one renamed last, never a mix.
"""

from __future__ import annotations

import errno
import os
import secrets
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from types import TracebackType

from singingbot.errors import SingingBotError

TEMP_MARK = ".tmp-"


class OutputPathError(SingingBotError):
    """An output path cannot be written: same as an input, a folder, or in a folder that is missing or read-only."""


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread by the CLI so that temporary files are cleaned up like on Ctrl-C."""


PathLike = str | os.PathLike[str]

_QUEUES: list[list[AtomicFile]] = []
"""Open :func:`outputs_together` blocks, innermost last: their finished files waiting to be renamed."""


def _same_file(a: Path, b: Path) -> bool:
    if a.resolve() == b.resolve():
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


def _nearest_existing(folder: Path) -> Path:
    """``folder`` or its closest ancestor that exists (as anything: a file ancestor is reported by the caller)."""
    folder = folder.absolute()
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    return folder


def check_folder(folder: PathLike, *, path: PathLike, option: str) -> None:
    """Raise OutputPathError unless ``folder`` exists as a writable folder or can be created.

    ``path`` and ``option`` name the output in the message. Creates nothing that stays: writability is tested by
    creating and removing a probe file in the nearest existing ancestor.
    """
    folder = Path(folder)
    base = _nearest_existing(folder)
    if not base.is_dir():
        raise OutputPathError(f"{path}: {option}: {base} is not a folder")
    try:
        probe = base / f".singingbot-probe-{secrets.token_hex(4)}"
        with open(probe, "xb"):
            pass
        probe.unlink()
    except OSError as exc:
        what = "folder" if base == folder.absolute() else "parent folder"
        why = "files cannot be created there" if exc.errno == errno.ENOENT else exc.strerror
        raise OutputPathError(f"{path}: {option}: cannot write in {what} {base} ({why})") from None


def check_suffix(path: PathLike, *, option: str, suffix: str | tuple[str, ...]) -> None:
    """Raise OutputPathError unless ``path`` ends in ``suffix`` (one, or any of several; case-insensitive).

    The message: ``"<path>: <option>: expected a .mp4 file name"`` (several: ``".png/.pdf/.svg"``).
    """
    allowed = (suffix,) if isinstance(suffix, str) else tuple(suffix)
    if Path(path).suffix.lower() not in allowed:
        raise OutputPathError(f"{path}: {option}: expected a {'/'.join(allowed)} file name")


def check_output(
    path: PathLike,
    *,
    option: str = "-o/--output",
    inputs: Mapping[str, PathLike | None] | None = None,
    folder: bool = False,
    suffix: str | tuple[str, ...] | None = None,
) -> Path:
    """Check one output before the work starts; returns it as a Path.

    Parameters
    ----------
    path : the output file (or, with ``folder=True``, the output folder)
    option : the command-line option that named it, for the message
    inputs : the command's inputs, ``{what: path}`` (``None`` paths are skipped); the output may not be any of them
    folder : the output is a folder (may exist); otherwise it must not be an existing folder
    suffix : the file name must end in it (or in one of them), checked first (:func:`check_suffix`)
    """
    path = Path(path)
    if suffix is not None:
        check_suffix(path, option=option, suffix=suffix)
    for what, source in (inputs or {}).items():
        if source is not None and _same_file(path, Path(source)):
            raise OutputPathError(f"{path}: {option} is also the input {what}; refusing to write over it")
    if folder:
        if path.exists() and not path.is_dir():
            raise OutputPathError(f"{path}: {option}: expected a folder, found a file")
        check_folder(path, path=path, option=option)
    else:
        if path.is_dir():
            raise OutputPathError(f"{path}: {option} is a folder; expected a file name")
        if path.name in ("", ".", ".."):
            raise OutputPathError(f"{path}: {option}: expected a file name")
        check_folder(path.parent, path=path, option=option)
    return path


def check_outputs(
    outputs: Mapping[str, PathLike | None],
    *,
    inputs: Mapping[str, PathLike | None] | None = None,
    folders: tuple[str, ...] = (),
    suffixes: Mapping[str, str | tuple[str, ...]] | None = None,
) -> None:
    """Check all outputs of a command before the work starts: the one output check of every command.

    Parameters
    ----------
    outputs : ``{option: path}``; ``None`` paths (options not given) are skipped
    inputs : ``{what: path}`` of the command's inputs
    folders : the options in ``outputs`` that name folders rather than files
    suffixes : ``{option: ".mp4"}`` (or a tuple of suffixes): the file name each of those options must end in

    Every output's suffix is checked before anything else, so a wrong name is reported first. Then, per output:
    not an input, not named twice, not an existing folder (a file output), its folder writable or creatable.
    """
    suffixes = suffixes or {}
    for option, path in outputs.items():
        if path is not None and option in suffixes:
            check_suffix(path, option=option, suffix=suffixes[option])
    seen: dict[str, Path] = {}
    for option, path in outputs.items():
        if path is None:
            continue
        path = check_output(path, option=option, inputs=inputs, folder=option in folders)
        for other, earlier in seen.items():
            if _same_file(path, earlier):
                raise OutputPathError(f"{path}: {option} is also given as {other}; name two different files")
        seen[option] = path


RENAME_GUARDS: list[Callable[[], None]] = []
"""Called before every rename into place; one that raises stops it and the temporary file is removed
(:mod:`singingbot.signals` adds the interrupt it recorded)."""


def temp_path(path: PathLike) -> Path:
    """A fresh temporary name next to ``path``, keeping its suffix: ``dir/.<stem>.tmp-<random><suffix>``."""
    path = Path(path)
    return path.with_name(f".{path.stem}{TEMP_MARK}{secrets.token_hex(4)}{path.suffix}")


class AtomicFile:
    """A temporary file next to ``path`` that becomes ``path`` on :meth:`commit` and vanishes on :meth:`discard`.

    As a context manager: commit when the body succeeds, discard on any exception (KeyboardInterrupt included).
    Creates the folder if needed. Write to :attr:`tmp`.
    """

    def __init__(self, path: PathLike):
        self.path = Path(path)
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutputPathError(f"{self.path}: cannot create folder {self.path.parent} ({exc.strerror})") from None
        if self.path.is_dir():
            raise OutputPathError(f"{self.path}: is a folder; expected a file name")
        self.tmp = temp_path(self.path)

    def commit(self) -> Path:
        """Rename the finished temporary file onto the final path (queued inside :func:`outputs_together`)."""
        if _QUEUES:
            _QUEUES[-1].append(self)
            return self.path
        return self._rename()

    def _rename(self) -> Path:
        try:
            for guard in RENAME_GUARDS:
                guard()
        except BaseException:
            self.discard()
            raise
        try:
            os.replace(self.tmp, self.path)
        except OSError as exc:
            self.discard()
            raise OutputPathError(f"{self.path}: cannot write ({exc.strerror})") from None
        return self.path

    def discard(self) -> None:
        """Remove the temporary file (if any); the final path is left as it was."""
        try:
            self.tmp.unlink(missing_ok=True)
        except OSError:
            pass

    def failed(self, exc: BaseException) -> OutputPathError:
        """Discard the temporary file; the one-line error to raise for ``exc``, a failure while writing it."""
        self.discard()
        return OutputPathError(f"{self.path}: cannot write ({write_failure_reason(self.path, exc)})")

    def __enter__(self) -> AtomicFile:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if exc_type is None:
            self.commit()
        else:
            self.discard()


@contextmanager
def outputs_together() -> Iterator[None]:
    """Finished outputs are renamed into place only when the block completes (see the module docstring)."""
    queue: list[AtomicFile] = []
    _QUEUES.append(queue)
    try:
        yield
    except BaseException:
        _QUEUES.remove(queue)
        for file in queue:
            file.discard()
        raise
    _QUEUES.remove(queue)
    for i, file in enumerate(queue):
        try:
            file.commit()  # into an enclosing block's queue, or renamed now
        except BaseException:
            for rest in queue[i + 1 :]:
                rest.discard()
            raise


def write_failure_reason(path: PathLike, exc: BaseException) -> str:
    """Why writing ``path`` failed, in words: the OS reason, else ``No space left on device`` when its folder's
    file system is full (writers such as rerun's lose the errno), else the exception's first line."""
    reason = getattr(exc, "strerror", None)
    if reason:
        return str(reason)
    try:
        st = os.statvfs(Path(path).absolute().parent)
        if st.f_bavail * st.f_frsize < 1 << 20:
            return os.strerror(errno.ENOSPC)
    except OSError:
        pass
    text = str(exc).strip().splitlines()
    return text[0] if text else type(exc).__name__


@contextmanager
def atomic_output(path: PathLike) -> Iterator[Path]:
    """``with atomic_output(path) as tmp:`` write ``tmp``; it replaces ``path`` only if the body completes.

    An OSError while writing is reported as OutputPathError naming ``path``.
    """
    file = AtomicFile(path)
    try:
        yield file.tmp
    except OSError as exc:
        raise file.failed(exc) from None
    except BaseException:
        file.discard()
        raise
    file.commit()


def write_text(path: PathLike, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically; returns the path."""
    with atomic_output(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)
