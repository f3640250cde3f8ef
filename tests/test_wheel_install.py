"""The built wheel, installed apart from the checkout, runs ``drive``, ``map`` and ``play`` from a temp folder.

The wheel is built from a copy of the sources (``pyproject.toml``, ``README.md``, ``NOTICE``, ``singingbot/``)
with this interpreter's setuptools (``--no-build-isolation``, the dev extra's setuptools>=77: no registry needed) and installed ``--no-deps``
into a fresh venv. The venv sees this interpreter's site-packages for the dependencies (mujoco, mediapipe,
...) through a ``.pth`` line: ``venv --system-site-packages`` would expose the *base* interpreter's
packages, not this venv's. A ``.pth`` line adds the folder without running the ``.pth`` files inside it,
so the checkout's editable install stays invisible; the test checks that ``singingbot`` imports from the
temp venv, and that its commands write the same motors as the checkout's.
"""

import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import numpy as np
import pytest
import soundfile as sf

from singingbot.cli import main
from singingbot.paths import assets_dir, project_root
from singingbot.tracks import read_motor_csv

pytestmark = pytest.mark.slow

SOURCES = ("pyproject.toml", "README.md", "NOTICE", "singingbot")
DATA_FILES = (
    "singingbot/data/configs/hobbs.yaml",
    "singingbot/data/configs/hobbs_maestro.yaml",
    "singingbot/data/configs/bs2action.yaml",
    "singingbot/data/models/hobbs/scene.xml",
    "singingbot/data/models/hobbs/hobbs.xml",
    "singingbot/data/models/hobbs/linkages.yaml",
    "singingbot/data/models/hobbs/assets/hobbs_skin.png",
    "singingbot/data/models/hobbs/assets/cranium.obj",
    "singingbot/data/models/hobbs/assets/lid_l.obj",
    "singingbot/data/models/hobbs/LICENSE",
    "singingbot/data/assets/default_song.wav",
)


def _run(cmd: list[str], *, cwd: Path, env: dict[str, str], timeout: float = 300) -> str:
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert proc.returncode == 0, f"{cmd} exited {proc.returncode}:\n{proc.stdout}\n{proc.stderr}"
    assert "Traceback" not in proc.stderr, proc.stderr
    return proc.stdout


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(venv python, venv bin folder, environment) of a venv holding only the wheel."""
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    src.mkdir()
    root = project_root()
    for name in SOURCES:
        if (root / name).is_dir():
            shutil.copytree(root / name, src / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        else:
            shutil.copy2(root / name, src / name)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "SINGINGBOT_DATA", "PYTHONHOME")}
    env["MUJOCO_GL"] = os.environ.get("MUJOCO_GL", "egl")
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]
    _run(
        [*pip, "wheel", "--no-deps", "--no-build-isolation", "--no-index", "-w", str(tmp / "dist"), str(src)],
        cwd=tmp,
        env=env,
    )
    (wheel,) = (tmp / "dist").glob("singingbot-*.whl")
    with zipfile.ZipFile(wheel) as zf:
        missing = [f for f in DATA_FILES if f not in zf.namelist()]
    assert not missing, f"{wheel.name} lacks {missing}"

    venv = tmp / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", str(venv)], cwd=tmp, env=env)
    vpy = venv / "bin" / "python"
    _run([*pip, "--python", str(vpy), "install", "--no-deps", "--no-index", str(wheel)], cwd=tmp, env=env)
    site = Path(
        _run([str(vpy), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], cwd=tmp, env=env).strip()
    )
    deps = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    (site / "zz_test_dependencies.pth").write_text("\n".join(sorted(deps)) + "\n")
    return vpy, venv / "bin", env


def test_the_installed_package_is_the_wheel_not_the_checkout(installed, tmp_path):
    vpy, _, env = installed
    out = _run(
        [
            str(vpy),
            "-c",
            "import singingbot, singingbot.paths as p; print(singingbot.__file__); print(p.configs_dir())",
        ],
        cwd=tmp_path,
        env=env,
    )
    module, configs = out.split()
    venv = str(vpy.parents[1])
    assert module.startswith(venv) and configs.startswith(venv), out
    assert (Path(configs) / "hobbs.yaml").is_file()


def test_drive_map_play_run_from_any_folder(installed, tmp_path):
    vpy, bin_dir, env = installed
    work = tmp_path / "elsewhere"
    work.mkdir()
    audio, sr = sf.read(str(assets_dir() / "default_song.wav"), dtype="int16")
    sf.write(str(work / "song.wav"), audio[: int(1.5 * sr)], sr)  # a user's own 1.5 s song

    _run([str(bin_dir / "singingbot"), "drive", "-q", "song.wav", "-o", "track.csv"], cwd=work, env=env)
    _run([str(bin_dir / "singingbot"), "map", "-q", "track.csv", "-o", "motors.csv"], cwd=work, env=env)
    _run(
        [
            str(vpy),
            "-m",
            "singingbot.sim",
            "play",
            "-q",
            "song.wav",
            "--motors",
            "motors.csv",
            "-o",
            "robot.mp4",
            "--size",
            "64",
        ],
        cwd=work,
        env=env,
    )
    motors = read_motor_csv(work / "motors.csv")
    assert motors.values.shape[1] == 32 and motors.values.shape[0] == pytest.approx(45, abs=1)
    assert motors.values.min() >= 0.0 and motors.values.max() <= 1.0
    assert (work / "robot.mp4").stat().st_size > 1000

    # the same inputs through the checkout, in this process: the wheel's data are the same data
    assert main(["map", "-q", str(work / "track.csv"), "-o", str(tmp_path / "ref.csv")]) == 0
    np.testing.assert_array_equal(read_motor_csv(tmp_path / "ref.csv").values, motors.values)


def test_a_user_file_overrides_the_bundled_one(installed, tmp_path):
    """``--config`` names the user's mapping; a broken one is the error, not the bundled file's success."""
    _, bin_dir, env = installed
    shutil.copy2(assets_dir() / "demo_track.csv", tmp_path / "track.csv")
    (tmp_path / "mine.yaml").write_text("version: [\n")
    proc = subprocess.run(
        [str(bin_dir / "singingbot"), "map", "-q", "track.csv", "-o", "m.csv", "--config", "mine.yaml"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2, proc.stderr
    assert "mine.yaml" in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "m.csv").exists()
