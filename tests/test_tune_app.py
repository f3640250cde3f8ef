"""``singingbot tune``'s endpoints with Starlette's TestClient, over a linear fake face (no MuJoCo, no MediaPipe).

The fake face reads ``jawOpen = 0.8 * jaw_open command`` and ``eyeBlinkLeft = upper_lid_l command``, so every
read-back below is known exactly; the real face is exercised by ``test_tune_browser.py``.
"""

import numpy as np
import pytest

pytest.importorskip("starlette")
pytest.importorskip("httpx")
from starlette.testclient import TestClient  # noqa: E402

from singingbot.calibration.perception import Reading  # noqa: E402
from singingbot.mapping.bs2action import BS2Action  # noqa: E402
from singingbot.mapping.config import load_mapping_config  # noqa: E402
from singingbot.mapping.writer import write_mapping_config  # noqa: E402
from singingbot.motor_layout import default_layout  # noqa: E402
from singingbot.tracks.blendshape_track import BlendshapeTrack  # noqa: E402
from singingbot.tune.app import FaceWorker, create_app  # noqa: E402
from singingbot.tune.session import TuneSession  # noqa: E402
from singingbot.vocabulary import ARKIT_INDEX, ARKIT_NAMES  # noqa: E402

JAW, LID = default_layout().motor_index["jaw_open"], default_layout().motor_index["upper_lid_l"]


def fake_weights(command: np.ndarray) -> np.ndarray:
    w = np.zeros(len(ARKIT_NAMES))
    w[ARKIT_INDEX["jawOpen"]] = 0.8 * command[JAW]
    w[ARKIT_INDEX["eyeBlinkLeft"]] = command[LID]
    return w


class FakeFace:
    def __init__(self):
        self.commands = []

    def observe(self, command):
        self.commands.append(np.array(command))
        return np.full((8, 8, 3), 128, np.uint8), fake_weights(command)

    def perception(self, rest):
        face = self

        class Perceived:
            def observe(self, command):
                face.commands.append(np.array(command))
                return Reading(fake_weights(command), np.zeros((8, 8, 3), np.uint8))

        return Perceived()


@pytest.fixture()
def mapping(tmp_path):
    path = tmp_path / "mapping.yaml"
    write_mapping_config(load_mapping_config(), path, "test mapping")
    return path


@pytest.fixture()
def client(mapping):
    worker = FaceWorker()
    face = FakeFace()
    session = worker.run(lambda: TuneSession(load_mapping_config(mapping), face, output=mapping, budget=12))
    with TestClient(create_app(session, worker)) as c:
        c.session, c.face = session, face
        yield c
    worker.shutdown()


def channel(state, name):
    return next(c for c in state["channels"] if c["name"] == name)


def function(state, name):
    return next(f for f in state["functions"] if f["name"] == name)


def test_page_has_a_range_input_per_channel_built_from_the_state(client):
    page = client.get("/")
    assert page.status_code == 200
    assert 'input.type = "range"' in page.text and "/api/state" in page.text
    state = client.get("/api/state").json()
    assert [c["name"] for c in state["channels"]] == list(ARKIT_NAMES)
    assert channel(state, "cheekPuff")["mapped"] is False and channel(state, "cheekPuff")["excluded"]
    assert state["image"].startswith("data:image/png;base64,")
    assert state["can_undo"] is False and state["unsaved"] is False


def test_drive_maps_through_bs2action_and_reads_back(client):
    state = client.post("/api/drive", json={"values": {"jawOpen": 0.5}}).json()
    config = client.session.config
    weights = np.zeros((1, 52))
    weights[0, ARKIT_INDEX["jawOpen"]] = 0.5
    expected = BS2Action(config).unlimited(BlendshapeTrack(weights, np.zeros((1, 3)), 30.0))[0]
    np.testing.assert_allclose(client.face.commands[-1], expected)
    assert state["command"]["jaw_open"] == pytest.approx(expected[JAW], abs=1e-4)
    assert channel(state, "jawOpen")["drive"] == 0.5
    assert channel(state, "jawOpen")["read"] == pytest.approx(0.8 * expected[JAW], abs=1e-4)
    reset = client.post("/api/drive", json={"reset": True}).json()
    assert channel(reset, "jawOpen")["drive"] == 0.0
    np.testing.assert_allclose(client.face.commands[-1], config.rest)


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ({"values": {"jawOpn": 0.5}}, "values: unknown blendshape 'jawOpn' (did you mean 'jawOpen'?)"),
        ({"values": {"jawOpen": 1.5}}, "values.jawOpen: 1.5 is outside [0, 1]"),
        ({"values": {"jawOpen": "x"}}, "values.jawOpen: expected a number in [0, 1], got 'x'"),
        ({"values": []}, "values: expected an object {blendshape: weight in [0, 1]}"),
    ],
)
def test_bad_drive_is_one_line_422(client, body, message):
    r = client.post("/api/drive", json=body)
    assert r.status_code == 422
    assert r.json() == {"error": message}


def test_not_json_is_400(client):
    r = client.post("/api/drive", content=b"{nope")
    assert (r.status_code, r.json()) == (400, {"error": "request body is not JSON"})


def test_anchor_edit_changes_the_command_then_undo_restores_it(client):
    client.post("/api/drive", json={"values": {"jawOpen": 1.0}})
    before = client.face.commands[-1][JAW]
    last = len(function(client.get("/api/state").json(), "jawOpen")["anchors"]) - 1
    state = client.post(
        "/api/anchor", json={"function": "jawOpen", "anchor": last, "motor": "jaw_open", "value": 0.6}
    ).json()
    assert function(state, "jawOpen")["anchors"][last]["pose"]["jaw_open"] == 0.6
    assert client.face.commands[-1][JAW] == pytest.approx(0.6)
    assert channel(state, "jawOpen")["read"] == pytest.approx(0.48, abs=1e-4)
    assert state["can_undo"] is True and state["unsaved"] is True
    state = client.post("/api/undo").json()
    assert client.face.commands[-1][JAW] == pytest.approx(before)
    assert state["can_undo"] is False and state["unsaved"] is False
    r = client.post("/api/undo")
    assert (r.status_code, r.json()) == (409, {"error": "nothing to undo"})


def test_anchor_intensity_must_stay_between_neighbours(client):
    f = function(client.get("/api/state").json(), "jawOpen")
    assert [a["intensity"] for a in f["anchors"]] == [0.15, 0.5, 1.0]
    r = client.post("/api/anchor", json={"function": "jawOpen", "anchor": 1, "intensity": 0.1})
    assert r.status_code == 422
    assert r.json()["error"] == "jawOpen[1].intensity: 0.1 must lie strictly between the neighbouring anchors (0.15, 1)"
    ok = client.post("/api/anchor", json={"function": "jawOpen", "anchor": 1, "intensity": 0.6}).json()
    assert [a["intensity"] for a in function(ok, "jawOpen")["anchors"]] == [0.15, 0.6, 1.0]


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ({"function": "jawOpn", "anchor": 0, "motor": "jaw_open", "value": 0.5}, "function: no mapping function 'jawOpn' (did you mean 'jawOpen'?)"),
        ({"function": "jawOpen", "anchor": 3, "motor": "jaw_open", "value": 0.5}, "anchor: expected an anchor index 0-2 of jawOpen, got 3"),
        ({"function": "jawOpen", "anchor": 0, "motor": "jaw_opn", "value": 0.5}, "motor: unknown motor 'jaw_opn' (did you mean 'jaw_open'?)"),
        ({"function": "jawOpen", "anchor": 0, "motor": "jaw_open", "value": -0.1}, "jawOpen[0].jaw_open: -0.1 is outside [0, 1]"),
        ({"function": "jawOpen", "anchor": 0}, "expected 'value' (with 'motor') or 'intensity'"),
        ({"function": "jawOpen", "anchor": 0, "colour": 1}, "colour: unknown field; expected function, anchor, motor, value, intensity"),
    ],
)  # fmt: skip
def test_bad_anchor_edit_is_one_line_422_and_changes_nothing(client, body, message):
    r = client.post("/api/anchor", json=body)
    assert (r.status_code, r.json()) == (422, {"error": message})
    assert client.get("/api/state").json()["can_undo"] is False


def test_calibrate_one_channel_moves_its_anchors_towards_the_reading_and_is_undoable(client):
    # The fake face reads jawOpen = 0.8 x jaw_open: the 1.0 anchor cannot be reached (0.8 at most) and the
    # 0.5 anchor needs jaw_open = 0.625 (the mapping's lip motors do not count for this face).
    state = client.post("/api/calibrate", json={"function": "jawOpen", "budget": 30}).json()
    cal = {a["anchor"]: a for a in state["calibration"]}
    assert set(cal) == {"jawOpen@0.15", "jawOpen@0.5", "jawOpen@1"}
    assert cal["jawOpen@0.5"]["after"] == pytest.approx(0.5, abs=0.02)
    assert cal["jawOpen@1"]["after"] == pytest.approx(0.8, abs=0.02)
    assert abs(cal["jawOpen@0.5"]["after"] - 0.5) < abs(cal["jawOpen@0.5"]["before"] - 0.5)
    f = function(state, "jawOpen")
    assert f["anchors"][1]["pose"]["jaw_open"] == pytest.approx(0.625, abs=0.025)
    assert f["anchors"][-1]["intensity"] == pytest.approx(0.8, abs=0.02)  # moved to the reach
    assert state["can_undo"] is True
    undone = client.post("/api/undo").json()
    assert function(undone, "jawOpen")["anchors"][-1]["intensity"] == 1.0


def test_calibrate_unknown_function_is_one_line(client):
    r = client.post("/api/calibrate", json={"function": "nope"})
    assert r.status_code == 422
    assert r.json()["error"].endswith("no mapping function 'nope'")


def test_diff_then_save_writes_what_map_reads(client, mapping):
    original = mapping.read_text()
    assert "jaw_open: 0.42" not in client.get("/api/diff").json()["diff"]
    client.post("/api/anchor", json={"function": "jawOpen", "anchor": 1, "motor": "jaw_open", "value": 0.42})
    diff = client.get("/api/diff").json()
    assert diff["output"] == str(mapping)
    plus = [line for line in diff["diff"].splitlines() if line.startswith("+") and "jaw_open: 0.42" in line]
    minus = [line for line in diff["diff"].splitlines() if line.startswith("-") and "intensity: 0.5," in line]
    assert len(plus) == 1 and len(minus) == 1
    assert mapping.read_text() == original  # nothing written before Save
    state = client.post("/api/save").json()
    assert state["saved_diff"] == diff["diff"] and state["unsaved"] is False
    saved = load_mapping_config(mapping)
    jaw = next(f for f in saved.functions if f.name == "jawOpen")
    assert saved.rest[JAW] + jaw.function.deltas[1, JAW] == pytest.approx(0.42)
    assert not [p for p in mapping.parent.iterdir() if ".tmp-" in p.name]
    assert client.get("/api/diff").json()["diff"] == ""


def test_save_refuses_an_invalid_mapping_and_leaves_the_file(client, mapping, monkeypatch):
    original = mapping.read_text()
    monkeypatch.setattr(client.session, "text", lambda: "robot: missing.yaml\n")
    r = client.post("/api/save")
    assert r.status_code == 422 and "missing.yaml" in r.json()["error"]
    assert mapping.read_text() == original
    assert not [p for p in mapping.parent.iterdir() if ".tmp-" in p.name]


def test_added_motor_is_listed_at_rest_then_edited(client):
    state = client.post(
        "/api/anchor", json={"function": "jawOpen", "anchor": 0, "motor": "jaw_forward", "value": 0.0}
    ).json()
    f = function(state, "jawOpen")
    assert "jaw_forward" in f["motors"] and [a["pose"]["jaw_forward"] for a in f["anchors"]] == [0.0, 0.0, 0.0]
    state = client.post(
        "/api/anchor", json={"function": "jawOpen", "anchor": 2, "motor": "jaw_forward", "value": 0.3}
    ).json()
    assert [a["pose"]["jaw_forward"] for a in function(state, "jawOpen")["anchors"]] == [0.0, 0.0, 0.3]


def test_cli_errors_are_one_line_before_any_work(tmp_path, capsys):
    import socket

    from singingbot.cli import main
    from singingbot.paths import configs_dir

    assert main(["tune", "--robot", "maestro", "--no-browser"]) == 2
    assert capsys.readouterr().err == "singingbot tune: error: --robot maestro needs --serial DEV (e.g. /dev/ttyACM0)\n"
    assert main(["tune", "--serial", "/dev/ttyX", "--no-browser"]) == 2
    assert capsys.readouterr().err == "singingbot tune: error: --serial /dev/ttyX: only used with --robot maestro\n"
    robot = configs_dir() / "hobbs.yaml"
    assert main(["tune", "-o", str(robot), "--no-browser"]) == 2
    assert capsys.readouterr().err == (
        f"singingbot tune: error: {robot}: -o/--output is also the input robot config (named by --config); "
        "refusing to write over it\n"
    )
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen(1)
        port = busy.getsockname()[1]
        assert main(["tune", "--port", str(port), "-o", str(tmp_path / "t.yaml"), "--no-browser"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"singingbot tune: error: --host 127.0.0.1 --port {port}: cannot listen there (")
    assert err.count("\n") == 1
