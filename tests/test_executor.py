"""singingbot.executor: the same tasks on a process pool, in-process, on local Ray and on a Ray cluster."""

import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from signal_support import default_sigint

from singingbot.errors import ConfigError
from singingbot.executor import run_tasks, summarize_workers, worker_context

ROOT = Path(__file__).resolve().parents[1]


class Offset:
    """A worker context: adds a fixed offset; counts its own close()."""

    def __init__(self, offset: int):
        self.offset = offset

    def close(self) -> None:
        pass


def add_offset(x: int) -> tuple[int, int]:
    return x + worker_context().offset, os.getpid()


@pytest.mark.parametrize("workers", [1, 2])
def test_process_pool_runs_every_task_once_with_the_initializer(workers):
    results = list(run_tasks(add_offset, range(6), workers=workers, initializer=Offset, initargs=(100,)))
    assert sorted(r.value[0] for r in results) == [100, 101, 102, 103, 104, 105]
    assert all(r.pid == r.value[1] for r in results)
    pids = {r.pid for r in results}
    assert (pids == {os.getpid()}) if workers == 1 else (os.getpid() not in pids and 1 <= len(pids) <= 2)
    peaks = summarize_workers(results)
    assert set(peaks) == pids and all(20 < mb < 4000 for mb in peaks.values())


def test_bad_executor_and_workers_are_one_line_errors():
    with pytest.raises(ConfigError, match=r"--executor 'dask': expected one of process, ray"):
        list(run_tasks(add_offset, [1], executor="dask"))
    with pytest.raises(ConfigError, match=r"--workers 0: must be >= 1"):
        list(run_tasks(add_offset, [1], workers=0))
    assert list(run_tasks(add_offset, [])) == []


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture()
def ray_cluster(tmp_path_factory):
    """A one-node Ray cluster started with `ray start --head --block` (our own process group), stopped after."""
    pytest.importorskip("ray", reason="ray not installed (optional extra 'ray')")
    ray_cli = Path(sys.executable).parent / "ray"
    if not ray_cli.is_file():
        pytest.skip(f"no ray command next to {sys.executable}")
    port = _free_port()
    temp = Path("/tmp") / f"sbray{os.getpid()}"  # Ray's socket paths must stay short
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), str(ROOT / "tests")]), RAY_USAGE_STATS_ENABLED="0")
    proc = subprocess.Popen(
        [str(ray_cli), "start", "--head", "--block", f"--port={port}", "--num-cpus=2", "--include-dashboard=false",
         "--node-ip-address=127.0.0.1", f"--temp-dir={temp}", "--disable-usage-stats"],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True,
    )  # fmt: skip
    address = f"127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if proc.poll() is not None:
                pytest.fail(f"ray start exited: {proc.stderr.read().decode()[-500:]}")
            with socket.socket() as s:
                if s.connect_ex(("127.0.0.1", port)) == 0:
                    break
            time.sleep(0.5)
        else:
            pytest.fail("the Ray head did not open its port within 120 s")
        yield address
    finally:
        os.killpg(proc.pid, 15)  # --block: the head tears its node down on SIGTERM
        try:
            proc.wait(60)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, 9)
            proc.wait()
        shutil.rmtree(temp, ignore_errors=True)


@pytest.mark.slow
def test_ray_cluster_address_runs_the_same_tasks(ray_cluster):
    import ray

    results = list(
        run_tasks(
            add_offset, range(6), workers=2, executor="ray", initializer=Offset, initargs=(7,), ray_address=ray_cluster
        )
    )
    assert not ray.is_initialized()  # we connected, so we disconnected
    assert sorted(r.value[0] for r in results) == [7, 8, 9, 10, 11, 12]
    assert os.getpid() not in {r.pid for r in results}  # ran in the cluster's worker processes
    assert all(r.peak_rss_mb > 20 for r in results)


_INTERRUPTED_RUN = """
import sys, time
from pathlib import Path
from singingbot.executor import run_tasks

def work(task):
    folder, name, seconds = task
    Path(folder, name + ".started").touch()
    time.sleep(seconds)
    Path(folder, name + ".done").touch()
    return name

if __name__ == "__main__":
    try:
        for result in run_tasks(work, [(sys.argv[1], "long", 60.0), (sys.argv[1], "quick", 0.0)], workers=2):
            print(result.value, flush=True)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        sys.exit(130)
"""


def test_ctrl_c_to_the_group_stops_the_pool_now_without_worker_tracebacks(tmp_path):
    """Ctrl-C reaches every process of the group: one worker idle (waiting for work), one mid-task.

    Workers must not print a KeyboardInterrupt traceback of their own, and the run must end without waiting
    for the 60 s task (its ``.done`` marker never appears).
    """
    script = tmp_path / "run.py"
    script.write_text(_INTERRUPTED_RUN)
    proc = subprocess.Popen(
        [sys.executable, str(script), str(tmp_path)],
        env=dict(os.environ, PYTHONPATH=str(ROOT)),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        preexec_fn=default_sigint,
    )
    deadline = time.monotonic() + 300
    while not ((tmp_path / "quick.done").exists() and (tmp_path / "long.started").exists()):
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.05)
    time.sleep(0.5)  # let the quick worker return to waiting on the call queue
    os.killpg(proc.pid, signal.SIGINT)
    try:
        out, err = proc.communicate(timeout=50)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        pytest.fail("the run did not stop after Ctrl-C")
    assert proc.returncode == 130, err
    assert "Traceback" not in err and err.strip().splitlines()[-1] == "interrupted"
    assert not (tmp_path / "long.done").exists()
