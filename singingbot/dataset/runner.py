"""Build a paired dataset in resumable chunks, in parallel (process pool, or Ray as an optional extra).

Layout: the result ``pairs.npz`` plus a folder ``pairs.chunks/`` holding ``plan.json`` (the arguments that fix the
data: n, seed, chunk size, settle time, rig, the order commands are held in) and one ``chunk_NNNNN.npz`` per
finished chunk, each written to a temporary name and renamed, so an interrupted run never leaves a half chunk.
Rerunning with ``resume=True`` skips finished chunks; the merge concatenates chunks in index order, so the result
does not depend on the number of workers or on which worker computed what. Within a chunk the rows are in the
order the commands were held (as drawn, or with ``order="chain"`` a nearest-neighbour chain,
:mod:`singingbot.dataset.order`); ``command_index`` maps each row to its command's position in the generated
sequence. Each worker process opens one rig (sim + extractor) once, in the worker initializer of
:func:`singingbot.executor.run_tasks`, and keeps it for all its chunks.
"""

import json
import os
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from singingbot.dataset.collect import chunk_commands, collect_chunk
from singingbot.dataset.order import ORDERS, visiting_order
from singingbot.dataset.pairs import PairedData, load_pairs, save_pairs
from singingbot.dataset.rig import describe
from singingbot.errors import ConfigError
from singingbot.executor import EXECUTORS, run_tasks, summarize_workers, worker_context
from singingbot.io.outputs import TEMP_MARK, write_text
from singingbot.progress import progress


@dataclass(frozen=True)
class Plan:
    """What fixes the data: same plan -> same pairs."""

    n: int
    seed: int
    chunk_size: int
    settle_s: float | str
    rig: str
    order: str = "generated"

    @property
    def n_chunks(self) -> int:
        return (self.n + self.chunk_size - 1) // self.chunk_size

    def chunk_len(self, i: int) -> int:
        return min(self.chunk_size, self.n - i * self.chunk_size)


@dataclass(frozen=True)
class ChunkJob:
    index: int
    n: int
    seed: int
    settle_s: float | str
    path: str
    first: int = 0
    order: str = "generated"


def chunk_dir_for(out: Path) -> Path:
    return out.with_name(out.stem + ".chunks")


def chunk_path(folder: Path, index: int) -> Path:
    return folder / f"chunk_{index:05d}.npz"


def _run_chunk(job: ChunkJob) -> tuple[int, int, int, float]:
    """Collect and atomically write one chunk (in a worker holding a rig); returns (index, n, n_detected, seconds)."""
    rig = worker_context()
    commands = chunk_commands(job.seed, job.index, job.n)
    order = visiting_order(commands, job.order)
    rig.reset()  # same start state for every chunk, whichever worker runs it
    data = collect_chunk(rig.sim, rig.extractor, commands[order], job.settle_s, rig.clock_ms)
    data.command_index = job.first + order
    data.seed = job.seed
    data.meta = {"chunk": job.index, **data.meta, "pid": os.getpid()}
    save_pairs(data, job.path)
    return job.index, job.n, data.n_detected, data.meta["seconds"]


def _check_plan(folder: Path, plan: Plan, resume: bool) -> list[int]:
    """Create or verify ``plan.json``; return the indices of finished chunks to skip."""
    folder.mkdir(parents=True, exist_ok=True)
    for stale in folder.glob(f".*{TEMP_MARK}*"):  # left by a worker killed mid-write (SIGKILL, or SIGTERM)
        stale.unlink(missing_ok=True)
    plan_file = folder / "plan.json"
    done = sorted(i for i in range(plan.n_chunks) if chunk_path(folder, i).is_file())
    if plan_file.is_file() and not done:
        plan_file.unlink()  # a plan with no finished chunk keeps nothing: a failed start must not block a new run
    if plan_file.is_file():
        try:
            old = json.loads(plan_file.read_text())
        except ValueError:
            old = None
        if not isinstance(old, dict):
            raise ConfigError(f"{plan_file}: not a chunk plan (unreadable JSON); remove the folder to start over")
        old.setdefault("order", "generated")  # plans written before the order was chosen held commands as drawn
        if old != asdict(plan):
            diff = ", ".join(f"{k} {old.get(k)!r} -> {v!r}" for k, v in asdict(plan).items() if old.get(k) != v)
            raise ConfigError(
                f"{folder}: chunks were made with a different plan ({diff}); use the same arguments or remove the folder"
            )
        if done and not resume:
            raise ConfigError(
                f"{folder}: {len(done)} finished chunk(s) from an earlier run; pass --resume to keep them, "
                "or remove the folder to start over"
            )
    else:
        write_text(plan_file, json.dumps(asdict(plan), indent=1) + "\n")
    return done if resume else []


def build_dataset(
    n: int,
    out: str | Path,
    rig_factory: Callable[[], Any],
    *,
    workers: int = 2,
    seed: int = 0,
    resume: bool = False,
    chunk_size: int = 100,
    settle_s: float | str = "still",
    order: str = "generated",
    executor: str = "process",
    quiet: bool = False,
    ray_address: str | None = None,
) -> PairedData:
    """Collect ``n`` pairs into ``out`` (npz); see the module docstring.

    Parameters
    ----------
    n : int
        Number of pairs (> 0).
    out : path
        Result file; chunks go to ``<out stem>.chunks/`` next to it.
    rig_factory : callable
        Picklable zero-argument callable returning an object with ``.sim``, ``.extractor``, ``.clock_ms``,
        ``reset()`` (called before every chunk) and ``close()`` (e.g. ``functools.partial(SimRig, size=256)``);
        called once per worker process.
    workers : int
        Worker processes (1 = in this process).
    chunk_size : int
        Pairs per chunk file (the unit of resuming and of parallel work).
    settle_s : float or "still"
        How long each command is held before rendering: ``"still"`` (default) until the face is still
        (:meth:`singingbot.sim.hobbs.SimHobbs.settle_until_still`: no skin vertex faster than 0.5 mm/s and no servo
        horn faster than 0.005 rad/s over a frame, at most 2 s), or that many seconds.
    order : str
        The order each chunk's commands are held in: ``"generated"`` (default; as drawn) or ``"chain"`` (a
        nearest-neighbour chain that halves each slew ramp, :func:`singingbot.dataset.order.chain_order`; ~2 % less
        physics a sample, and another history for the skin's folds).
        Rows are stored in that order; the result's ``command_index`` gives each row's generated position.
    executor : str
        ``process`` (concurrent.futures, spawn) or ``ray`` (see :func:`singingbot.executor.run_tasks`).
    ray_address : str, optional
        A running Ray cluster for ``executor="ray"`` (``ray.init(address=...)``); default a local instance.

    Returns
    -------
    PairedData
        All pairs, in chunk order; ``meta`` holds the plan, timings and each worker's peak memory (MB).
    """
    if n < 1 or chunk_size < 1 or workers < 1:
        raise ConfigError(f"dataset: --n {n}, chunk size {chunk_size}, --workers {workers}: all must be >= 1")
    if order not in ORDERS:
        raise ConfigError(f"dataset --order {order!r}: expected one of {', '.join(ORDERS)}")
    if executor not in EXECUTORS:
        raise ConfigError(f"dataset --executor {executor!r}: expected one of {', '.join(EXECUTORS)}")
    out = Path(out)
    folder = chunk_dir_for(out)
    settle = "still" if settle_s == "still" else float(settle_s)
    plan = Plan(n, seed, chunk_size, settle, describe(rig_factory), order)
    done = set(_check_plan(folder, plan, resume))
    jobs = [
        ChunkJob(i, plan.chunk_len(i), seed, plan.settle_s, str(chunk_path(folder, i)), i * chunk_size, order)
        for i in range(plan.n_chunks)
        if i not in done
    ]
    t0 = time.perf_counter()
    busy = 0.0
    results = run_tasks(
        _run_chunk, jobs, workers=workers, executor=executor, initializer=rig_factory, ray_address=ray_address
    )
    finished = []
    for res in progress(results, total=len(jobs), desc="dataset chunks", quiet=quiet, unit="chunk"):
        busy += res.value[3]
        finished.append(res)
    wall = time.perf_counter() - t0
    parts = [load_pairs(chunk_path(folder, i)) for i in range(plan.n_chunks)]
    meta = {
        "plan": asdict(plan),
        "chunks_computed": len(jobs),
        "chunks_resumed": len(done),
        "workers": workers,
        "executor": executor,
        "wall_seconds": round(wall, 3),
        "worker_seconds": round(busy, 3),
        "worker_peak_rss_mb": {str(pid): round(mb, 1) for pid, mb in summarize_workers(finished).items()},
    }
    held = [(len(p), p.meta["held_mean_s"]) for p in parts if isinstance(p.meta, dict) and "held_mean_s" in p.meta]
    if held:  # seconds of physics per sample: fixed, or what the stillness criterion took
        meta["held_mean_s"] = round(sum(k * h for k, h in held) / sum(k for k, _ in held), 4)
    data = PairedData.concatenate(parts, seed=seed, meta=meta)
    save_pairs(data, out)
    return data
