"""Shared helpers of the study tests: a synthetic runs folder of tiny mp4s with audio, and a served study."""

import os
import socket
import subprocess
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import httpx
import numpy as np

from singingbot.io.audio import write_wav
from singingbot.io.video import Mp4Writer

ADMIN_TOKEN = "test-admin-token-0123456789"
METHODS = ("rt", "nnr", "zhu", "ours")


def make_runs(folder: Path, methods=METHODS, songs=("clip_a", "clip_b", "clip_c", "clip_d"), seconds=3.0, fps=25.0):
    """``folder/<method>/<song>.mp4``: 64x48 frames whose colour encodes the method and whose bar encodes time,
    with the song's own tone (written by the project's Mp4Writer, as benchmarks/table1.py's runs are)."""
    sr = 16000
    for s_i, song in enumerate(songs):
        t = np.arange(int(seconds * sr)) / sr
        wav = folder / "_songs" / f"{song}.wav"
        write_wav(wav, 0.3 * np.sin(2 * np.pi * (220 + 110 * s_i) * t), sr)
        for m_i, method in enumerate(methods):
            with Mp4Writer(folder / method / f"{song}.mp4", fps, 64, 48, audio=wav) as w:
                for k in range(int(round(seconds * fps))):
                    rgb = np.zeros((48, 64, 3), np.uint8)
                    rgb[..., m_i % 3] = 60 + 40 * m_i
                    rgb[:, : 1 + int(63 * k / (seconds * fps))] = 255
                    w.write(rgb)
    return folder


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def study_command(*args: str) -> list[str]:
    return [sys.executable, "-m", "singingbot.cli", "study", *args]


def child_env() -> dict:
    root = Path(__file__).resolve().parents[1]
    env = {**os.environ, "SINGINGBOT_STUDY_ADMIN_TOKEN": ADMIN_TOKEN, "SINGINGBOT_QUIET": "1"}
    env["PYTHONPATH"] = os.pathsep.join([str(root), env.get("PYTHONPATH", "")])
    return env


def start_server(study: Path, db: Path, port: int) -> subprocess.Popen:
    """``singingbot study serve`` as a child process (this interpreter), waiting until it answers.

    Its output goes to ``<db>.serve.log`` (a pipe nobody reads could fill up and stall the server).
    """
    log = open(db.with_name(db.name + ".serve.log"), "ab")  # closed by stop_server
    proc = subprocess.Popen(
        study_command("serve", str(study), "--db", str(db), "--port", str(port)),
        env=child_env(),
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    proc.log = log
    deadline = time.monotonic() + 180
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            log.close()
            raise RuntimeError(f"server exited {proc.returncode}: {Path(log.name).read_text()}")
        try:
            httpx.get(f"http://127.0.0.1:{port}/", timeout=10.0)
            return proc
        except httpx.TransportError:
            time.sleep(0.2)
    proc.kill()
    log.close()
    raise RuntimeError(f"server did not start within 180 s: {Path(log.name).read_text()}")


def stop_server(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(10)
    proc.log.close()


@contextmanager
def served(study: Path, db: Path):
    port = free_port()
    proc = start_server(study, db, port)
    try:
        yield f"http://127.0.0.1:{port}", proc
    finally:
        stop_server(proc)


_BUILT: dict[str, Path] = {}


def shared_study(tmp_path_factory) -> Path:
    """One 16-question study of 1-s clips made (once per test session) from a synthetic runs folder."""
    if "study" not in _BUILT:
        from singingbot.study import make_study

        root = tmp_path_factory.mktemp("study-kit")
        make_runs(root / "runs")
        make_study(root / "runs", root / "study", questions=16, clip_s=1.0, seed=3, quiet=True)
        _BUILT["study"] = root / "study"
    return _BUILT["study"]
