"""Hallo3 adapter against its documented command-line contract, with a fake checkout and a fake GPU.

The fake ``scripts/inference_long_batch.sh`` records its argv, working directory and the manifest,
checks that the audio it was given is 16 kHz mono WAV, and writes a small mp4 under the output folder,
as real Hallo3 would. Real Hallo3 was never run here (no GPU, no weights).
"""

import os
import stat
import sys
from pathlib import Path

import numpy as np
import pytest
import soundfile as sf

from singingbot.cli import main as cli_main
from singingbot.errors import MissingResourceError
from singingbot.io.video import Mp4Writer, video_info
from singingbot.sources.hallo3 import Hallo3Error, check_requirements, run_hallo3

FAKE_SCRIPT = """#!/bin/bash
set -e
printf '%s\\n' "$@" > "$FAKE_LOG/argv.txt"
pwd > "$FAKE_LOG/cwd.txt"
cp "$1" "$FAKE_LOG/manifest.txt"
audio=$(head -n1 "$1" | awk -F'@@' '{print $3}')
"$FAKE_PYTHON" -c "import soundfile as sf, sys; i = sf.info(sys.argv[1]); print(i.samplerate, i.channels)" "$audio" \
    > "$FAKE_LOG/audio.txt"
if [ -n "$FAKE_FAIL" ]; then echo "CUDA out of memory" >&2; exit 3; fi
mkdir -p "$2/0001"
cp "$FAKE_MP4" "$2/0001/0001.mp4"
"""


def _executable(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    path.chmod(path.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
    return path


@pytest.fixture
def fake_env(tmp_path, monkeypatch):
    """A fake checkout, a fake nvidia-smi on PATH, a 44.1 kHz stereo song, a square portrait."""
    from PIL import Image

    root = tmp_path / "hallo3"
    _executable(root / "scripts" / "inference_long_batch.sh", FAKE_SCRIPT)
    (root / "pretrained_models").mkdir()
    bin_dir = tmp_path / "bin"
    _executable(bin_dir / "nvidia-smi", "#!/bin/sh\necho 'GPU 0: Fake A100 (UUID: GPU-0)'\n")
    monkeypatch.setenv("PATH", f"{bin_dir}{os.pathsep}{os.environ['PATH']}")
    log = tmp_path / "log"
    log.mkdir()
    monkeypatch.setenv("FAKE_LOG", str(log))
    # The fake stands in for Hallo3's own environment: give it this interpreter explicitly, never
    # whatever `python` is on PATH (a fresh machine's system Python has no soundfile).
    monkeypatch.setenv("FAKE_PYTHON", sys.executable)
    mp4 = tmp_path / "fake.mp4"
    with Mp4Writer(mp4, 25, 64, 64) as w:
        for i in range(10):
            w.write(np.full((64, 64, 3), 20 * i, np.uint8))
    monkeypatch.setenv("FAKE_MP4", str(mp4))
    song = tmp_path / "song.wav"
    t = np.arange(44100) / 44100
    sf.write(str(song), np.stack([np.sin(2 * np.pi * 220 * t)] * 2, axis=1) * 0.3, 44100)
    portrait = tmp_path / "portrait.png"
    Image.fromarray(np.zeros((96, 96, 3), np.uint8)).save(portrait)
    monkeypatch.delenv("SINGINGBOT_HALLO3_DIR", raising=False)
    return root, log, song, portrait


def test_runs_documented_entry_point(fake_env, tmp_path):
    root, log, song, portrait = fake_env
    out = run_hallo3(
        song, portrait, "a woman singing@@softly\n", tmp_path / "out" / "avatar.mp4", hallo3_dir=root, quiet=True
    )
    assert out == tmp_path / "out" / "avatar.mp4"
    assert video_info(out).n_frames == 10
    argv = (log / "argv.txt").read_text().splitlines()
    assert len(argv) == 2 and argv[0].endswith("input.txt") and argv[1].endswith("output")
    assert Path((log / "cwd.txt").read_text().strip()) == root.resolve()
    prompt, image, audio = (log / "manifest.txt").read_text().rstrip("\n").split("@@")
    assert prompt == "a woman singing softly"
    assert Path(image) == portrait.resolve() and Path(audio).is_absolute() and audio.endswith(".wav")
    assert (log / "audio.txt").read_text().split() == ["16000", "1"]


def test_cli_uses_env_var_and_prints_path(fake_env, tmp_path, monkeypatch, capsys):
    root, _, song, portrait = fake_env
    monkeypatch.setenv("SINGINGBOT_HALLO3_DIR", str(root))
    out = tmp_path / "a.mp4"
    code = cli_main(["avatar", str(song), "--portrait", str(portrait), "--prompt", "x", "-o", str(out), "-q"])
    assert code == 0 and out.is_file()
    assert capsys.readouterr().out.strip() == str(out)


def test_failure_is_one_line(fake_env, tmp_path, monkeypatch):
    root, _, song, portrait = fake_env
    monkeypatch.setenv("FAKE_FAIL", "1")
    with pytest.raises(Hallo3Error, match=r"Hallo3 failed with exit code 3 \(.*inference_long_batch.sh\): CUDA out"):
        run_hallo3(song, portrait, "x", tmp_path / "a.mp4", hallo3_dir=root, quiet=True)


def test_missing_everything_is_listed(fake_env, tmp_path, monkeypatch, capsys):
    _, _, song, portrait = fake_env
    monkeypatch.delenv("SINGINGBOT_HALLO3_DIR", raising=False)
    monkeypatch.setenv("PATH", str(tmp_path))  # no nvidia-smi
    monkeypatch.setitem(__import__("sys").modules, "torch", None)  # torch absent or unusable
    with pytest.raises(MissingResourceError) as err:
        check_requirements(None)
    msg = str(err.value)
    assert msg.startswith("Hallo3 cannot run here; missing: a Hallo3 checkout (pass --hallo3-dir DIR or set ")
    assert "SINGINGBOT_HALLO3_DIR" in msg and "a CUDA GPU (nvidia-smi not found; torch not installed)" in msg
    empty = tmp_path / "checkout"
    empty.mkdir()
    code = cli_main(
        ["avatar", str(song), "--portrait", str(portrait), "--prompt", "x", "-o", "o.mp4", "--hallo3-dir", str(empty)]
    )
    assert code == 2
    err_line = capsys.readouterr().err.strip()
    assert len(err_line.splitlines()) == 1
    assert "inference_long_batch.sh (Hallo3's documented inference entry point)" in err_line
    assert "pretrained_models/ (Hallo3's weights" in err_line and "a CUDA GPU" in err_line


def test_bad_portrait(fake_env, tmp_path):
    root, _, song, _ = fake_env
    bad = tmp_path / "p.png"
    bad.write_bytes(b"not an image")
    from singingbot.errors import VideoInputError

    with pytest.raises(VideoInputError, match="p.png: cannot read as an image"):
        run_hallo3(song, bad, "x", tmp_path / "a.mp4", hallo3_dir=root, quiet=True)


def test_inputs_are_checked_before_hallo3(tmp_path, monkeypatch, capsys):
    """A missing song or portrait is reported, not the missing Hallo3 checkout / GPU."""
    monkeypatch.delenv("SINGINGBOT_HALLO3_DIR", raising=False)
    code = cli_main(["avatar", str(tmp_path / "s.wav"), "--portrait", "p.png", "--prompt", "x", "-o", "o.mp4"])
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("singingbot avatar: error: ") and "s.wav" in err and "Hallo3" not in err
    song = tmp_path / "song.wav"
    sf.write(str(song), np.zeros(4410), 44100)
    code = cli_main(["avatar", str(song), "--portrait", str(tmp_path / "p.png"), "--prompt", "x", "-o", "o.mp4"])
    assert code == 2
    assert (
        capsys.readouterr().err.strip() == f"singingbot avatar: error: {tmp_path / 'p.png'}: portrait image not found"
    )


def test_hallo3_needs_portrait_and_prompt(tmp_path, capsys):
    code = cli_main(["avatar", "s.wav", "-o", "o.mp4"])
    assert code == 2
    assert (
        capsys.readouterr().err.strip() == "singingbot avatar: error: --renderer hallo3 needs --portrait and --prompt"
    )
    code = cli_main(["avatar", "s.wav", "--portrait", "p.png", "--prompt", "x", "--identity", "3", "-o", "o.mp4"])
    assert code == 2
    assert capsys.readouterr().err.strip() == "singingbot avatar: error: --identity: only used by --renderer ict"
    code = cli_main(["avatar", "s.wav", "--portrait", "p.png", "--prompt", "x", "--msaa", "4", "-o", "o.mp4"])
    assert code == 2
    assert capsys.readouterr().err.strip() == "singingbot avatar: error: --msaa: only used by --renderer ict"
