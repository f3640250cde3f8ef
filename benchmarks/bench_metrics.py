"""Seconds of evaluation per second of video, per metric of ``singingbot eval``.

Run: ``python benchmarks/bench_metrics.py [--video V.mp4 --audio S.wav [--track T.csv]] [--seconds 10]
[--emotion-model enet_b0_8_va_mtl.onnx]``. Without ``--video`` a moving real face (``skimage.data.astronaut``,
256x256, 30 fps) with a synthetic vocal is generated. Every metric runs alone (``evaluate(metrics=(m,))``)
so its cost is measured on top of the shared decode + MediaPipe pass, which is reported separately.
LSE is timed with randomly initialised SyncNet weights (same compute as ``syncnet_v2.model``).
"""

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np


def make_clip(folder: Path, seconds: float) -> tuple[Path, Path, Path]:
    import cv2
    import skimage.data

    from singingbot.io.audio import write_wav
    from singingbot.io.video import Mp4Writer
    from singingbot.tracks import BlendshapeTrack, write_blendshape_csv
    from singingbot.vocabulary import ARKIT_INDEX

    fps, n = 30, int(30 * seconds)
    img = cv2.resize(skimage.data.astronaut(), (256, 256))
    video = folder / "bench.mp4"
    with Mp4Writer(video, fps, 256, 256) as w:
        for i in range(n):
            m = np.float32([[1, 0, 4 * np.sin(i / 6)], [0, 1, 2 * np.cos(i / 9)]])
            w.write(cv2.warpAffine(img, m, (256, 256), borderMode=cv2.BORDER_REFLECT))
    t = np.arange(int(seconds * 16000)) / 16000
    audio = folder / "bench.wav"
    write_wav(audio, (0.3 * np.sin(2 * np.pi * 220 * t) * (np.sin(2 * np.pi * 1.5 * t) > 0)).astype(np.float32), 16000)
    weights = np.zeros((n, 52))
    weights[:, ARKIT_INDEX["jawOpen"]] = 0.5 + 0.5 * np.sin(np.arange(n) / 5)
    track = folder / "bench.csv"
    write_blendshape_csv(BlendshapeTrack(weights, np.zeros((n, 3)), fps), track)
    return video, audio, track


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--video", type=Path)
    ap.add_argument("--audio", type=Path)
    ap.add_argument("--track", type=Path)
    ap.add_argument("--seconds", type=float, default=10.0, help="length of the generated clip")
    ap.add_argument("--emotion-model", type=Path, help="also time the HSEmotion backend with this ONNX file")
    args = ap.parse_args()

    from singingbot.io.video import video_info
    from singingbot.metrics import evaluate

    with tempfile.TemporaryDirectory() as tmp:
        tmp_path = Path(tmp)
        if args.video is None:
            video, audio, track = make_clip(tmp_path, args.seconds)
        else:
            video, audio, track = args.video, args.audio, args.track
        duration = video_info(video).duration
        runs: list[tuple[str, dict]] = [
            ("envelope_sync", {}),
            ("edr", {"emotion_backend": "facs"}),
            ("edr", {"emotion_backend": "fer"}),
            ("fidelity", {"track": track}),
        ]
        if args.emotion_model is not None:
            runs.append(("edr", {"emotion_model": args.emotion_model}))
        try:
            import torch

            from singingbot.metrics.syncnet_model import SyncNet

            torch.manual_seed(0)
            weights = tmp_path / "syncnet_random.model"
            torch.save(SyncNet().state_dict(), weights)
            runs.append(("lse", {"syncnet_weights": weights}))
        except ImportError:
            print("lse: skipped (torch not installed)")
        print(f"video: {video} ({duration:.2f} s)")
        print(f"{'metric':<50} {'metric s/s':>10} {'shared s/s':>10} {'wall s/s':>9} {'ms/frame':>8}")
        for metric, kw in runs:
            t0 = time.perf_counter()
            res = evaluate(video, audio, metrics=(metric,), **kw)
            wall = time.perf_counter() - t0
            tm = res.timings_s
            shared = tm.get("face_extraction", 0.0) + tm.get("audio", 0.0)
            label = metric if metric != "edr" else f"edr [{getattr(res.value('edr'), 'backend', res.reason('edr'))}]"
            own = tm.get(metric, 0.0)
            ms = 1000.0 * own / max(res.n_frames, 1)
            print(f"{label:<50} {own / duration:>10.3f} {shared / duration:>10.3f} {wall / duration:>9.3f} {ms:>8.2f}")
        print(
            "metric s/s: the metric's own work; shared s/s: MediaPipe extraction + audio load; wall: whole run; "
            "ms/frame: the metric's own work per video frame"
        )


if __name__ == "__main__":
    main()
