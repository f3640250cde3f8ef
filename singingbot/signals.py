"""Signal handling for a block of code: one helper for every command that must not be cut short half-way.

Python delivers signals to the main thread only, and only there may handlers be changed, so outside it these
context managers do nothing.

- :func:`sigterm_as_interrupt`: SIGTERM raises :class:`~singingbot.io.outputs.Terminated` (a
  ``KeyboardInterrupt``), so ``kill`` takes the same safe way out as Ctrl-C (temporary outputs removed, the head
  ramped to rest; the CLI exits 143).
- :func:`interrupts_ignored`: Ctrl-C and SIGTERM are *held* (e.g. while the head returns to rest): the block
  runs to its end, then the signal takes effect (KeyboardInterrupt / Terminated), so a Ctrl-C during a clean-up
  is never lost. :func:`interrupt_pending` lets long clean-ups (rendering a recording) cut themselves short.
- :func:`signals_blocked`: Ctrl-C and SIGTERM are blocked in the calling thread and held: child processes
  started inside inherit the blocked mask across exec (they are immune to a Ctrl-C until they choose how to
  handle it), and the signal is acted on in this process when the block ends.
- :func:`sigint_ignored`: Ctrl-C is ignored. Child processes started inside inherit an ignored SIGINT across
  exec, and Python keeps it ignored (it installs its KeyboardInterrupt handler only over the default): a
  terminal's Ctrl-C, which reaches the whole process group, then stops only the parent, which stops its children.
- :func:`interrupt_behind`: the Ctrl-C or SIGTERM an ImportError stands for.
- :func:`raise_recorded_interrupt`: the Ctrl-C or SIGTERM that arrived inside :func:`sigterm_as_interrupt` but whose
  exception was swallowed on the way (C code that drops it, a library's ``except ImportError`` around an import it
  interrupted): no output is renamed into place after one (``io.outputs.RENAME_GUARDS``).
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable, Iterator, Mapping
from contextlib import AbstractContextManager, contextmanager
from typing import Any

from singingbot.io.outputs import RENAME_GUARDS, Terminated

Handler = Callable[[int, Any], Any] | int


@contextmanager
def signal_handlers(handlers: Mapping[signal.Signals, Handler]) -> Iterator[None]:
    """Install ``handlers`` ({signal: handler or ``signal.SIG_IGN``}) for the block; restore the previous ones."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {sig: signal.signal(sig, handler) for sig, handler in handlers.items()}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


_RECEIVED: list[int] = []
"""Ctrl-C and SIGTERM received inside the outermost :func:`sigterm_as_interrupt` block, oldest first."""
_RECORDING = [0]  # nesting of sigterm_as_interrupt blocks


def interrupt_for(signum: int) -> KeyboardInterrupt:
    """The exception a signal raises: :class:`~singingbot.io.outputs.Terminated` for SIGTERM, else
    KeyboardInterrupt."""
    return Terminated() if signum == signal.SIGTERM else KeyboardInterrupt()


def _record_and_interrupt(signum: int, frame: Any) -> None:
    _RECEIVED.append(signum)
    raise interrupt_for(signum)


@contextmanager
def sigterm_as_interrupt() -> Iterator[None]:
    """Inside, SIGTERM raises :class:`~singingbot.io.outputs.Terminated` (see the module docstring).

    Ctrl-C raises KeyboardInterrupt as Python's own handler does (an ignored Ctrl-C stays ignored); both are also
    recorded, for :func:`interrupt_behind`, until the outermost such block ends.
    """
    handlers: dict[signal.Signals, Handler] = {signal.SIGTERM: _record_and_interrupt}
    if threading.current_thread() is threading.main_thread():
        if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
            handlers[signal.SIGINT] = _record_and_interrupt
    if _RECORDING[0] == 0:
        _RECEIVED.clear()
    _RECORDING[0] += 1
    try:
        with signal_handlers(handlers):
            yield
    finally:
        _RECORDING[0] -= 1
        if _RECORDING[0] == 0:
            _RECEIVED.clear()


_HELD: list[int] = []
"""Signals received while held (main thread only), oldest first."""
_DEPTH = [0]  # nesting of holding blocks: only the outermost one acts on a held signal


def interrupt_pending() -> bool:
    """Whether a Ctrl-C or SIGTERM arrived during an :func:`interrupts_ignored` / :func:`signals_blocked` block."""
    return bool(_HELD)


def _hold(signum: int, frame: Any) -> None:
    _HELD.append(signum)


@contextmanager
def interrupts_ignored() -> Iterator[None]:
    """Inside, Ctrl-C and SIGTERM are held and take effect when the block ends (see the module docstring).

    An exception already leaving the block wins (the held signal would only repeat its way out).
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    _DEPTH[0] += 1
    in_flight = False
    try:
        with signal_handlers({signal.SIGINT: _hold, signal.SIGTERM: _hold}):
            try:
                yield
            except BaseException:
                in_flight = True
                raise
    finally:
        _DEPTH[0] -= 1
        if _DEPTH[0] == 0 and _HELD:
            first = _HELD[0]
            _HELD.clear()
            if not in_flight:
                raise interrupt_for(first)


@contextmanager
def signals_blocked() -> Iterator[None]:
    """Inside, Ctrl-C and SIGTERM are blocked in this thread (inherited by children) and held until the end."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    with interrupts_ignored():
        mask = {signal.SIGINT, signal.SIGTERM}
        signal.pthread_sigmask(signal.SIG_BLOCK, mask)
        try:
            yield
        finally:
            signal.pthread_sigmask(signal.SIG_UNBLOCK, mask)  # pending ones run _hold now


def sigint_ignored() -> AbstractContextManager[None]:
    """Inside, Ctrl-C is ignored, also by child processes started there (see the module docstring)."""
    return signal_handlers({signal.SIGINT: signal.SIG_IGN})


def recorded_interrupt() -> KeyboardInterrupt | None:
    """The exception for the first Ctrl-C or SIGTERM recorded inside :func:`sigterm_as_interrupt`, if any."""
    return interrupt_for(_RECEIVED[0]) if _RECEIVED else None


def raise_recorded_interrupt() -> None:
    """Raise the Ctrl-C or SIGTERM recorded inside :func:`sigterm_as_interrupt`, if one was (see the module
    docstring): a signal whose exception some library swallowed (an ``except ImportError`` around an import it
    interrupted) still ends the command before any output is renamed into place."""
    interrupt = recorded_interrupt()
    if interrupt is not None:
        raise interrupt


RENAME_GUARDS.append(raise_recorded_interrupt)


def interrupt_behind(exc: BaseException) -> KeyboardInterrupt | None:
    """The Ctrl-C or SIGTERM an ImportError stands for, if any.

    A compiled module's init that was interrupted is re-raised as an ImportError (pybind11), sometimes wrapped
    again by the package importing it (numpy). Some C code drops the interrupt altogether (CPython's
    ``PyCapsule_Import``: "could not import module", no cause), so inside :func:`sigterm_as_interrupt` an
    ImportError after a recorded signal also stands for that signal.
    """
    seen: set[int] = set()
    cause: BaseException | None = exc
    while cause is not None and id(cause) not in seen:
        if isinstance(cause, KeyboardInterrupt):
            return cause
        seen.add(id(cause))
        cause = cause.__cause__ or cause.__context__
    return recorded_interrupt()
