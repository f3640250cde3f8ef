"""Metrics as plug-ins: a metric defined here (one new class, nothing else edited) reaches ``evaluate``,
``singingbot eval``'s JSON and report, the table aggregation and ``benchmarks/table1.py``'s tables."""

import importlib.util
import json
import sys

import numpy as np
import pytest

from singingbot.benchmarking import summarize_row
from singingbot.benchmarking.tables import markdown_table
from singingbot.io.video import Mp4Writer
from singingbot.metrics import Metric, Unavailable, evaluate
from singingbot.metrics.edr import emotion_dynamic_range
from singingbot.metrics.emotion_recognition.recognizer import EmotionFrame
from singingbot.metrics.eval_report import format_report
from singingbot.metrics.metric import EvalInputs, forget_metric
from singingbot.metrics.plugins.edr import Edr, EdrScore
from singingbot.metrics.registry import metric_names, table_columns
from singingbot.paths import project_root


def define_toy_metric() -> type[Metric]:
    class MeanBrightness(Metric):
        """Mean grey level of the frames, 0..255 (a toy: needs no face)."""

        name = "brightness"
        label = "mean brightness"
        higher_is_better = True
        decimals = 1

        def __init__(self, inputs):
            super().__init__(inputs)
            self.levels = []

        def on_frame(self, t, rgb, observation):
            self.levels.append(float(rgb.mean()))

        def finish(self, audio):
            return float(np.mean(self.levels)) if self.levels else Unavailable("no frames")

    return MeanBrightness


@pytest.fixture
def toy():
    cls = define_toy_metric()
    yield cls
    forget_metric(cls.name)


@pytest.fixture(scope="module")
def grey_clip(tmp_path_factory):
    from singingbot.io.audio import write_wav

    d = tmp_path_factory.mktemp("toy")
    with Mp4Writer(d / "grey.mp4", 25, 64, 64) as w:
        for _ in range(10):
            w.write(np.full((64, 64, 3), 100, np.uint8))
    write_wav(d / "song.wav", np.zeros(16000, np.float32), 16000)
    return d


def test_builtin_metrics_in_order():
    assert metric_names()[:4] == ("lse", "sync", "edr", "fidelity")
    keys = [c.key for c in table_columns()]
    assert keys[:7] == ["lse_d", "lse_c", "sync_r0", "sync_best", "sync_offset", "edr", "fidelity"]
    assert [c.key for c in table_columns() if c.in_paper] == ["lse_d", "lse_c", "edr"]


@pytest.mark.slow
def test_a_new_metric_reaches_eval_report_and_tables(toy, grey_clip, tmp_path, capsys):
    assert metric_names()[-1] == "brightness"
    res = evaluate(grey_clip / "grey.mp4", grey_clip / "song.wav", metrics=("brightness", "edr"))
    assert res.value("brightness") == pytest.approx(100.0, abs=1.5)  # H.264 keeps a flat grey within a level or so
    assert res.results["lse"] == Unavailable("not requested")
    assert "brightness" in res.timings_s
    d = res.to_dict()
    assert d["brightness"] == res.value("brightness") and d["brightness_reason"] is None
    assert list(d)[-3:] == ["brightness", "brightness_reason", "timings_s"]
    report = format_report(res)
    last = report.splitlines()[-1].split()
    assert last == ["mean", "brightness", f"{res.value('brightness'):.1f}"]

    # singingbot eval: the JSON and the printed table
    from test_metrics_evaluate import main

    out = tmp_path / "e.json"
    argv = ["eval", str(grey_clip / "grey.mp4"), "--audio", str(grey_clip / "song.wav"), "--json", str(out), "-q"]
    assert main(argv) == 0
    assert "mean brightness" in capsys.readouterr().out
    assert json.loads(out.read_text())["brightness"] == pytest.approx(d["brightness"])

    # the table aggregation and table1.py's Markdown (no column list anywhere names the metric)
    dark = {**d, "brightness": 20.0}
    row = summarize_row("M", [d, dark])
    assert row["metrics"]["brightness"]["mean"] == pytest.approx((d["brightness"] + 20.0) / 2)
    unavailable = summarize_row("N", [{"brightness": None, "brightness_reason": "no frames: empty"}])
    assert unavailable["metrics"]["brightness"] == {"mean": None, "std": None, "n": 0, "reason": "no frames: empty"}
    table = markdown_table([row, unavailable])
    assert table.splitlines()[0].endswith("| mean brightness | clips |")
    assert "| unavailable: no frames | 1 |" in table.splitlines()[-1]
    spec = importlib.util.spec_from_file_location("table1_for_toy", project_root() / "benchmarks" / "table1.py")
    table1 = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = table1
    try:
        spec.loader.exec_module(table1)
        method = table1.Method("m", "M", lambda t: None, {}, results={"a": d, "b": dark})
        assert table1.summarize({"m": method}, "m")["metrics"]["brightness"] == row["metrics"]["brightness"]
    finally:
        sys.modules.pop(spec.name, None)


class FixedRecognizer:
    name, paper_comparable = "fixed", False

    def __init__(self, points):
        self.points = iter(points)

    def predict(self, rgb, landmarks):
        v, a = next(self.points)
        return EmotionFrame(v, a, "neutral", {"neutral": 1.0})


class _Face:
    landmarks = np.zeros((478, 3))


def _edr_of(points):
    m = Edr(EvalInputs(video=project_root() / "x.mp4", fps=30.0), FixedRecognizer(points))
    for i in range(len(points)):
        m.on_frame(i / 30, np.zeros((8, 8, 3), np.uint8), _Face())
    return m.finish(np.zeros(16000, np.float32))


def test_edr_of_fewer_than_three_faces_is_unavailable_not_zero():
    one = _edr_of([(0.2, 0.1)])
    assert one == Unavailable("a face in only 1 frame of 1; EDR needs 3 to span an area")
    assert Edr.report_rows(one) == [("EDR", "unavailable: a face in only 1 frame of 1; EDR needs 3 to span an area")]
    two = Unavailable("a face in only 2 frames of 2; EDR needs 3 to span an area")
    assert _edr_of([(0.2, 0.1), (0.3, 0.1)]) == two
    assert Edr.to_json(one)["edr"] is None
    triangle = _edr_of([(0, 0), (1, 0), (0, 1)])
    assert isinstance(triangle, EdrScore) and triangle.area == pytest.approx(0.5)
    still = _edr_of([(0.3, 0.3)] * 5)  # a face that never changes: a measured 0, not unavailable
    assert isinstance(still, EdrScore) and still.area == 0.0


def test_eval_plot_prints_the_edr_eval_printed(tmp_path):
    from singingbot.metrics.compare_plot import compare_plot

    points = np.random.default_rng(2).uniform(-0.6, 0.6, (40, 2))
    # rounding the points to 4 decimals (as a 4-decimal JSON would) moves this set's EDR in the 4th decimal
    assert f"{emotion_dynamic_range(points.round(4)).area:.4f}" != f"{emotion_dynamic_range(points).area:.4f}"
    score = _edr_of([tuple(p) for p in points])
    path = tmp_path / "run.json"
    path.write_text(json.dumps(Edr.to_json(score)))
    printed = Edr.report_rows(score)[0][1].split()[0]
    assert f"{compare_plot([path], tmp_path / 'c.png')['run']:.4f}" == printed == f"{score.area:.4f}"
    old = {**Edr.to_json(score), "edr_va_points": points.round(4).tolist()}  # a file written before the fix
    path.write_text(json.dumps(old))
    assert f"{compare_plot([path], tmp_path / 'c.png')['run']:.4f}" == printed


def test_an_unknown_metric_name_is_a_config_error(tmp_path):
    from singingbot.errors import ConfigError

    with pytest.raises(
        ConfigError, match=r"^unknown metrics \['lse-d'\]; expected a subset of \['lse', 'sync', 'edr', 'fidelity'"
    ):
        evaluate(tmp_path / "none.mp4", tmp_path / "none.wav", metrics=("lse-d",))
