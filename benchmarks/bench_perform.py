"""Real-time performance on the simulated head: is every frame sent on time, locked to the song?

Runs what the acceptance of ``singingbot perform`` names,
``perform singingbot/data/assets/default_song.wav --robot sim --audio-out none --record out/live.mp4``, through the same
code as the CLI, and prints the wall time against the song's length, the per-frame send-time jitter
against the schedule (p50 / p99 / max), frames dropped, the physics frame slots the sim missed, how long
the recording took to render after the song, and the load average before and after (the machine is
shared: compare numbers from the same run only). ``--no-sim`` runs the scheduler alone (dry run).

Usage: MUJOCO_GL=egl nice -n 5 python benchmarks/bench_perform.py [--song S.wav] [--fps 30] [--no-sim]
"""

import argparse
import io
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from singingbot.mapping import retarget  # noqa: E402
from singingbot.paths import assets_dir, project_root  # noqa: E402
from singingbot.perform import perform  # noqa: E402
from singingbot.robots import SimHeadConfig, make_robot  # noqa: E402
from singingbot.sources import drive_audio  # noqa: E402


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--song", type=Path, default=assets_dir() / "default_song.wav")
    p.add_argument("--fps", type=float, default=30.0)
    p.add_argument("--record", type=Path, default=project_root() / "out" / "live.mp4")
    p.add_argument("--no-sim", action="store_true", help="scheduler + safety layer only (dry run, nothing moves)")
    args = p.parse_args()
    args.record.parent.mkdir(parents=True, exist_ok=True)
    motors = retarget(drive_audio(args.song, fps=args.fps, quiet=True).resampled(args.fps))
    options = SimHeadConfig(fps=args.fps, record=None if args.no_sim else args.record, record_audio=args.song)
    robot = make_robot("sim", options)
    load_before = os.getloadavg()
    t0 = time.perf_counter()
    ends = {}
    result = perform(
        args.song,
        motors,
        robot,
        audio_out="none",
        dry_run=args.no_sim,
        out=io.StringIO(),
        on_start=lambda: ends.setdefault("start", time.perf_counter()),
    )
    total = time.perf_counter() - t0
    load_after = os.getloadavg()
    s = result.schedule
    p50, p99, pmax = s.jitter_ms()
    print(
        f"song {s.song_s:.2f} s, {s.n_frames} frames at {args.fps:g} fps, robot {'dry run' if args.no_sim else 'sim'}"
    )
    print(
        f"wall (clock start -> song end) {s.wall_s:.3f} s = {100 * (s.wall_s - s.song_s) / s.song_s:+.2f} % of the song"
    )
    print(f"send jitter p50 {p50:.2f} ms, p99 {p99:.2f} ms, max {pmax:.2f} ms; frames dropped {s.dropped}")
    if not args.no_sim:
        print(f"sim physics missed {robot.late_frames} frame slots; total incl. load, ramps, record {total:.1f} s")
    print(f"load average before {load_before[0]:.2f}, after {load_after[0]:.2f} (2 cores)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
