"""Cut one study clip: a time window of a run video with its audio, optionally beside the reference video."""

import tempfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np
from PIL import Image

from singingbot.errors import AudioInputError, VideoInputError
from singingbot.io.audio import load_audio, write_wav
from singingbot.io.video import Mp4Writer, iter_frames, video_info
from singingbot.study.errors import StudyInputError

AUDIO_RATE = Mp4Writer.AUDIO_RATE


def _window(path: Path, fps: float, first: int, n: int) -> Iterator[np.ndarray]:
    """Frames ``first .. first + n - 1`` of a video (indices at ``fps``), the last one repeated if it ends early."""
    last = None
    count = 0
    for t, rgb in iter_frames(path, until_s=(first + n - 1) / fps):
        i = int(round(t * fps))
        if i < first:
            continue
        if count >= n:
            break
        last = rgb
        count += 1
        yield rgb
    if last is None:
        raise StudyInputError(f"{path}: no frames between {first / fps:.2f} s and {(first + n) / fps:.2f} s")
    for _ in range(n - count):
        yield last


def _fit_height(rgb: np.ndarray, height: int) -> np.ndarray:
    """Resize to ``height`` pixels (aspect kept, width rounded to even)."""
    h, w = rgb.shape[:2]
    width = max(2, int(round(w * height / h / 2)) * 2)
    if (h, w) == (height, width):
        return rgb
    return np.asarray(Image.fromarray(rgb).resize((width, height), Image.BILINEAR))


def cut_clip(
    video: str | Path,
    out: str | Path,
    *,
    start_s: float,
    clip_s: float,
    reference: str | Path | None = None,
) -> float:
    """Write ``clip_s`` seconds of ``video`` from ``start_s`` with the same window of its audio track.

    Parameters
    ----------
    video : run video (mp4 with audio); an odd width or height loses its last column or row (H.264 needs even sizes)
    out : mp4 to write (H.264 + AAC); written in place, callers rename a temporary name
    start_s, clip_s : window in seconds
    reference : optional video shown at the left at the same times, scaled to the run video's height

    Returns
    -------
    float
        The clip's length in seconds (frames / fps).
    """
    video, out = Path(video), Path(out)
    try:
        info = video_info(video)
        fps = info.fps
        first, n = int(round(start_s * fps)), int(round(clip_s * fps))
        samples = load_audio(video, sample_rate=AUDIO_RATE)
    except (VideoInputError, AudioInputError) as exc:
        raise StudyInputError(str(exc)) from None
    a = int(round(start_s * AUDIO_RATE))
    excerpt = samples[a : a + int(round(clip_s * AUDIO_RATE))]
    excerpt = np.pad(excerpt, (0, int(round(clip_s * AUDIO_RATE)) - len(excerpt)))
    with tempfile.TemporaryDirectory(prefix="study-clip-") as tmp:
        wav = Path(tmp) / "excerpt.wav"
        write_wav(wav, excerpt, AUDIO_RATE)
        robot = _window(video, fps, first, n)
        refs = None
        # H.264 4:2:0 needs even sizes: an odd-sized run video loses its last column/row
        height, width = info.height - info.height % 2, info.width - info.width % 2
        robot = (rgb[:height, :width] for rgb in robot)
        if reference is not None:
            ref_info = video_info(reference)
            if ref_info.duration + 1e-6 < start_s + clip_s:
                raise StudyInputError(
                    f"{reference}: is {ref_info.duration:.2f} s long, the clip needs {start_s + clip_s:.2f} s"
                )
            refs = _resampled(Path(reference), ref_info.fps, fps, first, n)
            width += _fit_height(np.zeros((ref_info.height, ref_info.width, 3), np.uint8), height).shape[1]
        with Mp4Writer(out, fps, width, height, audio=wav) as writer:
            for rgb in robot:
                if refs is not None:
                    rgb = np.concatenate([_fit_height(next(refs), height), rgb], axis=1)
                writer.write(rgb)
    return n / fps


def _resampled(path: Path, src_fps: float, fps: float, first: int, n: int) -> Iterator[np.ndarray]:
    """The reference frame shown at each of the clip's frame times (nearest earlier frame at ``src_fps``)."""
    frames = iter_frames(path, until_s=(first + n - 1) / fps + 0.5 / src_fps)
    current = None
    upcoming = next(frames, None)
    for k in range(first, first + n):
        t = k / fps
        while upcoming is not None and upcoming[0] <= t + 0.5 / src_fps:
            current = upcoming[1]
            upcoming = next(frames, None)
        if current is None:
            current = upcoming[1]
        yield current
