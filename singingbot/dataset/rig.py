"""A "rig": one sim plus one face extractor, owned by one worker process for its whole life."""

import contextlib
import os
import sys
from collections.abc import Iterator
from typing import Any

NATIVE_LOG_ENV = "SINGINGBOT_NATIVE_LOG"


@contextlib.contextmanager
def native_stderr_to(path: str) -> Iterator[None]:
    """Send what native code writes to file descriptor 2 (MediaPipe/LiteRT INFO lines) to ``path`` meanwhile."""
    sys.stderr.flush()
    saved = os.dup(2)
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
    try:
        os.dup2(fd, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(fd)


class IndependentFrames:
    """Reads every frame as the first frame of a new video: re-opens the VIDEO-mode extractor before each detect.

    MediaPipe's VIDEO mode tracks the face from the previous frame's landmarks. Consecutive dataset samples are
    unrelated random poses, and tracking across them loses the face: on 30 random commands a kept-open extractor
    found 20 faces, a fresh one per frame 29. Re-opening costs ~0.05 s per sample and makes each reading depend
    on its own image only. Each re-open makes MediaPipe print ~8 native INFO/WARNING lines; they go to the file
    named by ``$SINGINGBOT_NATIVE_LOG`` (default: discarded) instead of the terminal.
    """

    def __init__(self, extractor: Any):
        self.extractor = extractor
        self.log_path = os.environ.get(NATIVE_LOG_ENV) or os.devnull

    def detect(self, rgb: Any, timestamp_ms: int) -> Any:
        with native_stderr_to(self.log_path):
            self.extractor.close()
            self.extractor.open()
            return self.extractor.detect(rgb, timestamp_ms)

    def close(self) -> None:
        with native_stderr_to(self.log_path):
            self.extractor.close()


class SimRig:
    """``SimHobbs`` + ``FaceExtractor``, opened together (MUJOCO_GL should be ``egl`` or ``osmesa``).

    :meth:`reset` reconnects the sim (fresh physics state at rest) so every chunk starts from the same state,
    whichever worker runs it and whatever it ran before.

    Parameters
    ----------
    size : int
        Render size in pixels (square).
    fps : float
        Sim frame rate (``settle`` runs ``seconds * fps`` frames).
    seed : int
        Sim seed.
    """

    def __init__(self, size: int = 256, fps: float = 30.0, seed: int = 0):
        from singingbot.sim import SimHobbs
        from singingbot.sources.face_extractor import FaceExtractor

        self.sim: Any = SimHobbs(size=size, fps=fps, seed=seed)
        self.sim.connect()
        with native_stderr_to(os.environ.get(NATIVE_LOG_ENV) or os.devnull):
            self.extractor: Any = IndependentFrames(FaceExtractor().open())
        self.clock_ms = [0]

    def reset(self) -> None:
        self.sim.disconnect()
        self.sim.connect()

    def close(self) -> None:
        self.extractor.close()
        self.sim.disconnect()


def describe(factory: Any) -> str:
    """A stable text naming a rig factory (stored in the chunk plan so a resume uses the same rig)."""
    func = getattr(factory, "func", factory)
    args = getattr(factory, "args", ())
    kwargs = getattr(factory, "keywords", {}) or {}
    name = f"{getattr(func, '__module__', '?')}.{getattr(func, '__qualname__', repr(func))}"
    parts = [repr(a) for a in args] + [f"{k}={v!r}" for k, v in sorted(kwargs.items())]
    return f"{name}({', '.join(parts)})"
