"""``python -m singingbot`` and the console script go through ``singingbot.cli.entry``: the command's exit status
and its one-line error reach the shell unchanged."""

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _run(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    return subprocess.run([sys.executable, "-m", "singingbot", *args], cwd=cwd, env=env, capture_output=True, text=True)


def test_a_failing_command_exits_2_with_one_line_and_no_output(tmp_path):
    missing = tmp_path / "missing.wav"
    result = _run("drive", str(missing), "-o", str(tmp_path / "track.csv"), cwd=tmp_path)
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [f"singingbot drive: error: {missing}: audio file not found"]
    assert list(tmp_path.iterdir()) == []


def test_a_command_that_succeeds_exits_0_and_writes_its_output(tmp_path):
    song = ROOT / "singingbot" / "data" / "assets" / "default_song.wav"
    result = _run("drive", "-q", str(song), "-o", "track.csv", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    header = (tmp_path / "track.csv").read_text().splitlines()[0]
    assert "jawOpen" in header
