"""A fixed workload timed beside every benchmark figure, so figures from different hours can be compared.

This machine's speed drifts through the day (other jobs, shared cores, frequency): a figure means little
without the speed of the machine when it was taken. :func:`machine_speed` times two fixed jobs, best of
``repeat``: a pure-Python loop (interpreter speed, what start-up and the Python glue pay) and numpy
element-wise float64 work on 2 M values (memory and SIMD on one thread, what MuJoCo and llvmpipe pay; no BLAS,
whose threads would measure the other jobs instead). Lower is faster; a figure taken
when the reference was 1.5x its quiet value was taken on a machine 1.5x slower.

Usage: python benchmarks/machine_speed.py [--repeat 3]
"""

import argparse
import os
import resource
import statistics
import sys
import time

import numpy as np


def _python_loop() -> int:
    total = 0
    for i in range(1_000_000):
        total += i * i % 7
    return total


def machine_speed(*, repeat: int = 3) -> dict[str, float]:
    """{"python_ms": pure-Python loop, "numpy_ms": 10 passes over 2 M float64, "load": 1-min load average}."""
    x = np.random.default_rng(0).random(2_000_000)
    py, nump = [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        _python_loop()
        t1 = time.perf_counter()
        for _ in range(10):
            np.sqrt(x * x + 1.0).sum()
        t2 = time.perf_counter()
        py.append(t1 - t0)
        nump.append(t2 - t1)
    return {"python_ms": 1000 * min(py), "numpy_ms": 1000 * min(nump), "load": os.getloadavg()[0]}


def describe(speed: dict[str, float]) -> str:
    """One line: ``machine reference: python loop 61.2 ms, numpy 10x 2M sqrt 9.8 ms (load 1.2)``."""
    return (
        f"machine reference: python loop {speed['python_ms']:.1f} ms, numpy 10x 2M sqrt {speed['numpy_ms']:.1f} ms "
        f"(load {speed['load']:.1f})"
    )


def median_reference(speeds: list[dict[str, float]]) -> str:
    """``python loop 61.2 ms, numpy 9.8 ms``: the medians of several :func:`machine_speed` results."""
    python_ms = statistics.median(x["python_ms"] for x in speeds)
    numpy_ms = statistics.median(x["numpy_ms"] for x in speeds)
    return f"python loop {python_ms:.1f} ms, numpy {numpy_ms:.1f} ms"


def process_cpu_seconds() -> float:
    """User + system CPU time of this process so far, all threads, in seconds."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="best of this many timings (default 3)")
    print(describe(machine_speed(repeat=parser.parse_args().repeat)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
