"""Build a paired dataset in resumable chunks, in parallel (process pool, or Ray as an optional extra).

Layout: the result ``pairs.npz`` plus a folder ``pairs.chunks/`` holding ``plan.json`` (the arguments that fix the
data: n, seed, chunk size, settle time, rig) and one ``chunk_NNNNN.npz`` per finished chunk, each written to a
temporary name and renamed, so an interrupted run never leaves a half chunk. Rerunning with ``resume=True`` skips
finished chunks; the merge concatenates chunks in index order, so the result does not depend on the number of
workers or on which worker computed what. Each worker process opens one rig (sim + extractor) once, in the pool
initializer, and keeps it for all its chunks.
"""

import json
import multiprocessing
import multiprocessing.util
import os
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from singingbot.dataset.collect import chunk_commands, collect_chunk
from singingbot.dataset.pairs import PairedData, load_pairs, save_pairs
from singingbot.dataset.rig import describe
from singingbot.errors import ConfigError, MissingResourceError
from singingbot.io.outputs import TEMP_MARK, write_text
from singingbot.progress import progress

EXECUTORS = ("process", "ray")
_RIG: Any = None  # the current process's rig (set by _init_worker)


@dataclass(frozen=True)
class Plan:
    """What fixes the data: same plan -> same pairs."""

    n: int
    seed: int
    chunk_size: int
    settle_s: float
    rig: str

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
    settle_s: float
    path: str


def chunk_dir_for(out: Path) -> Path:
    return out.with_name(out.stem + ".chunks")


def chunk_path(folder: Path, index: int) -> Path:
    return folder / f"chunk_{index:05d}.npz"


def _init_worker(rig_factory: Callable[[], Any]) -> None:
    global _RIG
    _RIG = rig_factory()


def _init_pool_worker(rig_factory: Callable[[], Any]) -> None:
    """Open this worker process's rig and close it when the worker ends, before the interpreter shuts down.

    Left to the garbage collector at teardown, MediaPipe's ``FaceLandmarker.__del__`` runs after its modules are
    gone and prints "Exception ignored ... TypeError". An ``atexit`` hook is too late as well: MediaPipe closes
    its tasks through a thread pool that refuses work once threading has shut down. multiprocessing's
    finalizers run at the end of the worker's ``Process._bootstrap``, while everything is still alive.
    """
    _init_worker(rig_factory)
    multiprocessing.util.Finalize(None, _close_rig, exitpriority=10)


def _close_rig() -> None:
    global _RIG
    rig, _RIG = _RIG, None
    if rig is not None:
        rig.close()


def _run_chunk(job: ChunkJob) -> tuple[int, int, int, float]:
    """Collect and atomically write one chunk; returns (index, n, n_detected, seconds)."""
    commands = chunk_commands(job.seed, job.index, job.n)
    _RIG.reset()  # same start state for every chunk, whichever worker runs it
    data = collect_chunk(_RIG.sim, _RIG.extractor, commands, job.settle_s, _RIG.clock_ms)
    data.seed = job.seed
    data.meta = {"chunk": job.index, "seconds": data.meta["seconds"], "pid": os.getpid()}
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


def _run_process(jobs: list[ChunkJob], rig_factory: Callable[[], Any], workers: int) -> Any:
    global _RIG
    if workers <= 1:
        _init_worker(rig_factory)
        try:
            for job in jobs:
                yield _run_chunk(job)
        finally:
            _RIG.close()
            _RIG = None
        return
    ctx = multiprocessing.get_context("spawn")  # fresh interpreters: no forked GL/MediaPipe state
    with ProcessPoolExecutor(workers, mp_context=ctx, initializer=_init_pool_worker, initargs=(rig_factory,)) as pool:
        futures = [pool.submit(_run_chunk, job) for job in jobs]
        try:
            for fut in as_completed(futures):
                yield fut.result()
        except BaseException:
            for fut in futures:
                fut.cancel()
            raise


def _run_ray(jobs: list[ChunkJob], rig_factory: Callable[[], Any], workers: int) -> Any:
    try:
        import ray
        from ray.util import ActorPool
    except ImportError:
        raise MissingResourceError("ray is not installed: `pip install 'singingbot[ray]'` for --executor ray") from None
    started_here = not ray.is_initialized()
    if started_here:
        ray.init(num_cpus=max(1, workers), include_dashboard=False, log_to_driver=False)

    @ray.remote
    class Worker:
        def __init__(self, factory: Callable[[], Any]):
            _init_worker(factory)

        def run(self, job: ChunkJob) -> tuple[int, int, int, float]:
            return _run_chunk(job)

    try:
        pool = ActorPool([Worker.remote(rig_factory) for _ in range(max(1, workers))])
        yield from pool.map_unordered(lambda actor, job: actor.run.remote(job), jobs)
    finally:
        if started_here:
            ray.shutdown()


def build_dataset(
    n: int,
    out: str | Path,
    rig_factory: Callable[[], Any],
    workers: int = 2,
    seed: int = 0,
    resume: bool = False,
    chunk_size: int = 100,
    settle_s: float = 0.5,
    executor: str = "process",
    quiet: bool = False,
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
    settle_s : float
        Seconds each command is held before rendering.
    executor : str
        ``process`` (concurrent.futures, spawn) or ``ray`` (local ``ray.init()`` unless already initialized).

    Returns
    -------
    PairedData
        All pairs, in chunk order; ``meta`` holds the plan and timings.
    """
    if n < 1 or chunk_size < 1 or workers < 1:
        raise ConfigError(f"dataset: --n {n}, chunk size {chunk_size}, --workers {workers}: all must be >= 1")
    if executor not in EXECUTORS:
        raise ConfigError(f"dataset --executor {executor!r}: expected one of {', '.join(EXECUTORS)}")
    out = Path(out)
    folder = chunk_dir_for(out)
    plan = Plan(n, seed, chunk_size, float(settle_s), describe(rig_factory))
    done = set(_check_plan(folder, plan, resume))
    jobs = [
        ChunkJob(i, plan.chunk_len(i), seed, plan.settle_s, str(chunk_path(folder, i)))
        for i in range(plan.n_chunks)
        if i not in done
    ]
    t0 = time.perf_counter()
    runner = _run_ray if executor == "ray" else _run_process
    busy = 0.0
    results = runner(jobs, rig_factory, min(workers, len(jobs))) if jobs else iter(())
    for _, _, _, seconds in progress(results, total=len(jobs), desc="dataset chunks", quiet=quiet, unit="chunk"):
        busy += seconds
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
    }
    data = PairedData.concatenate(parts, seed=seed, meta=meta)
    save_pairs(data, out)
    return data
