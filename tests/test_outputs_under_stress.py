"""Outputs under stress: a failed or interrupted run leaves every older output byte-identical, a full disk is one
line with nothing left behind, two runs writing one file leave one complete file, and Ctrl-C/SIGTERM exit
130/143 at any moment from start-up to the last write."""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from media_corpus import faceless_clip
from signal_support import default_sigint

from singingbot.cli import main
from singingbot.io.audio import write_wav
from singingbot.io.outputs import TEMP_MARK
from singingbot.io.video import Mp4Writer

ROOT = Path(__file__).resolve().parents[1]
FPS = 30.0


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _temps(folder: Path) -> list[Path]:
    return [p for p in folder.rglob("*") if TEMP_MARK in p.name]


def _song(path: Path, seconds: float, sr: int = 16000) -> Path:
    t = np.arange(int(seconds * sr)) / sr
    write_wav(path, 0.3 * np.sin(2 * np.pi * 220 * t) * (np.sin(2 * np.pi * 2 * t) > 0), sr)
    return path


def _old_video(path: Path) -> str:
    with Mp4Writer(path, FPS, 64, 64) as w:
        for k in range(10):
            w.write(np.full((64, 64, 3), 20 * k, np.uint8))
    return _sha(path)


def _child(argv: list[str], cwd: Path) -> tuple[subprocess.Popen, Path]:
    err = cwd / "stderr.txt"
    proc = subprocess.Popen(
        [sys.executable, "-m", "singingbot", *argv],
        cwd=cwd,
        env=dict(os.environ, PYTHONPATH=str(ROOT), MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl")),
        stdout=subprocess.DEVNULL,
        stderr=open(err, "w"),  # noqa: SIM115 - closed with the child
        preexec_fn=default_sigint,
        start_new_session=True,
    )
    return proc, err


@pytest.mark.slow
@pytest.mark.parametrize("extra", [["--lockstep"], ["--audio-out", "none"]], ids=["lockstep", "realtime"])
def test_failed_mirror_keeps_the_users_recording(tmp_path, capsys, extra):
    """Was: the real-time run deleted an existing OUT.mp4 when it failed (no face in the stream, exit 2)."""
    blank = faceless_clip(tmp_path / "blank.mp4", fps=FPS)
    out, trace = tmp_path / "OUT.mp4", tmp_path / "trace.rrd"
    before = _old_video(out)
    trace.write_bytes(b"an older trace")
    rc = main(["mirror", "--stream", str(blank), "--record", str(out), "--rrd", str(trace), *extra, "-q"])
    assert rc == 2
    assert (
        capsys.readouterr().err.strip()
        == "singingbot mirror: error: stream blank.mp4: no face in the first 3 s of frames"
    )
    assert _sha(out) == before and trace.read_bytes() == b"an older trace"
    assert _temps(tmp_path) == []


@pytest.mark.slow
@pytest.mark.parametrize(
    "sig, after",
    [(signal.SIGINT, "start"), (signal.SIGTERM, "start"), (signal.SIGINT, "song"), (signal.SIGTERM, "song")],
)
def test_interrupted_perform_keeps_record_and_achieved(tmp_path, sig, after):
    """Was: the interrupted run replaced both with partial files and said "no partial output was left"."""
    song = _song(tmp_path / "song.wav", 8.0)
    record, achieved = tmp_path / "live.mp4", tmp_path / "achieved.csv"
    before = _old_video(record)
    achieved.write_text("an older achieved track\n")
    argv = ["perform", str(song), "--robot", "sim", "--audio-out", "none", "--record", str(record)]
    proc, err = _child([*argv, "--achieved-out", str(achieved), "--size", "64"], tmp_path)
    deadline = time.monotonic() + 300
    if after == "song":
        while " started on sim " not in err.read_text():
            assert proc.poll() is None, err.read_text()
            assert time.monotonic() < deadline
            time.sleep(0.05)
        time.sleep(1.0)
    else:
        time.sleep(1.5)  # importing, making the driver's track or starting the physics process
    os.killpg(proc.pid, sig)
    proc.wait(timeout=300)
    text = err.read_text()
    # 130/143, or killed by the signal itself (the shell shows 130/143 too): Python ends that way when a Ctrl-C
    # interrupted code an extension ran at import time, even after our one line
    assert proc.returncode in ((130, -signal.SIGINT) if sig == signal.SIGINT else (143, -signal.SIGTERM)), text
    assert "Traceback" not in text
    assert _sha(record) == before and achieved.read_text() == "an older achieved track\n"
    assert _temps(tmp_path) == []


def _mount_tmpfs(folder: Path, size: str) -> bool:
    folder.mkdir()
    try:
        done = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(folder)], capture_output=True)
    except OSError:
        return False
    return done.returncode == 0


@pytest.fixture
def small_disk(tmp_path):
    """A 24 KiB tmpfs (needs root and mount; skipped elsewhere)."""
    disk = tmp_path / "disk"
    if not _mount_tmpfs(disk, "24k"):
        pytest.skip("cannot mount a tmpfs here (needs root)")
    yield disk
    subprocess.run(["umount", str(disk)], check=False)


@pytest.mark.slow
@pytest.mark.parametrize("option", ["-o", "--rrd"])
def test_full_disk_is_one_line_and_leaves_nothing(tmp_path, small_disk, capsys, option):
    song = _song(tmp_path / "song.wav", 4.0)
    out = small_disk / "robot.mp4" if option == "-o" else tmp_path / "robot.mp4"
    argv = ["play", str(song), "-o", str(out), "--size", "64", "-q"]
    target = out if option == "-o" else small_disk / "run.rrd"
    if option == "--rrd":
        argv += ["--rrd", str(target)]
    rc = main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and err == [f"singingbot play: error: {target}: cannot write (No space left on device)"]
    assert list(small_disk.iterdir()) == [] and not out.exists()  # all outputs or none


def test_disk_error_without_errno_is_named(tmp_path):
    """A writer that loses the errno (rerun's file sink) on a full file system still says why."""
    from singingbot.io.outputs import AtomicFile, write_failure_reason

    assert write_failure_reason(tmp_path / "x", OSError(28, "No space left on device")) == "No space left on device"
    assert write_failure_reason(tmp_path / "x", RuntimeError("File-writer thread shut down\nmore")) == (
        "File-writer thread shut down"
    )
    file = AtomicFile(tmp_path / "x.rrd")
    file.tmp.write_bytes(b"partial")
    error = file.failed(RuntimeError("sink died"))
    assert str(error) == f"{tmp_path / 'x.rrd'}: cannot write (sink died)" and not file.tmp.exists()


def test_outputs_together_all_or_nothing(tmp_path):
    from singingbot.io.outputs import atomic_output, outputs_together

    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    a.write_text("old a")
    with pytest.raises(RuntimeError), outputs_together():
        with atomic_output(a) as tmp:
            tmp.write_text("new a")
        assert a.read_text() == "old a"  # finished, but not renamed yet
        raise RuntimeError("the second output failed")
    assert a.read_text() == "old a" and not b.exists() and _temps(tmp_path) == []
    with outputs_together():
        for path in (a, b):
            with atomic_output(path) as tmp:
                tmp.write_text(f"new {path.stem}")
    assert a.read_text() == "new a" and b.read_text() == "new b" and _temps(tmp_path) == []


@pytest.mark.slow
def test_two_runs_writing_one_file_leave_one_complete_file(tmp_path):
    song = _song(tmp_path / "song.wav", 20.0)
    refs = []
    for seed in (1, 2):
        assert main(["drive", str(song), "-o", str(tmp_path / f"ref{seed}.csv"), "--seed", str(seed), "-q"]) == 0
        refs.append((tmp_path / f"ref{seed}.csv").read_bytes())
    assert refs[0] != refs[1]
    procs = [_child(["drive", str(song), "-o", "same.csv", "--seed", str(s), "-q"], tmp_path)[0] for s in (1, 2)]
    assert [p.wait(timeout=300) for p in procs] == [0, 0]
    assert (tmp_path / "same.csv").read_bytes() in refs and _temps(tmp_path) == []


def _pythons_own_interrupt(stderr: str) -> bool:
    """Whether ``stderr`` is a KeyboardInterrupt traceback with only Python's own (``<frozen ...>``) frames."""
    lines = stderr.strip().splitlines()
    frames = [line for line in lines if line.lstrip().startswith('File "')]
    return (
        bool(lines)
        and lines[0].startswith("Traceback")
        and lines[-1] == "KeyboardInterrupt"
        and bool(frames)
        and all('File "<frozen ' in line for line in frames)
    )


@pytest.mark.slow
@pytest.mark.parametrize("delay", [0.0, 0.1, 0.3, 0.6, 1.0, 1.6, 2.5, 4.0])
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_at_any_moment_of_drive(tmp_path, sig, delay):
    """From start-up (imports, parsing) to the last write: 130/143 and one line, or, before Python has started,
    killed by the signal (the shell shows the same 130/143), or, while Python imports ``site``, its own fatal
    error (exit 1), or, while runpy finds the module, its own KeyboardInterrupt; the old output is untouched in
    every case."""
    # 30 minutes of song: the driver runs ~150x real time on a quiet machine, so it is still going at the latest delay
    song = _song(tmp_path / "song.wav", 1800.0)
    out = tmp_path / "track.csv"
    out.write_text("old content\n")
    proc, err = _child(["drive", str(song), "-o", str(out), "-q"], tmp_path)
    time.sleep(delay)
    assert proc.poll() is None, f"drive ended before the signal at {delay} s (rc {proc.returncode}): song too short"
    os.killpg(proc.pid, sig)
    proc.wait(timeout=300)
    text = err.read_text()
    assert out.read_text() == "old content\n" and _temps(tmp_path) == []
    if _pythons_own_interrupt(text):
        # runpy was still finding or compiling the module to run (every frame is Python's own, frozen): the
        # default handler's KeyboardInterrupt, before any of our code ran; nothing was written
        assert sig == signal.SIGINT and proc.returncode in (1, -signal.SIGINT), text
        return
    if "Fatal Python error: init_" in text:
        # the interpreter itself was still starting (its codecs, ``site``, an editable install's finder: CPython's
        # init_fs_encoding / init_import_site stages): a Ctrl-C there is Python's own error, exit 1, before any of
        # our code ran; nothing was written
        assert sig == signal.SIGINT and proc.returncode == 1, text
        return
    assert proc.returncode in ((130, -signal.SIGINT) if sig == signal.SIGINT else (143, -signal.SIGTERM)), text
    assert "Traceback" not in text
    if text.strip():
        word = "interrupted" if sig == signal.SIGINT else "terminated (SIGTERM)"
        assert text.strip().splitlines()[-1].startswith("singingbot") and word in text, text
    assert out.read_text() == "old content\n" and _temps(tmp_path) == []


def test_failed_eval_keeps_json_and_plot(tmp_path, capsys):
    junk = tmp_path / "robot.mp4"
    junk.write_text("not a video")
    song = _song(tmp_path / "song.wav", 1.0)
    js, plot = tmp_path / "e.json", tmp_path / "e.png"
    js.write_text('{"old": 1}')
    plot.write_bytes(b"old png")
    assert main(["eval", str(junk), "--audio", str(song), "--json", str(js), "--plot", str(plot), "-q"]) == 2
    assert js.read_text() == '{"old": 1}' and plot.read_bytes() == b"old png"
    assert capsys.readouterr().err.strip() == (
        f"singingbot eval: error: {junk}: cannot open as video: not a media file this reader understands, "
        "or damaged beyond reading"
    )
