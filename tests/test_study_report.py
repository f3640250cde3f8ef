"""``study report``: planted means come back exactly, and the tests equal scipy's on the same data."""

import csv
import datetime as dt
import json

import numpy as np
import pytest
from scipy import stats

from singingbot.cli import main
from singingbot.study import holm, read_ratings_csv
from singingbot.study.manifest import Manifest, Question
from singingbot.study.paper import PAPER_TABLE2
from singingbot.study.store import StudyStore

METHODS = ("rt", "nnr", "zhu", "ours")
CRITERIA = ("realism", "resonance", "lipsync")
N_PARTICIPANTS, PER_METHOD = 50, 4  # 200 ratings per method: every two-decimal mean is exact


def plant(tmp_path, means=PAPER_TABLE2, seed=0):
    """A responses CSV whose per-method means are exactly ``means``; returns (path, ratings array)."""
    rng = np.random.default_rng(seed)
    n = N_PARTICIPANTS * PER_METHOD
    values = {}
    for m in METHODS:
        for c in CRITERIA:
            total = round(means[m][c] * n)
            base = total // n
            v = np.full(n, base)
            v[rng.choice(n, total - base * n, replace=False)] += 1
            values[m, c] = rng.permutation(v).reshape(N_PARTICIPANTS, PER_METHOD)
    path = tmp_path / "planted.csv"
    t0 = dt.datetime(2026, 12, 1, tzinfo=dt.UTC)
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow("participant,question,song,method,realism,resonance,lipsync,watched_s,submitted_at".split(","))
        for p in range(N_PARTICIPANTS):
            for j, m in enumerate(METHODS):
                for s in range(PER_METHOD):
                    q = 1 + s * len(METHODS) + j
                    when = (t0 + dt.timedelta(seconds=60 * p + q)).isoformat().replace("+00:00", "Z")
                    w.writerow([f"p{p:03d}", q, f"song{s}", m, *(values[m, c][p, s] for c in CRITERIA), 7.0, when])
    return path, values


def test_holm_step_down():
    assert holm([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])
    assert holm([0.5, 0.001]) == pytest.approx([0.5, 0.002])
    assert holm([0.9, 0.8]) == [1.0, 1.0]
    assert holm([0.02, 0.2, 0.3]) == pytest.approx([0.06, 0.4, 0.4])


def test_planted_means_and_scipy_tests_reproduced(tmp_path, capsys):
    path, values = plant(tmp_path)
    out = tmp_path / "t2.json"
    assert (
        main(
            [
                "study",
                "report",
                "--from-csv",
                str(path),
                "--json",
                str(out),
                "--plot",
                str(tmp_path / "t2.png"),
                "--export-csv",
                str(tmp_path / "again.csv"),
            ]
        )
        == 0
    )
    md = capsys.readouterr().out
    doc = json.loads(out.read_text())
    assert set(doc) == {"table2", "tests"}
    assert list(doc["table2"]) == list(METHODS)
    for m in METHODS:
        for c in CRITERIA:
            cell = doc["table2"][m][c]
            assert cell["mean"] == pytest.approx(PAPER_TABLE2[m][c], abs=1e-12)
            assert cell["std"] == pytest.approx(np.std(values[m, c], ddof=1), rel=1e-12)
            assert cell["n"] == N_PARTICIPANTS * PER_METHOD
    for c in CRITERIA:
        per_participant = np.stack([values[m, c].mean(axis=1) for m in METHODS], axis=1)
        fr = stats.friedmanchisquare(*per_participant.T)
        assert doc["tests"][c]["friedman"] == {
            "statistic": pytest.approx(fr.statistic, rel=1e-12),
            "p": pytest.approx(fr.pvalue, rel=1e-9),
        }
        pairs = doc["tests"][c]["pairs"]
        assert [(p["a"], p["b"]) for p in pairs] == [
            ("rt", "nnr"),
            ("rt", "zhu"),
            ("rt", "ours"),
            ("nnr", "zhu"),
            ("nnr", "ours"),
            ("zhu", "ours"),
        ]
        raw = []
        for p in pairs:
            w = stats.wilcoxon(per_participant[:, METHODS.index(p["a"])], per_participant[:, METHODS.index(p["b"])])
            assert p["statistic"] == pytest.approx(w.statistic, rel=1e-12)
            assert p["p"] == pytest.approx(w.pvalue, rel=1e-9)
            assert p["n"] == N_PARTICIPANTS
            raw.append(w.pvalue)
        assert [p["p_holm"] for p in pairs] == pytest.approx(holm(raw), rel=1e-9)
    # the Markdown puts the paper's Table II beside the measured one (planted = paper here)
    assert "50 complete submissions of 16 questions; paper: 40" in md
    rt_line = next(line for line in md.splitlines() if line.startswith("| RT |"))
    cells = [c.strip() for c in rt_line.strip("|").split("|")]
    assert cells[1].startswith("1.21 ± ") and cells[1].endswith("(n=200)")
    assert cells[4:] == ["1.21", "1.32", "1.33"]
    ours = next(line for line in md.splitlines() if line.startswith("| Ours |"))
    assert [c.strip() for c in ours.strip("|").split("|")][4:] == ["3.02", "3.05", "3.57"]
    assert (tmp_path / "t2.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # CSV round trip: the export reads back as the same ratings
    a, b = read_ratings_csv(path), read_ratings_csv(tmp_path / "again.csv")
    assert [r[:8] for r in map(tuple, (x.__dict__.values() for x in a.rows))] == [
        r[:8] for r in map(tuple, (x.__dict__.values() for x in b.rows))
    ]
    assert [x.submitted_at for x in a.rows] == pytest.approx([x.submitted_at for x in b.rows], abs=1e-3)


def test_incomplete_participants_are_left_out_of_csv(tmp_path, capsys):
    path, _ = plant(tmp_path)
    lines = path.read_text().splitlines()
    path.write_text("\n".join(lines[:-1]) + "\n")  # the last participant loses one answer
    out = tmp_path / "t2.json"
    assert main(["study", "report", "--from-csv", str(path), "--json", str(out)]) == 0
    assert "49 complete submissions" in capsys.readouterr().out
    assert json.loads(out.read_text())["table2"]["rt"]["realism"]["n"] == 49 * PER_METHOD


def _tiny_manifest(tmp_path) -> Manifest:
    qs = tuple(
        Question(i + 1, f"{i:032x}.mp4", f"song{i // 3}", ("rt", "nnr", "ours")[i % 3], 0.0, 0.0, "x") for i in range(6)
    )
    return Manifest(tmp_path, qs, ("rt", "nnr", "ours"), 1.0, 0, False)


def test_report_from_database_counts_complete_submissions_only(tmp_path, capsys):
    manifest = _tiny_manifest(tmp_path)
    db = tmp_path / "responses.sqlite"
    store = StudyStore(db, manifest)  # clips of 0 s: no watching needed, so answers can go in at once
    expected = {m: [] for m in manifest.methods}
    for k in range(4):
        order = [6, 5, 4, 3, 2, 1] if k % 2 else [1, 2, 3, 4, 5, 6]
        pid = store.create_participant(order, k)
        for pos, number in enumerate(order[: 6 if k < 3 else 4]):  # participant 3 stops after 4 questions
            store.serve(pid, pos)
            r = 1 + (k + number) % 5
            store.submit(pid, pos, {"realism": r, "resonance": 2, "lipsync": 5}, 0.0)
            if k < 3:
                expected[manifest.questions[number - 1].method].append(r)
    assert (
        main(
            [
                "study",
                "report",
                "--db",
                str(db),
                "--json",
                str(tmp_path / "t.json"),
                "--export-csv",
                str(tmp_path / "r.csv"),
            ]
        )
        == 0
    )
    md = capsys.readouterr().out
    assert "3 complete submissions of 6 questions" in md
    doc = json.loads((tmp_path / "t.json").read_text())
    for m in manifest.methods:
        assert doc["table2"][m]["realism"]["mean"] == pytest.approx(np.mean(expected[m]))
        assert doc["table2"][m]["realism"]["n"] == 6
        assert doc["table2"][m]["lipsync"] == {"mean": 5.0, "std": 0.0, "n": 6}
    rows = list(csv.DictReader((tmp_path / "r.csv").open()))
    assert len(rows) == 18 and list(rows[0]) == [
        "participant",
        "question",
        "song",
        "method",
        "realism",
        "resonance",
        "lipsync",
        "watched_s",
        "submitted_at",
    ]
    assert all(r["participant"].startswith("p") and len(r["participant"]) == 11 for r in rows)
    assert rows[0]["submitted_at"].endswith("Z")
    # the exported CSV gives the same JSON as the database
    assert main(["study", "report", "--from-csv", str(tmp_path / "r.csv"), "--json", str(tmp_path / "t2.json")]) == 0
    assert json.loads((tmp_path / "t2.json").read_text()) == doc
