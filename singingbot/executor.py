"""Run independent tasks on worker processes: a local process pool, or Ray (one machine or a cluster).

Both ``singingbot dataset`` and ``benchmarks/table1.py`` go through :func:`run_tasks`. Each worker calls
``initializer(*initargs)`` once (e.g. open a sim + extractor, or build the table's methods) and then runs
``func(task)`` for each task it is given; results come back as they finish (unordered), each wrapped in a
:class:`TaskResult` with the worker's pid and its peak resident memory so far.

Ray: ``executor="ray"`` starts a local Ray instance with ``workers`` CPUs unless Ray is already initialized,
or connects to a running cluster with ``ray_address`` (what ``ray.init(address=...)`` takes: ``"auto"``, or
``"HOST:6379"`` of a head started with ``ray start --head``); every node must have this package importable
(the same checkout on ``PYTHONPATH``, or installed). See docs/performance.md.
"""

from __future__ import annotations

import multiprocessing
import multiprocessing.util
import os
import resource
import sys
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from typing import Any

from singingbot.errors import ConfigError, MissingResourceError
from singingbot.signals import sigint_ignored

EXECUTORS = ("process", "ray")


@dataclass(frozen=True)
class TaskResult:
    """One finished task: ``value`` is what ``func`` returned; ``peak_rss_mb`` the worker's max RSS so far (MB)."""

    value: Any
    pid: int
    peak_rss_mb: float


def peak_rss_mb() -> float:
    """This process's peak resident set size in MB (Linux reports ``ru_maxrss`` in kB, macOS in bytes)."""
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return rss / (1 << 20) if sys.platform == "darwin" else rss / 1024


_STATE: dict[str, Any] = {}


def _init(initializer: Callable[..., Any] | None, initargs: tuple) -> None:
    _STATE["ctx"] = initializer(*initargs) if initializer is not None else None


def _init_pool(initializer: Callable[..., Any] | None, initargs: tuple) -> None:
    """Pool-worker initializer: open the context, and close it when the worker ends, before interpreter shutdown.

    Left to the garbage collector at teardown, MediaPipe's ``FaceLandmarker.__del__`` runs after its modules are
    gone and prints "Exception ignored ... TypeError"; an ``atexit`` hook is too late as well (MediaPipe closes
    its tasks through a thread pool that refuses work once threading has shut down). multiprocessing's
    finalizers run at the end of the worker's ``Process._bootstrap``, while everything is still alive.
    """
    _init(initializer, initargs)
    multiprocessing.util.Finalize(None, _close, exitpriority=10)


def worker_context() -> Any:
    """What the ``initializer`` returned in this worker (None without one)."""
    return _STATE.get("ctx")


def _call(func: Callable[[Any], Any], task: Any) -> TaskResult:
    value = func(task)
    return TaskResult(value, os.getpid(), peak_rss_mb())


def _close() -> None:
    ctx = _STATE.pop("ctx", None)
    close = getattr(ctx, "close", None)
    if callable(close):
        close()


def run_tasks(
    func: Callable[[Any], Any],
    tasks: Iterable[Any],
    *,
    workers: int = 2,
    executor: str = "process",
    initializer: Callable[..., Any] | None = None,
    initargs: tuple = (),
    ray_address: str | None = None,
) -> Iterator[TaskResult]:
    """Run ``func(task)`` for every task on ``workers`` workers; yield :class:`TaskResult` as tasks finish.

    Parameters
    ----------
    func : picklable callable (a module-level function); inside it :func:`worker_context` gives the
        initializer's return value.
    tasks : picklable task descriptions
    workers : worker processes (``process``: 1 runs in this process) or Ray actors
    executor : ``"process"`` (spawned interpreters: no forked GL/MediaPipe state) or ``"ray"``
    initializer, initargs : called once per worker; a returned object with ``close()`` is closed at the end
    ray_address : Ray cluster address for ``ray.init(address=...)``; None starts a local instance

    Raises
    ------
    ConfigError
        Unknown executor or ``workers < 1``.
    MissingResourceError
        ``executor="ray"`` without the ``ray`` extra installed.
    """
    if executor not in EXECUTORS:
        raise ConfigError(f"--executor {executor!r}: expected one of {', '.join(EXECUTORS)}")
    if workers < 1:
        raise ConfigError(f"--workers {workers}: must be >= 1")
    tasks = list(tasks)
    if not tasks:
        return
    workers = min(workers, len(tasks))
    if executor == "ray":
        yield from _run_ray(func, tasks, workers, initializer, initargs, ray_address)
    elif workers == 1:
        _init(initializer, initargs)
        try:
            for task in tasks:
                yield _call(func, task)
        finally:
            _close()
    else:
        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(
            workers, mp_context=ctx, initializer=_init_pool, initargs=(initializer, initargs)
        ) as pool:
            with sigint_ignored():  # workers are spawned on submit and inherit it: Ctrl-C stops only this process
                futures = [pool.submit(_call, func, task) for task in tasks]
            try:
                for fut in as_completed(futures):
                    yield fut.result()
            except BaseException:  # an interrupt or a failed task: the remaining tasks are not wanted
                _terminate_workers(pool)
                raise


def _terminate_workers(pool: ProcessPoolExecutor) -> None:
    """SIGTERM every worker of ``pool`` (they ignore SIGINT): an interrupted run ends now, not after its tasks.

    The pool's manager thread then finds its workers gone and fails the pending futures itself. They must not be
    cancelled first: on Python 3.11 the manager then raises ``InvalidStateError`` (a traceback from "Thread-1")
    when it sets the exception of a cancelled future.
    """
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        if process.is_alive():
            process.terminate()


def _run_ray(
    func: Callable[[Any], Any],
    tasks: list[Any],
    workers: int,
    initializer: Callable[..., Any] | None,
    initargs: tuple,
    address: str | None,
) -> Iterator[TaskResult]:
    try:
        import ray
        from ray.util import ActorPool
    except ImportError:
        raise MissingResourceError("ray is not installed: `pip install 'singingbot[ray]'` for --executor ray") from None
    started_here = not ray.is_initialized()
    if started_here:
        if address is not None:
            ray.init(address=address, include_dashboard=False, log_to_driver=False)
        else:
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)

    @ray.remote(num_cpus=1)
    class Worker:
        def __init__(self, init: Callable[..., Any] | None, args: tuple):
            _init(init, args)

        def run(self, task: Any) -> TaskResult:
            return _call(func, task)

        def close(self) -> None:
            _close()

    actors = [Worker.remote(initializer, initargs) for _ in range(workers)]
    try:
        pool = ActorPool(actors)
        yield from pool.map_unordered(lambda actor, task: actor.run.remote(task), tasks)
        ray.get([a.close.remote() for a in actors])
    finally:
        for a in actors:
            ray.kill(a)
        if started_here:
            ray.shutdown()


def summarize_workers(results: Iterable[TaskResult]) -> dict[int, float]:
    """Peak RSS (MB) per worker pid over ``results``."""
    peaks: dict[int, float] = {}
    for r in results:
        peaks[r.pid] = max(peaks.get(r.pid, 0.0), r.peak_rss_mb)
    return peaks
