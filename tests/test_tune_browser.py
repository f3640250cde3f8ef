"""``singingbot tune`` for real: the server as a child process (sim + MediaPipe), the page in headless Debian Chromium.

Move the jawOpen slider, see MediaPipe's read-back of the rendered face follow, edit an anchor, save through the
diff panel, reload the YAML and ``singingbot map`` with it; then Ctrl-C stops the server with exit 130. Also the
``--robot maestro`` mirror: every change reaches a pty Maestro through the safety layer.
"""

import os
import signal
import subprocess
import sys
import time
from dataclasses import replace

import httpx
import numpy as np
import pytest

pytest.importorskip("selenium")
pytest.importorskip("uvicorn")
from browser_support import headless_chromium, needs_chromium  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402
from study_support import child_env, free_port  # noqa: E402

from singingbot.mapping.config import load_mapping_config  # noqa: E402
from singingbot.mapping.writer import write_mapping_config  # noqa: E402
from singingbot.motor_layout import default_layout, load_motor_layout  # noqa: E402
from singingbot.tracks import read_motor_csv  # noqa: E402


def start_tune(tmp_path, *args: str) -> tuple[subprocess.Popen, str]:
    """``singingbot tune --no-browser`` as a child (SIGINT at its default, as in a terminal), once it answers."""
    port = free_port()
    log = open(tmp_path / "tune.log", "w")  # noqa: SIM115 - closed with the process
    env = dict(child_env(), MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    proc = subprocess.Popen(
        [sys.executable, "-m", "singingbot.cli", "tune", "--no-browser", "--port", str(port), *args],
        stdout=log,
        stderr=subprocess.STDOUT,
        env=env,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise AssertionError(f"tune exited {proc.returncode}: {(tmp_path / 'tune.log').read_text()}")
        try:
            if httpx.get(url + "/", timeout=2).status_code == 200:
                return proc, url
        except httpx.HTTPError:
            time.sleep(0.5)
    proc.kill()
    raise AssertionError("tune did not answer within 240 s")


def stop(proc: subprocess.Popen) -> int:
    proc.send_signal(signal.SIGINT)
    try:
        return proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()


@pytest.fixture()
def mapping(tmp_path):
    path = tmp_path / "mine.yaml"
    write_mapping_config(load_mapping_config(), path, "my head")
    return path


@pytest.fixture()
def browser():
    with headless_chromium(window_size="1300,1000", page_load_timeout_s=60) as driver:
        yield driver


def _idle(driver, timeout: float = 120) -> None:
    WebDriverWait(driver, timeout).until(lambda d: d.execute_script("return document.body.dataset.busy") == "0")


def _read(driver, channel: str) -> float:
    return float(driver.find_element(By.ID, f"read-{channel}").text)


def _slide(driver, channel: str, value: float) -> None:
    el = driver.find_element(By.ID, f"slider-{channel}")
    driver.execute_script(
        "arguments[0].value = arguments[1]; arguments[0].dispatchEvent(new Event('input'));", el, value
    )


@needs_chromium
def test_slide_read_back_edit_save_then_map_with_it(tmp_path, mapping, browser):
    proc, url = start_tune(tmp_path, "--config", str(mapping))
    try:
        browser.get(url + "/")
        WebDriverWait(browser, 60).until(lambda d: d.execute_script("return document.body.dataset.ready") == "1")
        _idle(browser)
        assert len(browser.find_elements(By.CSS_SELECTOR, "input[type=range]")) == 52
        rest_jaw = _read(browser, "jawOpen")
        first_image = browser.find_element(By.ID, "face").get_attribute("src")

        _slide(browser, "jawOpen", 1.0)
        WebDriverWait(browser, 120).until(lambda d: d.find_element(By.ID, "readdrive-jawOpen").text == "1.000")
        _idle(browser)
        open_jaw = _read(browser, "jawOpen")
        assert open_jaw > rest_jaw + 0.4, (rest_jaw, open_jaw)
        assert browser.find_element(By.ID, "face").get_attribute("src") != first_image

        # Halve the jaw motor of the strongest anchor: the read-back falls.
        browser.find_element(By.XPATH, "//label[text()='jawOpen']").click()
        cell = browser.find_element(By.ID, "anchor-2-jaw_open")
        cell.clear()
        cell.send_keys("0.5\n")
        WebDriverWait(browser, 120).until(
            lambda d: d.find_element(By.ID, "status").text.startswith("edited jawOpen anchor 2")
        )
        _idle(browser)
        assert _read(browser, "jawOpen") < open_jaw - 0.1

        browser.find_element(By.ID, "save").click()
        WebDriverWait(browser, 30).until(lambda d: d.find_element(By.ID, "save-panel").is_displayed())
        diff = browser.find_element(By.ID, "diff").text
        assert "+  - {intensity: 1.0, pose:" in diff and "jaw_open: 0.5}" in diff
        browser.find_element(By.ID, "confirm-save").click()
        WebDriverWait(browser, 30).until(lambda d: d.find_element(By.ID, "status").text.startswith("saved"))
    finally:
        rc = stop(proc)
    assert rc == 130, (tmp_path / "tune.log").read_text()
    assert "singingbot tune: interrupted" in (tmp_path / "tune.log").read_text()

    saved = load_mapping_config(mapping)
    jaw = next(f for f in saved.functions if f.name == "jawOpen")
    j = default_layout().motor_index["jaw_open"]
    assert saved.rest[j] + jaw.function.deltas[2, j] == pytest.approx(0.5)
    track = tmp_path / "track.csv"
    _hold_track(track)
    out = tmp_path / "motors.csv"
    cmd = [sys.executable, "-m", "singingbot.cli", "map", str(track), "-o", str(out), "--config", str(mapping)]
    done = subprocess.run(cmd, env=child_env(), capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    motors = read_motor_csv(out)
    assert motors.values[-1, j] == pytest.approx(0.5, abs=1e-3)  # jawOpen held at 1: the edited anchor


def _hold_track(path) -> None:
    from singingbot.tracks import BlendshapeTrack, write_blendshape_csv
    from singingbot.vocabulary import ARKIT_INDEX

    weights = np.zeros((60, 52))
    weights[:, ARKIT_INDEX["jawOpen"]] = 1.0
    write_blendshape_csv(BlendshapeTrack(weights, np.zeros((60, 3)), 30.0), path)


def test_maestro_mirror_follows_every_change_through_the_safety_layer(tmp_path):
    pytest.importorskip("serial")
    import yaml
    from test_robots_maestro import MaestroPty, _table, expected_targets

    robot = _table(tmp_path)
    table = yaml.safe_load((tmp_path / "maestro.yaml").read_text())["motors"]
    wired = {(e["device"], e["channel"]) for e in table.values()}
    pty = MaestroPty({12: 24, 13: 12, 14: 6}, wired=wired)
    config = load_mapping_config()
    mapping = tmp_path / "mine.yaml"
    write_mapping_config(replace(config, robot=load_motor_layout(robot)), mapping, "mirror")
    try:
        proc, url = start_tune(tmp_path, "--config", str(mapping), "--robot", "maestro", "--serial", pty.path)
        try:
            state = httpx.post(url + "/api/drive", json={"values": {"jawOpen": 1.0}}, timeout=120).json()
            target = np.array([state["command"][m] for m in state["motors"]])
            j = default_layout().motor_index["jaw_open"]
            assert target[j] > config.rest[j] + 0.5
            # The head ramps there within the slew limit (never one jump) and then holds it.
            deadline = time.monotonic() + 20
            while time.monotonic() < deadline and pty.frames and pty.frames[-1] != expected_targets(target, table):
                time.sleep(0.1)
            assert pty.frames[-1] == expected_targets(target, table)
            assert "maestro: following" in httpx.get(url + "/api/state", timeout=60).json()["robot"]
        finally:
            rc = stop(proc)
        assert rc == 130, (tmp_path / "tune.log").read_text()
        jaw_wire = (table["jaw_open"]["device"], table["jaw_open"]["channel"])
        jaw_frames = [f[jaw_wire] for f in pty.frames]
        start, end = expected_targets(config.rest, table)[jaw_wire], expected_targets(target, table)[jaw_wire]
        between = {v for v in jaw_frames if min(start, end) < v < max(start, end)}
        assert len(between) >= 3, jaw_frames  # a slew-limited ramp, not one jump
        assert pty.frames[-1] == expected_targets(config.rest, table)  # Ctrl-C: ramped to rest
        assert pty.bad == []
    finally:
        pty.close()
