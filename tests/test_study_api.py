"""The survey API of a served study (a ``singingbot study serve`` child process on a free loopback port)."""

import http.client
import shutil
import subprocess
import time

import httpx
import pytest
from study_support import ADMIN_TOKEN, child_env, served, shared_study, study_command

from singingbot.study.manifest import read_manifest

GOOD = {"realism": 3, "resonance": 4, "lipsync": 5, "watched_s": 1.0}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    return shared_study(tmp_path_factory)


@pytest.fixture(scope="module")
def server(study, tmp_path_factory):
    db = tmp_path_factory.mktemp("api") / "responses.sqlite"
    with served(study, db) as (url, proc):
        yield url, db


def _participant(url) -> httpx.Client:
    client = httpx.Client(base_url=url, timeout=30)
    assert client.post("/api/consent", json={"consent": True}).status_code == 201
    return client


def _raw_get(url: str, path: str) -> tuple[int, bytes]:
    """Send ``path`` exactly as written (no client-side normalisation of ``..``)."""
    host, port = url.removeprefix("http://").split(":")
    con = http.client.HTTPConnection(host, int(port), timeout=30)
    try:
        con.putrequest("GET", path, skip_host=False)
        con.endheaders()
        r = con.getresponse()
        return r.status, r.read()
    finally:
        con.close()


def test_answers_are_checked(server):
    url, _db = server
    c = _participant(url)
    assert c.post("/api/answer", json={"position": 0, **GOOD}).json() == {
        "error": "question 1 was never served to this participant"
    }
    state = c.get("/api/state").json()
    assert state["position"] == 0 and state["total"] == 16 and not state["done"]
    r = c.post("/api/answer", json={"position": 0, **GOOD})
    assert r.status_code == 422 and r.json()["error"].startswith("answer came ")
    assert r.json()["error"].endswith("s after the clip was served, less than its 1.00 s length")
    time.sleep(1.0)
    cases = [
        ({"realism": "x"}, 422, 'realism: expected an integer rating from 1 to 5, got "x"'),
        ({"resonance": 0}, 422, "resonance: rating 0 is outside 1-5"),
        ({"lipsync": 6}, 422, "lipsync: rating 6 is outside 1-5"),
        ({"lipsync": 3.5}, 422, "lipsync: expected an integer rating from 1 to 5, got 3.5"),
        ({"realism": True}, 422, "realism: expected an integer rating from 1 to 5, got true"),
        ({"realism": None}, 422, "realism: missing rating; rate all three items (integers 1-5)"),
        ({"watched_s": 0.2}, 422, "watched 0.20 s of the 1.00 s clip: watch the whole clip before rating"),
        ({"watched_s": "all"}, 422, 'watched_s: expected the seconds of the clip watched, got "all"'),
        ({"watched_s": 9.0}, 422, "watched_s 9.00 s is longer than the 1.00 s clip"),
        ({"position": 1}, 409, "question 2 is not the current question (1)"),
        ({"method": "rt"}, 422, "unknown field(s): method"),
    ]
    for change, status, message in cases:
        r = c.post("/api/answer", json={"position": 0, **GOOD, **change})
        assert (r.status_code, r.json()) == (status, {"error": message}), change
    r = c.post("/api/answer", content=b"not json", headers={"content-type": "application/json"})
    assert (r.status_code, r.json()) == (400, {"error": "request body is not JSON"})
    assert c.post("/api/answer", json={"position": 0, **GOOD}).status_code == 201
    r = c.post("/api/answer", json={"position": 0, **GOOD})
    assert (r.status_code, r.json()) == (409, {"error": "question 1 was already answered (duplicate submission)"})
    assert c.get("/api/state").json()["position"] == 1


def test_consent_and_identity(server):
    url, _db = server
    anon = httpx.Client(base_url=url, timeout=30)
    assert anon.get("/api/state").status_code == 401
    assert anon.post("/api/answer", json={"position": 0, **GOOD}).status_code == 401
    r = anon.post("/api/consent", json={"consent": False})
    assert (r.status_code, r.json()["error"]) == (
        422,
        'consent: the study needs your consent ("consent": true) to start',
    )
    assert anon.post("/api/consent", content=b"{", headers={"content-type": "application/json"}).status_code == 400
    assert anon.get("/survey", follow_redirects=False).status_code == 303
    for guess in ("1", "admin", "x" * 32, "' OR 1=1 --"):
        forged = httpx.Client(base_url=url, timeout=30, cookies={"sb_participant": guess})
        assert forged.get("/api/state").status_code == 401
        r = forged.post("/api/answer", json={"position": 0, **GOOD})
        assert (r.status_code, r.json()) == (
            401,
            {"error": "unknown participant: open the consent page to start the study"},
        )
    c = _participant(url)
    pid = c.cookies["sb_participant"]
    assert len(pid) == 32
    assert c.post("/api/consent", json={"consent": True}).status_code == 200  # same participant, not a new one
    assert c.cookies["sb_participant"] == pid


def test_nothing_else_is_reachable(server, study):
    url, _db = server
    a, b = _participant(url), _participant(url)
    sa = a.get("/api/state").json()
    time.sleep(1.0)
    assert a.post("/api/answer", json={"position": 0, **GOOD}).status_code == 201
    sb = b.get("/api/state").json()
    assert set(sb) == {"position", "total", "done", "clip"} and sb["position"] == 0  # B sees only B's progress
    assert a.get(sa["clip"]).status_code == 200
    assert b.get("/api/answer").status_code == 405  # no way to read answers back
    clip = sa["clip"].removeprefix("/media/")
    for path in (
        "/manifest.json",
        "/media/manifest.json",
        "/media/../manifest.json",
        "/media/..%2fmanifest.json",
        "/media/%2e%2e%2fmanifest.json",
        "/media/%2e%2e/manifest.json",
        f"/media/{clip}/../../manifest.json",
        "/media/..%2f..%2fresponses.sqlite",
        "/responses.sqlite",
        "/media/",
        "/media",
        "/media/%00",
        "/media/" + "0" * 32 + ".mp4",
        "/static/manifest.json",
        "//etc/passwd",
        "/media/....//manifest.json",
    ):
        status, body = _raw_get(url, path)
        assert status == 404, (path, status)
        assert b"method" not in body and b"clip_a" not in body
    manifest = read_manifest(study)
    leaks = ("rt", "nnr", "zhu", "ours", "clip_a", "clip_b", "method", "song")
    for text in (a.get("/").text, a.get("/survey").text, str(sa), str(sb)):
        words = set(text.replace('"', " ").replace("/", " ").replace(".", " ").split())
        assert not words & set(leaks)
    assert {q.clip for q in manifest.questions} >= {clip}


def test_admin_needs_the_token(server):
    url, _db = server
    c = httpx.Client(base_url=url, timeout=30)
    assert c.get("/api/admin").status_code == 401
    assert c.get("/api/admin", headers={"Authorization": "Bearer wrong"}).status_code == 403
    assert c.get("/admin?token=wrong").status_code == 403
    counts = c.get("/api/admin", headers={"Authorization": f"Bearer {ADMIN_TOKEN}"}).json()
    assert set(counts) == {"participants", "complete", "answers", "questions"} and counts["questions"] == 16
    assert "Complete submissions" in c.get(f"/admin?token={ADMIN_TOKEN}").text


def _serve_fails(args, message):
    proc = subprocess.run(
        study_command("serve", *args, "--port", "0"), env=child_env(), capture_output=True, text=True, timeout=120
    )
    assert (proc.returncode, proc.stderr) == (2, f"singingbot study: error: {message}\n")


def test_serve_bad_input(study, tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    _serve_fails(
        [str(empty), "--db", str(tmp_path / "r.sqlite")],
        f"{empty}: no manifest.json; make the study first with `singingbot study make`",
    )
    corrupt = tmp_path / "corrupt.sqlite"
    corrupt.write_bytes(b"this is not a database" * 100)
    _serve_fails(
        [str(study), "--db", str(corrupt)],
        f"{corrupt}: not a usable SQLite responses database (file is not a database)",
    )
    _serve_fails(
        [str(study), "--db", str(study / "media" / "r.sqlite")],
        f"--db {study / 'media' / 'r.sqlite'}: must not be inside the served folder {study / 'media'}",
    )
    broken = tmp_path / "broken"
    shutil.copytree(study, broken)
    first = read_manifest(broken).questions[0]
    (broken / "media" / first.clip).unlink()
    _serve_fails(
        [str(broken), "--db", str(tmp_path / "r2.sqlite")],
        f"{broken / 'media' / first.clip}: clip of question 1 is missing",
    )


def test_report_bad_input(tmp_path, capsys):
    from singingbot.cli import main

    corrupt = tmp_path / "corrupt.sqlite"
    corrupt.write_bytes(b"\x00garbage" * 200)
    assert main(["study", "report", "--db", str(corrupt)]) == 2
    assert capsys.readouterr().err == (
        f"singingbot study: error: {corrupt}: not a usable SQLite responses database (file is not a database)\n"
    )
    assert main(["study", "report", "--db", str(tmp_path / "none.sqlite")]) == 2
    assert (
        capsys.readouterr().err
        == f"singingbot study: error: {tmp_path / 'none.sqlite'}: responses database not found\n"
    )
    bad = tmp_path / "bad.csv"
    bad.write_text(
        "participant,question,song,method,realism,resonance,lipsync,watched_s,submitted_at\n"
        "p1,1,s,rt,7,3,3,7.0,2026-12-01T00:00:00Z\n"
    )
    assert main(["study", "report", "--from-csv", str(bad)]) == 2
    assert capsys.readouterr().err == f"singingbot study: error: {bad} line 2: realism 7 is outside 1-5\n"
    assert main(["study", "report", "--from-csv", str(bad), "--export-csv", str(bad)]) == 2
    assert capsys.readouterr().err == (
        f"singingbot study: error: {bad}: --export-csv is also the input --from-csv; refusing to write over it\n"
    )


def test_each_participant_has_a_stored_seeded_order(server):
    import json
    import random
    import sqlite3

    url, db = server
    for _ in range(5):
        _participant(url)
    with sqlite3.connect(db) as con:
        rows = con.execute("SELECT order_seed, question_order FROM participants").fetchall()
    orders = [json.loads(o) for _, o in rows]
    assert len(rows) >= 5 and all(sorted(o) == list(range(1, 17)) for o in orders)
    assert all(random.Random(seed).sample(range(1, 17), 16) == o for (seed, _), o in zip(rows, orders, strict=True))
    assert len({tuple(o) for o in orders}) == len(orders)
