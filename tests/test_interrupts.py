"""A real SIGINT (Ctrl-C) or SIGTERM in the middle of `play`, `drive`, `extract` and `dataset`.

Each test starts the CLI as a child process (``sys.executable``, in its own process group), waits for a sign that the work is under way (the
temporary output file exists, or the progress bar has started), sends the signal to the group (as Ctrl-C in a terminal does, reaching worker processes too), and checks that every final path
holds the old complete file or nothing, that no temporary file is left, and that the message is one line. Inputs are
long enough that the work cannot finish between the sign and the signal.
"""

import argparse
import hashlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from signal_support import default_sigint

from singingbot.dataset.pairs import load_pairs
from singingbot.io.audio import write_wav
from singingbot.io.outputs import TEMP_MARK
from singingbot.io.video import Mp4Writer
from singingbot.motor_layout import load_motor_layout
from singingbot.tracks import MotorTrack, read_blendshape_csv, write_motor_csv

ROOT = Path(__file__).resolve().parents[1]
WAIT_S = 300.0  # the machine may be busy: wait long for the work to start, never for a fixed time


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _temps(folder: Path) -> list[Path]:
    return [p for p in folder.rglob("*") if TEMP_MARK in p.name]


def _start(argv: list[str], tmp_path: Path, env: dict | None = None) -> tuple[subprocess.Popen, Path]:
    err = tmp_path / "stderr.txt"
    full_env = dict(os.environ, PYTHONPATH=str(ROOT), MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"), **(env or {}))
    proc = subprocess.Popen(
        [sys.executable, "-m", "singingbot.cli", *argv],
        cwd=tmp_path,
        env=full_env,
        stdout=subprocess.DEVNULL,
        stderr=open(err, "w"),  # noqa: SIM115 - closed with the child
        preexec_fn=default_sigint,
        start_new_session=True,  # its own process group, so the signal can go to the group like Ctrl-C's
    )
    return proc, err


def _wait_for(proc: subprocess.Popen, ready, what: str) -> None:
    deadline = time.monotonic() + WAIT_S
    while not ready():
        if proc.poll() is not None:
            pytest.fail(f"the command ended (exit {proc.returncode}) before {what}")
        if time.monotonic() > deadline:
            proc.kill()
            pytest.fail(f"timed out waiting for {what}")
        time.sleep(0.05)


def _interrupt(proc: subprocess.Popen, err: Path, sig: int = signal.SIGINT) -> str:
    """Signal the child's whole process group (worker processes included), as a terminal's Ctrl-C does."""
    os.killpg(proc.pid, sig)
    try:
        proc.wait(timeout=WAIT_S)
    except subprocess.TimeoutExpired:
        proc.kill()
        pytest.fail("the command did not stop after the signal")
    return err.read_text()


def _last_line(stderr: str) -> str:
    return stderr.replace("\r", "\n").strip().splitlines()[-1]


def _song(path: Path, seconds: float) -> Path:
    sr = 16000
    t = np.arange(int(seconds * sr)) / sr
    voiced = np.sin(2 * np.pi * 2.0 * t) > 0
    write_wav(path, 0.3 * np.sin(2 * np.pi * 220 * t) * voiced, sr)
    return path


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_during_play_keeps_the_old_mp4_and_leaves_no_rrd(tmp_path, sig):
    song = _song(tmp_path / "song.wav", 40.0)
    rest = load_motor_layout().rest
    write_motor_csv(MotorTrack(np.repeat(rest[None], int(40 * 30), axis=0), 30.0), tmp_path / "m.csv")
    old = tmp_path / "robot.mp4"
    with Mp4Writer(old, 30, 64, 64, audio=song) as w:
        for _ in range(30):
            w.write(np.full((64, 64, 3), 90, np.uint8))
    before = _sha(old)
    argv = ["play", str(song), "--motors", "m.csv", "-o", "robot.mp4", "--size", "64", "--rrd", "run.rrd"]
    argv += ["--motors-out", "cmd.csv"]
    proc, err = _start(argv, tmp_path)
    _wait_for(proc, lambda: any(p.suffix == ".mp4" for p in _temps(tmp_path)), "the temporary mp4 appeared")
    stderr = _interrupt(proc, err, sig)
    assert proc.returncode == (130 if sig == signal.SIGINT else 143), stderr
    assert "Traceback" not in stderr
    assert _last_line(stderr).startswith("singingbot play: ") and "no partial output" in _last_line(stderr)
    assert _sha(old) == before
    assert not (tmp_path / "run.rrd").exists() and not (tmp_path / "cmd.csv").exists()
    assert _temps(tmp_path) == []


@pytest.mark.slow
def test_sigint_during_drive_keeps_the_old_csv(tmp_path):
    song = _song(tmp_path / "song.wav", 900.0)  # 15 minutes: far more work than one progress step
    out = tmp_path / "track.csv"
    out.write_text("old content\n")
    proc, err = _start(["drive", str(song), "-o", str(out)], tmp_path)
    _wait_for(proc, lambda: "drive" in err.read_text() or "%" in err.read_text(), "the progress bar started")
    stderr = _interrupt(proc, err)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr and "interrupted" in _last_line(stderr)
    assert out.read_text() == "old content\n"
    assert _temps(tmp_path) == []


@pytest.mark.slow
def test_sigint_during_extract_leaves_nothing(tmp_path):
    video = tmp_path / "face.mp4"
    with Mp4Writer(video, 30, 64, 64) as w:
        rng = np.random.default_rng(0)
        for _ in range(3000):
            w.write(rng.integers(0, 255, (64, 64, 3), dtype=np.uint8))
    proc, err = _start(["extract", str(video), "-o", "track.csv"], tmp_path)
    _wait_for(proc, lambda: "extract" in err.read_text(), "the progress bar started")
    stderr = _interrupt(proc, err)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr and "interrupted" in _last_line(stderr)
    assert not (tmp_path / "track.csv").exists()
    assert _temps(tmp_path) == []


@pytest.mark.slow
@pytest.mark.parametrize("workers", [1, 2])
def test_sigint_during_dataset_then_resume_continues(tmp_path, workers):
    argv = ["dataset", "--fake", "--n", "400", "--chunk-size", "10", "--workers", str(workers), "-o", "pairs.npz"]
    chunks = tmp_path / "pairs.chunks"
    proc, err = _start(argv, tmp_path, env={"SINGINGBOT_FAKE_DELAY_S": "0.02"})
    _wait_for(proc, lambda: len(list(chunks.glob("chunk_*.npz"))) >= 2, "two chunks were written")
    stderr = _interrupt(proc, err)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr and "interrupted" in _last_line(stderr)
    assert not (tmp_path / "pairs.npz").exists()
    assert _temps(tmp_path) == []
    finished = sorted(chunks.glob("chunk_*.npz"))
    assert 2 <= len(finished) < 40
    for chunk in finished:  # every chunk left is complete
        assert len(load_pairs(chunk)) == 10
    done = subprocess.run(
        [sys.executable, "-m", "singingbot.cli", *argv, "--resume"],
        cwd=tmp_path,
        env=dict(os.environ, PYTHONPATH=str(ROOT)),
        capture_output=True,
        text=True,
        timeout=WAIT_S,
    )
    assert done.returncode == 0, done.stderr
    assert f"{len(finished)} resumed" in done.stderr
    data = load_pairs(tmp_path / "pairs.npz")
    assert len(data) == 400
    fresh = tmp_path / "fresh"
    fresh.mkdir()
    again = subprocess.run(
        [sys.executable, "-m", "singingbot.cli", *argv[:-1], str(fresh / "pairs.npz"), "-q"],
        cwd=tmp_path,
        env=dict(os.environ, PYTHONPATH=str(ROOT)),
        capture_output=True,
        timeout=WAIT_S,
    )
    assert again.returncode == 0
    np.testing.assert_array_equal(load_pairs(fresh / "pairs.npz").weights, data.weights)  # resumed == uninterrupted


@pytest.mark.slow
def test_dataset_workers_close_mediapipe_before_exit(tmp_path):
    """No "Exception ignored in FaceLandmarker.__del__" from the worker processes at exit."""
    argv = ["dataset", "--n", "4", "--chunk-size", "2", "--workers", "2", "--size", "64", "--settle", "0.05"]
    done = subprocess.run(
        [sys.executable, "-m", "singingbot.cli", *argv, "-o", "pairs.npz"],
        cwd=tmp_path,
        env=dict(os.environ, PYTHONPATH=str(ROOT), MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl")),
        capture_output=True,
        text=True,
        timeout=WAIT_S,
    )
    assert done.returncode == 0, done.stderr
    assert "Exception ignored" not in done.stderr and "Traceback" not in done.stderr, done.stderr
    assert len(load_pairs(tmp_path / "pairs.npz")) == 4


def test_extract_reads_back(tmp_path):
    """The atomic CSV writer's output is an ordinary complete file (guards the temp-name/suffix logic)."""
    from singingbot.tracks import BlendshapeTrack, write_blendshape_csv

    track = BlendshapeTrack(np.full((5, 52), 0.25), np.zeros((5, 3)), 30.0)
    write_blendshape_csv(track, tmp_path / "t.csv")
    assert [p.name for p in tmp_path.iterdir()] == ["t.csv"]
    np.testing.assert_allclose(read_blendshape_csv(tmp_path / "t.csv").weights, 0.25)


def test_dataset_removes_temporary_chunks_of_a_killed_worker(tmp_path):
    """A worker killed mid-write (SIGKILL cannot be caught) leaves a temporary chunk; the next run removes it."""
    from singingbot.cli import main

    chunks = tmp_path / "pairs.chunks"
    chunks.mkdir()
    stale = chunks / f".chunk_00001{TEMP_MARK}deadbeef.npz"
    stale.write_bytes(b"half a chunk")
    argv = [
        "dataset",
        "--fake",
        "--n",
        "20",
        "--chunk-size",
        "10",
        "--workers",
        "1",
        "-q",
        "-o",
        str(tmp_path / "pairs.npz"),
    ]
    assert main(argv) == 0
    assert not stale.exists() and sorted(p.name for p in chunks.iterdir()) == [
        "chunk_00000.npz",
        "chunk_00001.npz",
        "plan.json",
    ]


def _wrapped_interrupt(interrupt: KeyboardInterrupt, *, implicit: bool) -> ImportError:
    """An ImportError standing for ``interrupt``, wrapped twice as pybind11 and then a package's import do."""
    try:
        try:
            try:
                raise interrupt
            except KeyboardInterrupt as exc:
                raise ImportError("initialization failed") from exc
        except ImportError as exc:
            if implicit:
                raise ImportError("the package failed to import")  # noqa: B904 - chained by __context__ only
            raise ImportError("the package failed to import") from exc
    except ImportError as exc:
        return exc


@pytest.mark.parametrize("implicit", [False, True], ids=["from", "context"])
def test_an_interrupted_import_is_an_interrupt_however_deep(monkeypatch, capsys, implicit):
    from singingbot import cli
    from singingbot.io.outputs import Terminated
    from singingbot.signals import interrupt_behind

    ctrl_c = KeyboardInterrupt()
    assert interrupt_behind(_wrapped_interrupt(ctrl_c, implicit=implicit)) is ctrl_c
    assert interrupt_behind(ImportError("no module named x")) is None

    def interrupted_import():
        raise _wrapped_interrupt(Terminated(), implicit=implicit)

    monkeypatch.setattr(cli, "build_parser", interrupted_import)
    assert cli.main(["drive", "x.wav"]) == 143
    assert capsys.readouterr().err == "singingbot: terminated (SIGTERM); no partial output was left\n"


@pytest.mark.parametrize("sig, rc", [(signal.SIGINT, 130), (signal.SIGTERM, 143)], ids=["SIGINT", "SIGTERM"])
def test_an_import_error_that_lost_its_interrupt_is_still_the_interrupt(capsys, sig, rc):
    """Was (CI, SIGINT 0.1 s into ``drive``): CPython's PyCapsule_Import turned the Ctrl-C inside numpy's import of
    ``datetime`` into ``ImportError: PyCapsule_Import could not import module "datetime"`` with no cause; the
    command died with numpy's traceback and exit 1. (A command's own lazy imports can meet it too.)"""
    from singingbot.cli import run_guarded
    from singingbot.signals import sigterm_as_interrupt

    def import_interrupted_by_a_real_signal(args):
        try:
            os.kill(os.getpid(), sig)
            time.sleep(5.0)  # the handler raises here
        except KeyboardInterrupt:
            pass  # C code clears the error: no __cause__, no __context__
        else:
            raise AssertionError("the signal never arrived")
        raise ImportError('PyCapsule_Import could not import module "datetime"')

    with sigterm_as_interrupt():
        assert run_guarded("singingbot drive", import_interrupted_by_a_real_signal, None) == rc
    word = "interrupted" if sig == signal.SIGINT else "terminated (SIGTERM)"
    assert capsys.readouterr().err == f"singingbot drive: {word}; no partial output was left\n"

    # the record ends with the block: the next command's own ImportError is its own, raised as it is
    def missing_module(args):
        raise ImportError("No module named 'x'")

    with sigterm_as_interrupt(), pytest.raises(ImportError, match="No module named 'x'"):
        run_guarded("singingbot drive", missing_module, None)


def test_an_ignored_ctrl_c_stays_ignored_inside_sigterm_as_interrupt():
    """A child started with Ctrl-C ignored (see ``sigint_ignored``) must not start acting on it."""
    from singingbot.signals import sigterm_as_interrupt

    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with sigterm_as_interrupt():
            assert signal.getsignal(signal.SIGINT) == signal.SIG_IGN
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)
    finally:
        signal.signal(signal.SIGINT, previous)


def _swallowed(sig: signal.Signals) -> None:
    """Send ``sig`` to this process and swallow the exception its handler raises, as a library's
    ``except ImportError`` around an import it interrupted does."""
    try:
        os.kill(os.getpid(), sig)
        time.sleep(5.0)  # the handler raises here
    except KeyboardInterrupt:
        return
    raise AssertionError("the signal never arrived")


@pytest.mark.parametrize(
    "entry, prog", [("singingbot.cli", "singingbot"), ("singingbot.sim.__main__", "singingbot.sim")]
)
@pytest.mark.parametrize("sig, rc", [(signal.SIGINT, 130), (signal.SIGTERM, 143)], ids=["SIGINT", "SIGTERM"])
def test_a_signal_during_the_start_up_imports_waits_for_them(monkeypatch, capsys, sig, rc, entry, prog):
    """Was (CI and stress runs, SIGINT 0.1-0.3 s into ``drive``): an interrupt raised inside the commands' imports
    was dropped by C code (numpy's datetime capsule: exit 1 with a traceback) or swallowed (importlib's callbacks,
    a library's ``except ImportError``: the command ran on). Now it waits for the imports, then ends the command."""
    import importlib

    cli = importlib.import_module(entry)
    finished = []

    def parser_built_while_signalled():
        os.kill(os.getpid(), sig)
        end = time.perf_counter() + 0.2
        while time.perf_counter() < end:  # more imports: not cut short
            pass
        finished.append(True)
        parser = argparse.ArgumentParser()
        parser.add_argument("rest", nargs="*")
        parser.set_defaults(command="play", func=lambda args: 0)
        return parser

    monkeypatch.setattr(cli, "build_parser", parser_built_while_signalled)
    assert cli.main(["play", "x.wav"]) == rc
    assert finished == [True]
    word = "interrupted" if sig == signal.SIGINT else "terminated (SIGTERM)"
    assert capsys.readouterr().err == f"{prog}: {word}; no partial output was left\n"


@pytest.mark.parametrize("sig, rc", [(signal.SIGINT, 130), (signal.SIGTERM, 143)], ids=["SIGINT", "SIGTERM"])
def test_a_swallowed_interrupt_still_ends_the_command_before_its_output(capsys, tmp_path, sig, rc):
    """An interrupt a library swallowed inside the command: the command runs on, but its output is not renamed
    into place and it ends as interrupted."""
    from singingbot.cli import run_guarded
    from singingbot.io.outputs import write_text
    from singingbot.signals import sigterm_as_interrupt

    out = tmp_path / "track.csv"
    out.write_text("old content\n")

    def command(args):
        _swallowed(sig)
        write_text(out, "new content\n")

    with sigterm_as_interrupt():
        assert run_guarded("singingbot drive", command, None) == rc
    word = "interrupted" if sig == signal.SIGINT else "terminated (SIGTERM)"
    assert capsys.readouterr().err == f"singingbot drive: {word}; no partial output was left\n"
    assert out.read_text() == "old content\n" and sorted(p.name for p in tmp_path.iterdir()) == ["track.csv"]


def test_no_output_is_renamed_into_place_after_a_swallowed_interrupt(tmp_path):
    from singingbot.io.outputs import outputs_together, write_text
    from singingbot.signals import sigterm_as_interrupt

    first, second = tmp_path / "a.txt", tmp_path / "b.txt"
    first.write_text("old a")
    with pytest.raises(KeyboardInterrupt), sigterm_as_interrupt():
        _swallowed(signal.SIGINT)
        write_text(first, "new a")
    with pytest.raises(KeyboardInterrupt), sigterm_as_interrupt(), outputs_together():
        write_text(second, "new b")  # queued
        _swallowed(signal.SIGINT)
    assert first.read_text() == "old a" and not second.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]
    with sigterm_as_interrupt():  # a new block: the old record is gone
        write_text(second, "new b")
    assert second.read_text() == "new b"
