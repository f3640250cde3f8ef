"""A "rig": one sim plus one face extractor, owned by one worker process for its whole life."""

from typing import Any

from singingbot.native_logs import silence_native_stderr


class IndependentFrames:
    """Reads every frame as the first frame of a new video: re-opens the VIDEO-mode extractor before each detect.

    MediaPipe's VIDEO mode tracks the face from the previous frame's landmarks. Consecutive dataset samples are
    unrelated random poses, and tracking across them loses the face: on 30 random commands a kept-open extractor
    found 20 faces, a fresh one per frame 29. Re-opening costs ~0.05 s per sample; :class:`SimRig` therefore
    uses the extractor's IMAGE running mode, which reads each frame on its own without re-opening
    (``benchmarks/bench_dataset.py`` compares the two). This wrapper stays as that reference method.
    """

    def __init__(self, extractor: Any):
        self.extractor = extractor

    def detect(self, rgb: Any, timestamp_ms: int) -> Any:
        with silence_native_stderr():
            self.extractor.close()
            self.extractor.open()
            return self.extractor.detect(rgb, timestamp_ms)

    def close(self) -> None:
        with silence_native_stderr():
            self.extractor.close()


class SimRig:
    """The ``sim`` robot + ``FaceExtractor``, opened together (MUJOCO_GL should be ``egl`` or ``osmesa``).

    :meth:`reset` puts the sim back to the state its ``connect()`` left (:meth:`SimHobbs.reset`: bit-identical
    to reconnecting, without recompiling the model or re-creating the renderer) so every chunk starts from the
    same state, whichever worker runs it and whatever it ran before.

    Parameters
    ----------
    size : int
        Render size in pixels (square).
    fps : float
        Sim frame rate (``settle`` runs ``seconds * fps`` frames).
    seed : int
        Sim seed.
    reading : str
        ``"image"``: the extractor's IMAGE running mode reads each sample on its own (default);
        ``"reopen"``: the VIDEO-mode extractor re-opened before every sample (:class:`IndependentFrames`).
    """

    def __init__(self, size: int = 256, fps: float = 30.0, seed: int = 0, reading: str = "image"):
        from singingbot.robots import SimHeadConfig, make_robot
        from singingbot.sources.face_extractor import FaceExtractor, FaceExtractorOptions

        if reading not in ("image", "reopen"):
            raise ValueError(f"reading {reading!r}: expected 'image' or 'reopen'")
        self.sim: Any = make_robot("sim", SimHeadConfig(size=size, fps=fps, seed=seed, realtime=False))
        self.sim.connect()
        with silence_native_stderr():
            if reading == "image":
                self.extractor: Any = FaceExtractor(options=FaceExtractorOptions(running_mode="image")).open()
            else:
                self.extractor = IndependentFrames(FaceExtractor().open())
        self.clock_ms = [0]

    def reset(self) -> None:
        self.sim.reset()  # the state connect() left; model and GL context stay open

    def close(self) -> None:
        with silence_native_stderr():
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
