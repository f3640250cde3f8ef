"""Make the README's three pictures from the bundled song, deterministically.

1. ``strip.png``: frames of the simulated head singing the song (the demo: audio-only driver -> BS2Action
   -> MuJoCo), one per equal slice of the song, each the face most unlike the previous one.
2. ``motor_trace.png``: the song's loudness above the commands of a few motors (the same frames marked).
3. ``edr_hull.png``: the robot video's per-frame valence-arousal points and their EDR hull (``singingbot
   eval`` then ``singingbot eval-plot``).

Only the robot face is shown: renders of the ICT-FaceKit avatar are data derived from the ICT face model,
which this repository does not commit. Same song and seed -> byte-identical PNGs.

Usage: python scripts/make_readme_figures.py [--song SONG.wav] [-o docs/images]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

N_FRAMES = 6
TILE_PX = 160
PALETTE_COLOURS = 96
TRACE_MOTORS = ("jaw_open", "mouth_corner_pull_l", "lip_pucker", "upper_lid_l", "brow_inner_up_l")
PNG_METADATA = {"Software": None}  # no matplotlib version in the file: the bytes depend on the data only


def run_cli(argv: list[str]) -> None:
    """Run one ``singingbot`` command in-process; stop with its message if it fails."""
    from singingbot.cli import main

    code = main(argv)
    if code:
        raise SystemExit(f"make_readme_figures: `singingbot {' '.join(argv)}` exited {code}")


def pick_frames(values: np.ndarray, n: int) -> np.ndarray:
    """``n`` frame indices, one per equal slice of the track (5 % skipped at each end): in each slice the frame
    whose commands differ most from the previous pick's, so the strip shows different faces, not one."""
    lo, hi = int(0.05 * len(values)), int(0.95 * len(values))
    edges = np.linspace(lo, hi, n + 1).astype(int)
    from singingbot.motor_layout import default_layout

    picks = [
        lo + int(np.argmax(values[lo : edges[1], default_layout().motor_index["jaw_open"]]))
    ]  # first: the widest jaw opening
    for a, b in zip(edges[1:-1], edges[2:], strict=True):
        distance = np.abs(values[a:b] - values[picks[-1]]).sum(axis=1)
        picks.append(a + int(np.argmax(distance)))
    return np.array(picks)


def write_strip(video: Path, indices: np.ndarray, out: Path) -> None:
    """Tile the chosen frames of ``video`` side by side, ``TILE_PX`` each, as a palette PNG."""
    from PIL import Image

    from singingbot.io.video import iter_frames

    wanted, tiles = set(int(i) for i in indices), {}
    for i, (_, rgb) in enumerate(iter_frames(video)):
        if i in wanted:
            tiles[i] = Image.fromarray(rgb).resize((TILE_PX, TILE_PX), Image.Resampling.LANCZOS)
    strip = Image.new("RGB", (TILE_PX * len(indices) + 4 * (len(indices) - 1), TILE_PX), "white")
    for k, i in enumerate(indices):
        strip.paste(tiles[int(i)], (k * (TILE_PX + 4), 0))
    strip.save(out)
    to_palette(out, PALETTE_COLOURS)


def write_motor_trace(song: Path, motors_csv: Path, indices: np.ndarray, out: Path) -> None:
    """Loudness of the song (top) and the commands of :data:`TRACE_MOTORS` (bottom) against time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from singingbot.io.audio import load_audio
    from singingbot.tracks import read_motor_csv

    motors = read_motor_csv(motors_csv, quiet=True)
    t = np.arange(motors.n_frames) / motors.fps
    sr = 16000
    audio = load_audio(song, sample_rate=sr)
    hop = sr // 100
    rms = np.sqrt(np.convolve(audio**2, np.ones(hop) / hop, mode="same")[::hop])
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 3.4), dpi=100, sharex=True, height_ratios=(1, 2.6))
    top.fill_between(np.arange(len(rms)) / 100, rms / max(rms.max(), 1e-9), color="0.55", lw=0)
    top.set_ylabel("song\nloudness", fontsize=8)
    top.set_yticks([])
    for name in TRACE_MOTORS:
        bottom.plot(t, motors.motor(name), lw=1.1)
    for i in indices:
        for ax in (top, bottom):
            ax.axvline(t[i], color="0.75", lw=0.7, ls="--", zorder=0)
    bottom.legend(TRACE_MOTORS, fontsize=7, ncol=len(TRACE_MOTORS), loc="upper center", frameon=False)
    bottom.set_ylim(0, 1.12)
    bottom.set_ylabel("motor command [0, 1]", fontsize=8)
    bottom.set_xlabel("song time (s); dashed: the frames above", fontsize=8)
    for ax in (top, bottom):
        ax.tick_params(labelsize=7)
        ax.set_xlim(0, t[-1])
    fig.tight_layout(h_pad=0.3)
    fig.savefig(out, metadata=PNG_METADATA)
    plt.close(fig)
    to_palette(out, 128)


def to_palette(path: Path, colours: int) -> None:
    """Rewrite a PNG with a ``colours``-entry palette (a third of the bytes; plots have few colours)."""
    from PIL import Image

    with Image.open(path) as image:
        rgb = image.convert("RGB")
    rgb.quantize(colours, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE).save(path, optimize=True)


def main(argv: list[str] | None = None) -> int:
    from singingbot.paths import assets_dir

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--song", type=Path, default=assets_dir() / "default_song.wav", help="the song (default: bundled)")
    p.add_argument("-o", "--out-dir", type=Path, default=Path("docs/images"), help="folder for the three PNGs")
    args = p.parse_args(argv)
    args.out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="readme-figures-") as tmp:
        work = Path(tmp)
        video, motors, scores = work / "robot.mp4", work / "motors.csv", work / "eval.json"
        run_cli(["play", str(args.song), "-o", str(video), "--motors-out", str(motors), "--quiet"])
        run_cli(["eval", str(video), "--audio", str(args.song), "--json", str(scores), "--quiet"])
        from singingbot.tracks import read_motor_csv

        indices = pick_frames(read_motor_csv(motors, quiet=True).values, N_FRAMES)
        write_strip(video, indices, args.out_dir / "strip.png")
        write_motor_trace(args.song, motors, indices, args.out_dir / "motor_trace.png")
        run_cli(["eval-plot", str(scores), "-o", str(args.out_dir / "edr_hull.png"), "--labels", "robot", "--quiet"])
        to_palette(args.out_dir / "edr_hull.png", 64)
    for name in ("strip.png", "motor_trace.png", "edr_hull.png"):
        path = args.out_dir / name
        print(f"{path}: {path.stat().st_size / 1024:.0f} KB", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
