"""Silence the C++ log lines that MediaPipe / LiteRT print on stderr when graphs start and stop.

Those lines ("W0000 ... Sets FaceBlendshapesGraph acceleration", "INFO: Created TensorFlow Lite
XNNPACK delegate", ...) bypass Python's logging and would bury our one-line messages. Set
``SINGINGBOT_NATIVE_LOGS=1`` to see them.
"""

import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def silence_native_stderr() -> Iterator[None]:
    """Point file descriptor 2 at /dev/null for the duration (Python's own ``sys.stderr`` is flushed first)."""
    if os.environ.get("SINGINGBOT_NATIVE_LOGS") == "1":
        yield
        return
    sys.stderr.flush()
    saved = os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)
