"""A BlendshapeTrack (+ the song) -> an H.264 mp4 of the ICT avatar singing it.

Frames are made in a three-stage pipeline: a worker blends frame i + 1 (numpy releases the GIL) while
this thread uploads and rasterises frame i, and another worker encodes frame i - 1. The mp4 is written
under a temporary name in the output's folder and renamed when complete.
"""

from __future__ import annotations

import os
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from singingbot.avatar3d.face_model import FaceModel, load_face_model
from singingbot.avatar3d.identity import identity_coefficients
from singingbot.avatar3d.renderer import AvatarRenderer, PosedFrame
from singingbot.avatar3d.scene import MSAA_SAMPLES
from singingbot.errors import ConfigError
from singingbot.io.audio import audio_info
from singingbot.io.video import Mp4Writer
from singingbot.progress import progress
from singingbot.tracks import BlendshapeTrack

ORIGIN_TAG = "singingbot avatar3d: 3D ICT-FaceKit avatar"
"""Written as the mp4's ``comment`` tag, so a benchmark can label rows by what made their avatar videos."""


def video_origin(path: str | Path) -> str | None:
    """``"3D ICT avatar (identity K)"`` for videos this module made, else None."""
    import av

    try:
        with av.open(str(path)) as container:
            comment = container.metadata.get("comment", "")
    except Exception:  # noqa: BLE001 - any unreadable file simply has no known origin
        return None
    if not comment.startswith(ORIGIN_TAG):
        return None
    return "3D ICT avatar" + comment[len(ORIGIN_TAG) :]


@dataclass
class AvatarResult:
    """What :func:`render_avatar_video` did: frames, video seconds and busy seconds per stage.

    ``seconds`` has ``blend`` (worker), ``render`` (upload + draw), ``encode`` (worker, with the audio
    mux) and ``total`` (wall clock); the stages overlap, so they can add up to more than ``total``.
    """

    n_frames: int
    duration: float
    seconds: dict[str, float] = field(default_factory=dict)

    @property
    def realtime_factor(self) -> float:
        """Video seconds per wall-clock second (> 1 is faster than real time)."""
        return self.duration / self.seconds["total"] if self.seconds.get("total") else float("nan")


def check_video_output(output: Path, inputs: list[Path]) -> None:
    """The output is an .mp4, is none of the inputs, and its folder exists or can be made (it is made)."""
    if output.suffix.lower() != ".mp4":
        raise ConfigError(f"{output}: -o/--output: expected a .mp4 file name")
    folder = output.parent if str(output.parent) else Path(".")
    if folder.exists() and not folder.is_dir():
        raise ConfigError(f"{output}: {folder} is not a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"{output}: cannot create the output folder {folder} ({exc.strerror})") from None
    for item in inputs:
        if item.exists() and output.exists() and os.path.samefile(item, output):
            raise ConfigError(f"{output}: -o/--output would overwrite the input {item}")


def render_avatar_video(
    track: BlendshapeTrack,
    output: str | Path,
    *,
    song: str | Path | None = None,
    face: FaceModel | str | Path | None = None,
    identity: int = 0,
    size: int = 256,
    fps: float | None = None,
    msaa: int = MSAA_SAMPLES,
    quiet: bool = False,
) -> AvatarResult:
    """Render ``track`` on the ICT avatar into ``output`` (H.264 mp4, ``size`` x ``size``, AAC song).

    Parameters
    ----------
    track : the blendshape track (weights in [0, 1], head pose in radians)
    output : the mp4 to write (its folder is created)
    song : audio muxed into the video (any format :mod:`singingbot.io.audio` reads), or None
    face : a FaceModel, a path (npz or ICT-FaceKit folder) or None for :func:`locate_face_model`'s default
    identity : 0 = ICT's generic face, 1..999 a seeded identity
    size : frame size in pixels (even)
    fps : output frame rate; default the track's (the track is resampled to it)
    msaa : multisampling anti-aliasing samples per pixel (0 = none, the default: the CPU renderer's
        4x multisampling costs ~2x the frame time)
    quiet : no progress bar

    Raises
    ------
    MissingResourceError, FaceModelError : no usable face model
    IdentityError : identity out of range
    ConfigError : bad output name or folder, odd size
    AudioInputError : unreadable song
    """
    output = Path(output)
    check_video_output(output, [Path(song)] if song is not None else [])
    if size % 2 or size < 16:
        raise ConfigError(f"--size: expected an even number of pixels >= 16, got {size}")
    if song is not None:
        audio_info(song)
    model = face if isinstance(face, FaceModel) else load_face_model(face)
    identity_coefficients(identity, model.identity_deltas.shape[0])  # range check before any work
    if fps is not None and abs(fps - track.fps) > 1e-9:
        track = track.resampled(fps)
    n = track.n_frames
    timing = {"blend": 0.0, "render": 0.0, "encode": 0.0}
    t_start = time.perf_counter()
    # Mp4Writer writes a temporary file and renames it onto ``output`` only when complete
    with AvatarRenderer(model, size, identity, samples=msaa) as renderer, ThreadPoolExecutor(max_workers=2) as pool:

        def blend(i: int) -> PosedFrame:
            t0 = time.perf_counter()
            out = renderer.pose(track.weights[i], track.head_pose[i])
            timing["blend"] += time.perf_counter() - t0
            return out

        def encode(writer: Mp4Writer, frame: np.ndarray) -> None:
            t0 = time.perf_counter()
            writer.write(frame)
            timing["encode"] += time.perf_counter() - t0

        tag = {"comment": f"{ORIGIN_TAG} (identity {identity})"}
        with Mp4Writer(output, track.fps, size, size, audio=song, metadata=tag) as writer:
            posed = pool.submit(blend, 0)
            encoding = None
            for i in progress(range(n), total=n, desc="avatar", quiet=quiet):
                frame_data = posed.result()
                if i + 1 < n:
                    posed = pool.submit(blend, i + 1)
                t0 = time.perf_counter()
                renderer.upload(frame_data)
                frame = renderer.draw()
                timing["render"] += time.perf_counter() - t0
                if encoding is not None:
                    encoding.result()
                encoding = pool.submit(encode, writer, frame)
            if encoding is not None:
                encoding.result()
            t_close = time.perf_counter()
        timing["encode"] += time.perf_counter() - t_close
    timing["total"] = time.perf_counter() - t_start
    return AvatarResult(n, n / track.fps, timing)
