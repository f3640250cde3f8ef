"""``--viewer``: MuJoCo's passive viewer on an X server started here (Xvfb), checked with a screenshot."""

import os
import shutil
import subprocess
import sys
import time

import numpy as np
import pytest
from PIL import Image

from singingbot.paths import project_root

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(
        shutil.which("Xvfb") is None or shutil.which("import") is None,
        reason="Xvfb / ImageMagick not installed (scripts/setup.sh)",
    ),
]


@pytest.fixture
def display():
    """A private Xvfb display; yields its name (``:N``) and stops it afterwards."""
    number = next(n for n in range(90 + os.getpid() % 50, 400) if not os.path.exists(f"/tmp/.X11-unix/X{n}"))
    server = subprocess.Popen(
        ["Xvfb", f":{number}", "-screen", "0", "640x480x24", "-nolisten", "tcp"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    deadline = time.monotonic() + 20
    while not os.path.exists(f"/tmp/.X11-unix/X{number}"):
        if server.poll() is not None or time.monotonic() > deadline:
            server.kill()
            pytest.fail(f"Xvfb did not start: {server.stderr.read().decode()[-300:]}")
        time.sleep(0.1)
    try:
        yield f":{number}"
    finally:
        server.terminate()
        server.wait(timeout=10)


VIEWER = """
import sys, time, subprocess
import numpy as np
from singingbot.robots import SimHeadConfig, make_robot
robot = make_robot("sim", SimHeadConfig(viewer=True))
robot.connect()
smile = robot.layout.rest.copy()
smile[robot.layout.motor_index["jaw_open"]] = 0.8
robot.send_action(smile)
time.sleep(2.5)
subprocess.run(["import", "-window", "root", sys.argv[1]], check=True)
robot.disconnect()
print("frames", len(robot.achieved))
"""


def test_viewer_window_shows_the_face(display, tmp_path):
    shot = tmp_path / "screen.png"
    env = dict(os.environ, DISPLAY=display, PYTHONPATH=str(project_root()))
    proc = subprocess.run(
        [sys.executable, "-c", VIEWER, str(shot)], env=env, capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    rgb = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    skin = (r > 150) & (r > g + 15) & (g > b) & (b > 60)  # the silicone skin's warm tone
    lips = (r > 120) & (r > g + 50) & (r > b + 40)
    window = (rgb.sum(axis=2) > 0).mean()  # the root window is black outside the viewer window
    assert window > 0.1  # a window is mapped
    assert skin.sum() > 300, f"only {skin.sum()} skin pixels on screen"
    assert lips.sum() > 10
    ys, xs = np.nonzero(skin)
    assert np.ptp(ys) > 20 and np.ptp(xs) > 20  # a face-sized blob, not a few stray pixels
