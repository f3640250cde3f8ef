"""Signal handling for a block of code: one helper for every command that must not be cut short half-way.

Python delivers signals to the main thread only, and only there may handlers be changed, so outside it these
context managers do nothing.

- :func:`sigterm_as_interrupt`: SIGTERM raises :class:`~singingbot.io.outputs.Terminated` (a
  ``KeyboardInterrupt``), so ``kill`` takes the same safe way out as Ctrl-C (temporary outputs removed, the head
  ramped to rest; the CLI exits 143).
- :func:`interrupts_ignored`: Ctrl-C and SIGTERM are ignored (e.g. while the head returns to rest).
- :func:`sigint_ignored`: Ctrl-C is ignored. Child processes started inside inherit an ignored SIGINT across
  exec, and Python keeps it ignored (it installs its KeyboardInterrupt handler only over the default): a
  terminal's Ctrl-C, which reaches the whole process group, then stops only the parent, which stops its children.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable, Iterator, Mapping
from contextlib import AbstractContextManager, contextmanager
from typing import Any

from singingbot.io.outputs import Terminated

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


def raise_terminated(signum: int, frame: Any) -> None:
    """A signal handler that raises :class:`~singingbot.io.outputs.Terminated`."""
    raise Terminated()


def sigterm_as_interrupt() -> AbstractContextManager[None]:
    """Inside, SIGTERM raises :class:`~singingbot.io.outputs.Terminated` (see the module docstring)."""
    return signal_handlers({signal.SIGTERM: raise_terminated})


def interrupts_ignored() -> AbstractContextManager[None]:
    """Inside, Ctrl-C and SIGTERM are ignored."""
    return signal_handlers({signal.SIGINT: signal.SIG_IGN, signal.SIGTERM: signal.SIG_IGN})


def sigint_ignored() -> AbstractContextManager[None]:
    """Inside, Ctrl-C is ignored, also by child processes started there (see the module docstring)."""
    return signal_handlers({signal.SIGINT: signal.SIG_IGN})
