"""Real-time factor of `play` (physics + render + encode) at 256 and 512 px, per-stage split, peak memory.

Usage: MUJOCO_GL=egl python benchmarks/bench_sim.py [--seconds 30] [--sizes 256 512] [--song SONG.wav]
       [--before DIR] [--before-mujoco MJDIR] [--repeat 3] [--demo]

The command track moves all 32 actuators (smooth random walks within each servo's range and slew
limit), so the numbers hold for a fully active face. Prints one line per size; nothing is asserted.
The machine's load average is printed too: on a shared machine other processes slow every stage.

``--before DIR`` compares with another checkout of the project (e.g. ``git archive main | tar -x -C DIR``):
both run as child processes, interleaved (before, after, before, after, ...) ``--repeat`` times, and the
medians and the after/before ratio per size are printed, so a loaded machine slows both sides alike.
``--before-mujoco MJDIR`` puts a folder holding another ``mujoco`` (``pip install --no-deps --target MJDIR
mujoco==4.0.0 mujoco-core==4.0.0``) first on the before side's ``PYTHONPATH``; without ``--before`` both sides
run this checkout, so the ratio is the engine's alone. ``--demo`` also times, on each side and interleaved,
the whole command ``make demo`` runs (``python -m singingbot.sim play`` of the bundled song with ``--motors-out``
and ``--rrd``, start-up included) and says whether the two sides wrote the same video and motor bytes.

``--sky-fill-ab`` plays the same track in this process with the renderer's flat fill of the one-colour skybox
on and off in turn (``--repeat`` pairs, order alternating), and says whether the videos were the same bytes:
the render change alone, measured through the whole pipeline.

Every run prints the machine's speed beside its figures (``benchmarks/machine_speed.py``: a fixed pure-Python
and numpy job, lower is faster), so figures taken at different hours can be compared.
"""

import argparse
import hashlib
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from machine_speed import describe, machine_speed, median_reference, process_cpu_seconds  # noqa: E402

os.environ.setdefault("MUJOCO_GL", "egl")

from singingbot.io.audio import write_wav  # noqa: E402
from singingbot.motor_layout import load_motor_layout  # noqa: E402
from singingbot.sim.hobbs import substeps_for  # noqa: E402
from singingbot.sim.song_video import play_song  # noqa: E402
from singingbot.tracks import MotorTrack  # noqa: E402


def busy_track(seconds: float, fps: float, seed: int = 0) -> MotorTrack:
    """All 32 motors moving: low-passed noise around rest, clipped to [0, 1] and slew-limited."""
    robot = load_motor_layout()
    rng = np.random.default_rng(seed)
    n = int(seconds * fps)
    noise = rng.normal(size=(n, 32))
    kernel = np.hanning(9)
    kernel /= kernel.sum()
    smooth = np.stack([np.convolve(noise[:, j], kernel, mode="same") for j in range(32)], axis=1)
    values = np.clip(robot.rest + 0.8 * smooth, 0, 1)
    step = robot.max_slew_per_s / fps
    for i in range(1, n):
        values[i] = values[i - 1] + np.clip(values[i] - values[i - 1], -step, step)
    return MotorTrack(values, fps)


versions: dict[tuple[str, str], str] = {}
LINE = re.compile(r"(\d+) px: ([\d.]+)x real time.*physics ([\d.]+) ms .*render ([\d.]+) ms, encode ([\d.]+) ms")
PLAYED = re.compile(r"played (\d+) frames \(([\d.]+) s at .* in ([\d.]+) s")


def _tone(path: Path, seconds: float, sr: int = 16000) -> Path:
    """A 220 Hz tone of ``seconds`` written to ``path`` (the song when none is given)."""
    t = np.arange(int(seconds * sr)) / sr
    write_wav(path, (0.2 * np.sin(2 * np.pi * 220 * t)).astype(np.float32), sr)
    return path


def _child_env(src: Path, mujoco_dir: Path | None) -> dict[str, str]:
    """The environment of a child run of checkout ``src`` (``mujoco_dir`` first on its path, if given)."""
    return dict(os.environ, PYTHONPATH=os.pathsep.join(str(p) for p in (mujoco_dir, src) if p is not None))


def _child(src: Path, args: argparse.Namespace, mujoco_dir: Path | None = None) -> dict[int, tuple[float, ...]]:
    """Run ``src``'s bench_sim.py once in a child process; {size: (x real time, physics, render, encode ms)}."""
    cmd = [sys.executable, str(src / "benchmarks" / "bench_sim.py"), "--seconds", str(args.seconds), "--sizes"]
    cmd += [str(s) for s in args.sizes]
    out = subprocess.run(
        cmd, cwd=src, env=_child_env(src, mujoco_dir), capture_output=True, text=True, check=True
    ).stdout
    version = re.search(r"MuJoCo (\S+)", out)
    versions[str(src), str(mujoco_dir)] = version[1] if version else "?"
    return {int(m[1]): tuple(float(x) for x in m.groups()[1:]) for m in LINE.finditer(out)}


def _demo(src: Path, out_dir: Path, mujoco_dir: Path | None = None) -> tuple[float, float, float]:
    """Run ``make demo``'s play command of checkout ``src`` once; (whole command s, frame loop s, song s)."""
    song = src / "singingbot" / "data" / "assets" / "default_song.wav"
    out_dir.mkdir(parents=True, exist_ok=True)
    cmd = [sys.executable, "-m", "singingbot.sim", "play", str(song), "-o", str(out_dir / "robot.mp4")]
    cmd += ["--motors-out", str(out_dir / "motors.csv"), "--rrd", str(out_dir / "trace.rrd")]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=src, env=_child_env(src, mujoco_dir), capture_output=True, text=True, check=True)
    wall = time.perf_counter() - t0
    played = PLAYED.search(proc.stdout + proc.stderr)
    return wall, float(played[3]) if played else float("nan"), float(played[2]) if played else float("nan")


def compare(args: argparse.Namespace) -> int:
    """Interleaved before/after runs of two checkouts; medians and ratios per size."""
    after_src = Path(__file__).resolve().parents[1]
    before_src = args.before or after_src
    runs: dict[str, list[dict[int, tuple[float, ...]]]] = {"before": [], "after": []}
    loads = []
    demos: dict[str, list[tuple[float, float, float]]] = {"before": [], "after": []}
    references: dict[str, list[dict[str, float]]] = {"before": [], "after": []}
    tmp = Path(tempfile.mkdtemp(prefix="bench_sim_demo_"))
    for _ in range(args.repeat):
        for side, src, mj in (("before", before_src, args.before_mujoco), ("after", after_src, None)):
            loads.append(os.getloadavg()[0])
            references[side].append(machine_speed())
            if args.sizes:
                runs[side].append(_child(Path(src), args, mj))
            if args.demo:
                demos[side].append(_demo(Path(src), tmp / side, mj))
    loads.append(os.getloadavg()[0])
    print(
        f"bench_sim --before {before_src} --before-mujoco {args.before_mujoco} (MuJoCo {' / '.join(versions.values())}): "
        f"{args.repeat} interleaved runs per side, {args.seconds:g} s track, "
        f"load average {min(loads):.1f}-{max(loads):.1f}"
    )
    for side, refs in references.items():
        if refs:
            print(f"  machine reference before each {side} run (median of {len(refs)}): {median_reference(refs)}")
    for size in args.sizes:
        med = {side: [statistics.median(r[size][k] for r in rs) for k in range(4)] for side, rs in runs.items() if rs}
        for side in ("before", "after"):
            x, phys, rend, enc = med[side]
            print(
                f"  {size:4d} px {side:6s}: {x:.2f}x real time (median), physics {phys:.1f} ms/frame, render "
                f"{rend:.1f}, encode {enc:.1f} (physics / render {phys / max(rend, 1e-9):.2f})"
            )
        print(
            f"  {size:4d} px after / before: real-time factor x{med['after'][0] / med['before'][0]:.2f}, "
            f"physics ms/frame x{med['after'][1] / med['before'][1]:.2f}, render x{med['after'][2] / med['before'][2]:.2f}, "
            f"encode x{med['after'][3] / med['before'][3]:.2f}"
        )
    if args.demo:
        for side, ds in demos.items():
            wall, loop = statistics.median(d[0] for d in ds), statistics.median(d[1] for d in ds)
            song = ds[0][2]
            print(
                f"  demo {side:6s}: whole command {wall:.2f} s (median of {len(ds)}: "
                f"{', '.join(f'{d[0]:.2f}' for d in ds)}) = {song / wall:.2f}x real time incl. start-up; "
                f"frame loop {loop:.2f} s = {song / loop:.2f}x; start-up and the rest {wall - loop:.2f} s"
            )
        same = all(
            (tmp / "before" / f).read_bytes() == (tmp / "after" / f).read_bytes() for f in ("robot.mp4", "motors.csv")
        )
        print(f"  demo outputs (robot.mp4, motors.csv) of the last runs: {'byte-identical' if same else 'DIFFERENT'}")
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


def sky_fill_ab(args: argparse.Namespace) -> int:
    """The whole play pipeline with the flat sky fill on and off in turn, in this process."""
    from singingbot.sim import render

    init = render.OffscreenRenderer.__init__
    fill = {"on": True}

    def patched(self, *a, **kw):
        init(self, *a, **{**kw, "fill_plain_sky": fill["on"]})

    render.OffscreenRenderer.__init__ = patched
    results: dict[tuple[int, bool], list[tuple[float, ...]]] = {}
    digests: dict[tuple[int, bool], set[str]] = {}
    loads, speeds = [], []
    with tempfile.TemporaryDirectory() as tmp:
        song = _tone(Path(tmp) / "tone.wav", args.seconds)
        track = busy_track(args.seconds, args.fps)
        for r in range(args.repeat):
            for size in args.sizes:
                for on in (True, False) if r % 2 == 0 else (False, True):
                    fill["on"] = on
                    loads.append(os.getloadavg()[0])
                    speeds.append(machine_speed())
                    out = Path(tmp) / f"robot_{size}_{on}.mp4"
                    cpu0 = process_cpu_seconds()
                    res = play_song(song, track, out, size=size, quiet=True)
                    cpu = process_cpu_seconds() - cpu0
                    s = res.seconds
                    per = [1000 * s[k] / res.n_frames for k in ("physics", "render", "encode")]
                    results.setdefault((size, on), []).append((res.realtime_factor, *per, 1000 * cpu / res.n_frames))
                    digests.setdefault((size, on), set()).add(hashlib.sha256(out.read_bytes()).hexdigest())
    render.OffscreenRenderer.__init__ = init
    print(
        f"bench_sim --sky-fill-ab: {args.repeat} alternating pairs per size in one process, {args.seconds:g} s track, "
        f"load average {min(loads):.1f}-{max(loads):.1f}; machine reference median: "
        f"{median_reference(speeds)}"
    )
    for size in args.sizes:
        med = {on: [statistics.median(r[k] for r in results[size, on]) for k in range(5)] for on in (True, False)}
        for on in (False, True):
            x, phys, rend, enc, cpu = med[on]
            print(
                f"  {size:4d} px sky {'fill   ' if on else 'skybox '}: {x:.2f}x real time (median), physics {phys:.1f} "
                f"ms/frame, render {rend:.1f}, encode {enc:.1f}; process CPU {cpu:.1f} ms/frame (all threads)"
            )
        same = digests[size, True] == digests[size, False] and len(digests[size, True]) == 1
        print(
            f"  {size:4d} px fill / skybox: real-time factor x{med[True][0] / med[False][0]:.2f}, render ms/frame "
            f"x{med[True][2] / med[False][2]:.2f}, process CPU x{med[True][4] / med[False][4]:.2f}; videos {'byte-identical' if same else 'DIFFERENT'}"
        )
    return 0


def avatar_ab(args: argparse.Namespace) -> int:
    """``play --side-by-side`` of the bundled song in this process, the avatar posed one frame ahead in its own
    thread or posed and drawn in turn in one thread (as before), alternating; same frames either way."""
    from concurrent.futures import Future

    from singingbot.avatar3d.face_model import load_face_model
    from singingbot.avatar3d.side_by_side import AvatarCompanion
    from singingbot.sim.__main__ import build_parser
    from singingbot.sim.cli import _play_to_files, source_tracks

    class OneThread(AvatarCompanion):
        def submit(self, i: int) -> Future:
            k = min(i, self.track.n_frames - 1)

            def work() -> object:
                posed: Future = Future()
                posed.set_result(self._pose(k))
                return self._draw(posed)

            return self._pool.submit(work)

    song = Path(__file__).resolve().parents[1] / "singingbot" / "data" / "assets" / "default_song.wav"
    results: dict[str, list[tuple[float, float, float]]] = {"one thread": [], "posed ahead": []}
    digests: dict[str, set[str]] = {k: set() for k in results}
    loads, speeds = [], []
    face = load_face_model(None)
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.repeat):
            for mode in ("one thread", "posed ahead") if r % 2 == 0 else ("posed ahead", "one thread"):
                out = Path(tmp) / f"sbs_{mode.replace(' ', '_')}.mp4"
                cli_args = build_parser().parse_args(["play", str(song), "-o", str(out), "--side-by-side", "--quiet"])
                motors, track = source_tracks(cli_args)
                loads.append(os.getloadavg()[0])
                speeds.append(machine_speed())
                cls = OneThread if mode == "one thread" else AvatarCompanion
                companion = cls(track, face, cli_args.size, cli_args.identity)
                cpu0 = process_cpu_seconds()
                try:
                    res = _play_to_files(cli_args, motors, track, companion)
                finally:
                    companion.close()
                cpu = process_cpu_seconds() - cpu0
                results[mode].append((res.realtime_factor, res.seconds["avatar"], 1000 * cpu / res.n_frames))
                digests[mode].add(hashlib.sha256(out.read_bytes()).hexdigest())
    print(
        f"bench_sim --avatar-ab: {args.repeat} alternating runs per mode of play --side-by-side (bundled song), "
        f"load average {min(loads):.1f}-{max(loads):.1f}; machine reference median: "
        f"{median_reference(speeds)}"
    )
    for mode, rs in results.items():
        print(
            f"  {mode:12s}: {statistics.median(r[0] for r in rs):.2f}x real time (median; "
            f"{', '.join(f'{r[0]:.2f}' for r in rs)}), avatar busy {statistics.median(r[1] for r in rs):.1f} s, "
            f"process CPU {statistics.median(r[2] for r in rs):.1f} ms/frame"
        )
    same = len(digests["one thread"] | digests["posed ahead"]) == 1
    print(f"  videos: {'byte-identical' if same else 'DIFFERENT'}")
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=30.0)
    parser.add_argument("--sizes", type=int, nargs="*", default=[256, 512], help="none: with --demo, the demo only")
    parser.add_argument("--fps", type=float, default=30.0)
    parser.add_argument("--song", type=Path, default=None, help="default: a synthetic tone of --seconds")
    parser.add_argument("--before", type=Path, default=None, help="another checkout to compare with (see above)")
    parser.add_argument("--before-mujoco", type=Path, default=None, help="another mujoco for the before side")
    parser.add_argument("--repeat", type=int, default=3, help="interleaved runs per side with --before")
    parser.add_argument("--demo", action="store_true", help="with --before: also time make demo's play command")
    parser.add_argument("--sky-fill-ab", action="store_true", help="flat sky fill on / off in turn (see above)")
    parser.add_argument("--avatar-ab", action="store_true", help="side by side: avatar posed ahead / in one thread")
    args = parser.parse_args()
    if args.sky_fill_ab:
        return sky_fill_ab(args)
    if args.avatar_ab:
        return avatar_ab(args)
    if args.before is not None or args.before_mujoco is not None or args.demo:
        return compare(args)
    with tempfile.TemporaryDirectory() as tmp:
        song = args.song or _tone(Path(tmp) / "tone.wav", args.seconds)
        track = busy_track(args.seconds, args.fps)
        print(
            f"bench_sim: {track.duration:.0f} s track at {args.fps:g} fps, all 32 actuators moving, "
            f"{os.cpu_count()} CPUs, MUJOCO_GL={os.environ['MUJOCO_GL']}, MuJoCo {mujoco.__version__}"
        )
        print("  " + describe(machine_speed()))
        for size in args.sizes:
            result = play_song(song, track, Path(tmp) / f"robot_{size}.mp4", size=size, quiet=True)
            s = result.seconds
            per = {k: 1000 * s[k] / result.n_frames for k in ("physics", "render", "encode")}
            wall = 1000 * s["total"] / result.n_frames
            print(
                f"  {size:4d} px: {result.realtime_factor:.2f}x real time ({s['total']:.1f} s wall, {wall:.1f} ms/frame "
                f"incl. setup) | busy per frame (overlapped in 3 threads): physics {per['physics']:.1f} ms "
                f"({1000 * s['physics'] / result.n_frames / substeps_for(args.fps)[0]:.2f} ms/step), render {per['render']:.1f} ms, "
                f"encode {per['encode']:.1f} ms (physics / render {per['physics'] / max(per['render'], 1e-9):.2f}) | tracking RMS {result.report.rms_error.mean():.3f} | "
                f"load average {os.getloadavg()[0]:.1f}"
            )
        print("  " + describe(machine_speed()))
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"  peak memory (max RSS): {peak_mb:.0f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
