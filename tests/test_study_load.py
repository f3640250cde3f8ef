"""Load on loopback: 100 concurrent participants, the server SIGKILLed mid-way and restarted.

Bounded and self-stopping: 100 participants x 16 answers, every request with a timeout, a global
deadline, and bounded retries; the only target is the test's own server on 127.0.0.1.
"""

import collections
import signal
import sqlite3
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import httpx
import pytest
from study_support import free_port, shared_study, start_server, stop_server

N_PARTICIPANTS = 100
DEADLINE_S = 420.0
KILL_AFTER_ACKS = 500


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    return shared_study(tmp_path_factory)


def planted(k: int, position: int) -> dict[str, int]:
    return {"realism": 1 + (k + position) % 5, "resonance": 1 + (2 * k + position) % 5, "lipsync": 1 + k % 5}


class Tally:
    """What the clients saw: acknowledged answers, status codes, transport errors."""

    def __init__(self):
        self.lock = threading.Lock()
        self.acked: dict[tuple[str, int], dict[str, int]] = {}
        self.statuses = collections.Counter()
        self.transport_errors = 0

    def status(self, code: int) -> None:
        with self.lock:
            self.statuses[code] += 1


def participant(k: int, base: str, tally: Tally, stop_at: float) -> str:
    """Consent, then answer all 16 questions, waiting the clip's length; retries through a server restart."""
    with httpx.Client(base_url=base, timeout=30.0) as client:

        def call(method: str, path: str, **kw) -> httpx.Response | None:
            for attempt in range(400):
                if time.monotonic() > stop_at:
                    raise TimeoutError(f"participant {k}: deadline")
                try:
                    r = client.request(method, path, **kw)
                except httpx.TransportError:
                    with tally.lock:
                        tally.transport_errors += 1
                    time.sleep(min(0.05 * 2**attempt, 2.0))
                    continue
                tally.status(r.status_code)
                return r
            raise RuntimeError(f"participant {k}: no answer after 400 tries")

        r = call("POST", "/api/consent", json={"consent": True})
        assert r.status_code in (200, 201), r.text
        pid = client.cookies["sb_participant"]
        while True:
            state = call("GET", "/api/state")
            assert state.status_code == 200, state.text
            s = state.json()
            if s["done"]:
                return pid
            time.sleep(1.0)  # the clip is 1 s long: the server checks its own clock
            body = {"position": s["position"], "watched_s": 1.0, **planted(k, s["position"])}
            r = call("POST", "/api/answer", json=body)
            if r.status_code == 201:
                with tally.lock:
                    tally.acked[(pid, s["position"])] = planted(k, s["position"])
            else:
                # after a restart the lost response's answer may be stored already (409), or the new server
                # served the question again too recently (422): resynchronise from the state
                assert r.status_code in (409, 422), r.text


def test_hundred_participants_survive_a_server_kill(study, tmp_path):
    db = tmp_path / "responses.sqlite"
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    proc = start_server(study, db, port)
    tally = Tally()
    stop_at = time.monotonic() + DEADLINE_S
    t0 = time.monotonic()
    try:
        with ThreadPoolExecutor(max_workers=N_PARTICIPANTS) as pool:
            futures = [pool.submit(participant, k, base, tally, stop_at) for k in range(N_PARTICIPANTS)]
            while len(tally.acked) < KILL_AFTER_ACKS and time.monotonic() < stop_at:
                time.sleep(0.05)
            proc.send_signal(signal.SIGKILL)
            proc.wait(10)
            with tally.lock:
                acked_before_kill = dict(tally.acked)
            stop_server(proc)
            proc = start_server(study, db, port)
            pids = [f.result() for f in futures]
    finally:
        stop_server(proc)
    wall = time.monotonic() - t0

    with sqlite3.connect(db) as con:
        complete = con.execute("SELECT COUNT(*) FROM participants WHERE completed_at IS NOT NULL").fetchone()[0]
        stored = {
            (pid, pos): {"realism": a, "resonance": b, "lipsync": c}
            for pid, pos, a, b, c in con.execute(
                "SELECT participant, position, realism, resonance, lipsync FROM answers"
            )
        }
        per_participant = con.execute("SELECT COUNT(*) FROM answers GROUP BY participant").fetchall()
    print(
        f"\nload: {N_PARTICIPANTS} participants, {sum(tally.statuses.values())} responses {dict(tally.statuses)}, "
        f"{tally.transport_errors} transport errors across the kill, {len(acked_before_kill)} answers acknowledged "
        f"before SIGKILL, {len(tally.acked)} in all; DB: {complete} complete, {len(stored)} answers; {wall:.1f} s"
    )
    assert len(set(pids)) == N_PARTICIPANTS
    assert not [c for c in tally.statuses if c >= 500]
    assert len(acked_before_kill) >= KILL_AFTER_ACKS
    assert all(stored.get(key) == value for key, value in acked_before_kill.items())
    assert all(stored.get(key) == value for key, value in tally.acked.items())
    assert complete == N_PARTICIPANTS
    assert len(stored) == 16 * N_PARTICIPANTS and per_participant == [(16,)] * N_PARTICIPANTS
