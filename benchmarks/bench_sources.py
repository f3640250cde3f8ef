"""Speed of the driving sources: video extraction (frames/s at 480p) and the audio driver (x real time, one core).

Usage: ``python benchmarks/bench_sources.py [--frames 300] [--song-seconds 120]``. Prints numbers; no
assertions (targets: extraction >= 60 fps at 480p, audio driver >= 20x real time on one core).

- extraction: a 640x480 clip of the astronaut photo moving (zoom/rotation/pan), decoded and run through
  :func:`singingbot.sources.extract_video` end to end (decode + FaceLandmarker + detector + gap logic);
  also MediaPipe alone on frames held in memory.
- audio driver: a synthesized sung melody (vowels /a i u o/ with vibrato and pauses), run through
  :func:`singingbot.sources.drive_audio` with the process pinned to one CPU and BLAS threads set to 1.
"""

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import argparse  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import soundfile as sf  # noqa: E402


def make_clip(path: Path, n: int) -> Path:
    from skimage import data, transform

    from singingbot.io.video import Mp4Writer

    img = data.astronaut()
    canvas = np.zeros((480, 640, 3), np.uint8)
    with Mp4Writer(path, 30, 640, 480) as w:
        for i in range(n):
            a = 0.5 - 0.5 * np.cos(2 * np.pi * i / 90)
            tf = transform.SimilarityTransform(
                scale=0.85 + 0.2 * a, rotation=np.radians(-8 + 16 * a), translation=(60 + 40 * a, -20 + 20 * a)
            )
            frame = transform.warp(img, tf.inverse, output_shape=(480, 640), mode="edge")
            canvas[:] = (frame * 255).astype(np.uint8)
            w.write(canvas)
    return path


def make_song(path: Path, seconds: float, sr: int = 44100) -> Path:
    from scipy.signal import lfilter

    formants = {"a": (750, 1200), "i": (300, 2300), "u": (330, 850), "o": (520, 900)}
    rng = np.random.default_rng(0)
    out = []
    total = 0.0
    while total < seconds:
        vowel = "aiuo"[rng.integers(4)]
        f0 = 196.0 * 2 ** (rng.integers(0, 12) / 12)
        dur = float(rng.uniform(0.4, 1.5))
        t = np.arange(int(dur * sr)) / sr
        phase = np.cumsum(f0 * 2 ** (0.4 / 12 * np.sin(2 * np.pi * 5.5 * t))) / sr
        y = lfilter([1.0], [1.0, -0.95], np.diff(np.floor(phase), prepend=0.0))
        for fc in formants[vowel]:
            r = np.exp(-np.pi * 90 / sr)
            y = lfilter([1 - r], [1, -2 * r * np.cos(2 * np.pi * fc / sr), r * r], y)
        y = 0.4 * y / np.abs(y).max() * np.minimum(1, np.minimum(t, t[-1] - t) / 0.03)
        out += [y, np.zeros(int(rng.uniform(0.05, 0.3) * sr))]
        total += dur
    x = np.concatenate(out)[: int(seconds * sr)]
    x = x + 0.01 * rng.standard_normal(len(x))  # a little noise floor, like bleed
    sf.write(str(path), np.stack([x, x], axis=1).astype(np.float32), sr, subtype="PCM_16")
    return path


def bench_extraction(tmp: Path, n: int) -> None:
    from singingbot.io.video import iter_frames
    from singingbot.sources import extract_video
    from singingbot.sources.face_extractor import FaceExtractor

    clip = make_clip(tmp / "bench480.mp4", n)
    frames = [rgb for _, rgb in iter_frames(clip)]
    with FaceExtractor() as fx:
        fx.detect(frames[0], 0)
        t0 = time.perf_counter()
        found = sum(fx.detect(f, 33 * (i + 1)) is not None for i, f in enumerate(frames))
        mp_s = time.perf_counter() - t0
    print(f"MediaPipe FaceLandmarker + detector, 640x480, frames in memory: {n / mp_s:.1f} fps ({found}/{n} faces)")
    t0 = time.perf_counter()
    track = extract_video(clip, quiet=True)
    total = time.perf_counter() - t0
    print(
        f"extract_video end to end (decode + detect + gaps), 640x480, {n} frames: {n / total:.1f} fps "
        f"({track.metadata['frames_detected']} frames with a face; includes ~0.3 s model load)"
    )


def bench_driver(tmp: Path, seconds: float) -> None:
    from singingbot.sources import drive_audio

    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    song = make_song(tmp / "bench_song.wav", seconds)
    drive_audio(song, quiet=True)  # warm up imports
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        drive_audio(song, quiet=True)
        best = min(best, time.perf_counter() - t0)
    print(
        f"drive_audio, {seconds:.0f} s 44.1 kHz stereo song, one core: {best:.2f} s = {seconds / best:.0f}x real time"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--song-seconds", type=float, default=120.0)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        bench_extraction(Path(tmp), args.frames)
        bench_driver(Path(tmp), args.song_seconds)


if __name__ == "__main__":
    main()
