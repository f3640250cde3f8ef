"""Hallo3 adapter: song + portrait + prompt -> singing avatar video, by running a user's local Hallo3 checkout.

Hallo3 (fudan-generative-vision/hallo3, a video diffusion model) needs a CUDA GPU and ~30 GB of weights,
so SingingBot never installs or downloads it. The adapter drives the checkout's documented batch entry
point (its README, "Run Inference / Batch")::

    cd HALLO3_DIR && bash scripts/inference_long_batch.sh INPUT.txt OUTPUT_DIR

where each line of ``INPUT.txt`` is ``prompt@@/absolute/portrait@@/absolute/audio.wav`` and the video
is written somewhere under ``OUTPUT_DIR`` (the newest ``*.mp4`` there is taken). Before running, it
converts the song to a 16 kHz mono 16-bit WAV and checks, reporting everything missing at once:

- the checkout (``--hallo3-dir`` or ``$SINGINGBOT_HALLO3_DIR``) and its ``scripts/inference_long_batch.sh``;
- its ``pretrained_models/`` folder (Hallo3's README says where the weights come from);
- a CUDA GPU: ``nvidia-smi -L`` lists one, or ``torch.cuda.is_available()`` where torch is installed.

Hallo3 asks for a 1:1 or 3:2 portrait; other aspect ratios get a warning. This adapter has been tested
only against a test double of that command-line contract, never against real Hallo3.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from singingbot.errors import MissingResourceError, SingingBotError, VideoInputError
from singingbot.io.audio import load_audio, write_wav
from singingbot.io.outputs import atomic_output

ENV_VAR = "SINGINGBOT_HALLO3_DIR"
ENTRY_POINT = Path("scripts") / "inference_long_batch.sh"
WEIGHTS_DIR = "pretrained_models"
AUDIO_RATE = 16000


class Hallo3Error(SingingBotError):
    """Hallo3 ran but failed or produced no video."""


def _has_gpu() -> tuple[bool, str]:
    """(found, what was checked): ``nvidia-smi -L`` first, then ``torch.cuda.is_available()``."""
    notes = []
    smi = shutil.which("nvidia-smi")
    if smi is None:
        notes.append("nvidia-smi not found")
    else:
        try:
            res = subprocess.run([smi, "-L"], capture_output=True, text=True, timeout=20)
            if res.returncode == 0 and "GPU" in res.stdout:
                return True, "nvidia-smi"
        except (OSError, subprocess.TimeoutExpired):
            pass
        notes.append("nvidia-smi -L lists no GPU")
    try:
        import torch
    except Exception:  # noqa: BLE001 - torch absent or broken just means "no GPU found this way"
        notes.append("torch not installed")
    else:
        if torch.cuda.is_available():
            return True, "torch.cuda"
        notes.append("torch.cuda.is_available() is False")
    return False, "; ".join(notes)


def check_requirements(hallo3_dir: str | Path | None) -> Path:
    """Return the checkout folder, or raise MissingResourceError listing everything that is missing."""
    missing = []
    root: Path | None = None
    if hallo3_dir is None and os.environ.get(ENV_VAR):
        hallo3_dir = os.environ[ENV_VAR]
    if hallo3_dir is None:
        missing.append(f"a Hallo3 checkout (pass --hallo3-dir DIR or set {ENV_VAR})")
    else:
        root = Path(hallo3_dir).expanduser().resolve()
        if not root.is_dir():
            missing.append(f"the Hallo3 checkout {root} (folder not found)")
        else:
            if not (root / ENTRY_POINT).is_file():
                missing.append(f"{root / ENTRY_POINT} (Hallo3's documented inference entry point)")
            if not (root / WEIGHTS_DIR).is_dir():
                missing.append(
                    f"{root / WEIGHTS_DIR}/ (Hallo3's weights; see its README, 'Download Pretrained Models')"
                )
    gpu, how = _has_gpu()
    if not gpu:
        missing.append(f"a CUDA GPU ({how})")
    if missing:
        raise MissingResourceError("Hallo3 cannot run here; missing: " + "; ".join(missing))
    assert root is not None
    return root


def _check_portrait(portrait: Path, quiet: bool) -> None:
    if not portrait.is_file():
        raise VideoInputError(f"{portrait}: portrait image not found")
    try:
        from PIL import Image

        with Image.open(portrait) as img:
            w, h = img.size
    except Exception as exc:  # noqa: BLE001 - Pillow raises many types for bad images
        raise VideoInputError(f"{portrait}: cannot read as an image: {exc.__class__.__name__}") from None
    ratio = max(w, h) / min(w, h)
    if not quiet and min(abs(ratio - 1.0), abs(ratio - 1.5)) > 0.02:
        print(f"{portrait}: {w}x{h} is not 1:1 or 3:2, which Hallo3 asks for", file=sys.stderr)


def run_hallo3(
    song: str | Path,
    portrait: str | Path,
    prompt: str,
    output: str | Path,
    *,
    hallo3_dir: str | Path | None = None,
    quiet: bool = False,
) -> Path:
    """Make an avatar video with Hallo3 and copy it to ``output``.

    Parameters
    ----------
    song : str or Path
        The vocal (any format :func:`singingbot.io.audio.load_audio` reads); converted to 16 kHz mono WAV.
    portrait : str or Path
        Reference portrait image (1:1 or 3:2).
    prompt : str
        Text prompt (one line; ``@@`` and newlines are replaced by spaces).
    output : str or Path
        Where the mp4 goes.
    hallo3_dir : str or Path, optional
        The checkout; default ``$SINGINGBOT_HALLO3_DIR``.
    quiet : bool
        Capture Hallo3's output instead of passing it through (its tail is shown if it fails).

    Returns
    -------
    Path
        ``output``.

    Raises
    ------
    MissingResourceError
        No checkout, entry point, weights or GPU (all listed in one line).
    AudioInputError, VideoInputError
        Unreadable song or portrait (checked before Hallo3's requirements).
    Hallo3Error
        Hallo3 exited non-zero or wrote no mp4.
    """
    # the user's own inputs first (song, portrait), then what Hallo3 needs
    samples = load_audio(song, sample_rate=AUDIO_RATE)
    portrait = Path(portrait).resolve()
    _check_portrait(portrait, quiet)
    output = Path(output)
    root = check_requirements(hallo3_dir)
    clean_prompt = " ".join(prompt.replace("@@", " ").split())
    with tempfile.TemporaryDirectory(prefix="singingbot-hallo3-") as tmp:
        work = Path(tmp)
        wav = work / "vocal_16k.wav"
        write_wav(wav, samples, AUDIO_RATE)
        manifest = work / "input.txt"
        manifest.write_text(f"{clean_prompt}@@{portrait}@@{wav}\n", encoding="utf-8")
        out_dir = work / "output"
        out_dir.mkdir()
        cmd = ["bash", str(root / ENTRY_POINT), str(manifest), str(out_dir)]
        try:
            res = subprocess.run(cmd, cwd=root, capture_output=quiet, text=True)
        except OSError as exc:
            raise Hallo3Error(f"cannot start Hallo3 ({' '.join(cmd)}): {exc}") from None
        if res.returncode != 0:
            tail = ""
            if quiet and (res.stderr or res.stdout):
                tail = ": " + ((res.stderr or res.stdout).strip().splitlines() or [""])[-1][:200]
            raise Hallo3Error(f"Hallo3 failed with exit code {res.returncode} ({root / ENTRY_POINT}){tail}")
        videos = sorted(out_dir.rglob("*.mp4"), key=lambda p: p.stat().st_mtime)
        if not videos:
            raise Hallo3Error(f"Hallo3 finished but wrote no .mp4 under its output folder ({root / ENTRY_POINT})")
        with atomic_output(output) as tmp:
            shutil.copyfile(videos[-1], tmp)
    return output
