"""Metrics as plug-ins: a metric in one new file (in the plug-in folder, or a package's entry point), nothing else
edited, reaches ``evaluate``, ``singingbot eval``'s flags, JSON and report, the table aggregation and
``benchmarks/table1.py``'s tables."""

import argparse
import importlib.util
import json
import sys

import numpy as np
import pytest
from plugin_support import plugin_distribution, plugin_file

from singingbot.benchmarking import summarize_row
from singingbot.benchmarking.tables import markdown_table
from singingbot.cli import OneLineParser, common_options
from singingbot.errors import ConfigError
from singingbot.io.video import Mp4Writer
from singingbot.metrics import Unavailable, evaluate
from singingbot.metrics.edr_math import emotion_dynamic_range
from singingbot.metrics.emotion_recognition.recognizer import EmotionFrame
from singingbot.metrics.eval_report import format_report
from singingbot.metrics.metric import EvalInputs
from singingbot.metrics.plugins.edr import Edr, EdrScore
from singingbot.metrics.registry import (
    METRICS,
    column_key,
    metric_class,
    metric_name,
    metric_names,
    metric_options,
    table_columns,
)
from singingbot.paths import project_root
from singingbot.registry import UnknownPluginError

TOY_METRIC = '''"""Mean grey level of the frames, 0..255, times --brightness-gain (a toy: needs no face)"""

import numpy as np

from singingbot.metrics.metric import Metric, MetricOption, Unavailable


class MeanBrightness(Metric):
    name = "brightness"
    label = "mean brightness"
    higher_is_better = True
    decimals = 1
    options = (MetricOption("brightness_gain", "multiply the grey level by this (default 1)", type=float),)

    def __init__(self, inputs):
        super().__init__(inputs)
        self.levels = []

    def on_frame(self, t, rgb, observation):
        self.levels.append(float(rgb.mean()))

    def finish(self, audio):
        gain = self.inputs.options.get("brightness_gain") or 1.0
        return gain * float(np.mean(self.levels)) if self.levels else Unavailable("no frames")


PLUGIN = MeanBrightness
'''


@pytest.fixture
def toy(tmp_path):
    """The toy metric as one new file in the plug-in folder (the folder is extended with a temporary one)."""
    with plugin_file(METRICS, "brightness", TOY_METRIC, tmp_path / "more_metric_plugins") as name:
        yield name


@pytest.fixture
def outside_toy(tmp_path):
    """The toy metric from a package outside the repository: an entry point in group ``singingbot.metrics``."""
    with plugin_distribution(
        METRICS, "brightness", TOY_METRIC, tmp_path, module="toy_metrics_pkg.brightness", distribution="toy-metrics"
    ) as name:
        yield name


def eval_parser() -> argparse.ArgumentParser:
    from singingbot.metrics.cli import register

    parser = OneLineParser(prog="singingbot")
    register(parser.add_subparsers(dest="command", required=True), common_options())
    return parser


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
    assert metric_names() == ("lse", "envelope_sync", "edr", "fidelity")
    keys = [c.key for c in table_columns()]
    assert keys == [
        "lse_d", "lse_c", "envelope_sync_r0", "envelope_sync_best", "envelope_sync_offset", "edr", "fidelity"
    ]  # fmt: skip
    assert [c.key for c in table_columns() if c.in_paper] == ["lse_d", "lse_c", "edr"]
    assert [o.name for o in metric_options()] == ["syncnet_weights", "plot", "emotion_model", "emotion_backend"]


def test_a_metric_file_in_the_plugin_folder_is_found_with_its_option(toy):
    assert metric_names() == ("lse", "envelope_sync", "edr", "fidelity", "brightness")
    assert METRICS.entry("brightness").summary.startswith("Mean grey level of the frames")
    assert metric_class("brightness").__module__ == "singingbot.metrics.plugins.brightness"
    assert table_columns()[-1].key == "brightness"
    parser = eval_parser()
    args = parser.parse_args(
        ["eval", "v.mp4", "--audio", "a.wav", "--brightness-gain", "2.5", "--metrics", "brightness"]
    )
    assert args.brightness_gain == 2.5 and args.metrics == ("brightness",)
    text = parser._subparsers._group_actions[0].choices["eval"].format_help()
    assert "--brightness-gain BRIGHTNESS_GAIN" in text and "multiply the grey level by this" in text
    assert "brightness: Mean grey level of the frames" in " ".join(text.split())


def test_a_metric_of_an_outside_package_is_found_by_its_entry_point(outside_toy):
    assert metric_names()[-1] == "brightness"
    assert METRICS.entry("brightness").origin == "toy-metrics"
    assert metric_class("brightness").__module__ == "toy_metrics_pkg.brightness"
    assert [o.name for o in metric_options()][-1] == "brightness_gain"
    args = eval_parser().parse_args(["eval", "v.mp4", "--audio", "a.wav", "--brightness-gain", "3"])
    assert args.brightness_gain == 3.0


def test_old_sync_names_map_to_envelope_sync():
    assert metric_name("sync") == metric_name("envelope_sync") == "envelope_sync"
    assert metric_class("sync").name == "envelope_sync"
    assert eval_parser().parse_args(["eval", "v.mp4", "--audio", "a.wav", "--metrics", "sync,edr,sync"]).metrics == (
        "envelope_sync",
        "edr",
    )
    assert [column_key(k) for k in ("sync_r0", "sync_best", "sync_offset", "edr")] == [
        "envelope_sync_r0", "envelope_sync_best", "envelope_sync_offset", "edr"
    ]  # fmt: skip


@pytest.mark.slow
def test_a_new_metric_reaches_eval_report_and_tables(toy, grey_clip, tmp_path, capsys):
    assert metric_names()[-1] == "brightness"
    doubled = evaluate(grey_clip / "grey.mp4", grey_clip / "song.wav", metrics=("brightness",), brightness_gain=2.0)
    res = evaluate(grey_clip / "grey.mp4", grey_clip / "song.wav", metrics=("brightness", "edr"))
    assert res.value("brightness") == pytest.approx(100.0, abs=1.5)  # H.264 keeps a flat grey within a level or so
    assert doubled.value("brightness") == pytest.approx(2 * res.value("brightness"))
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
    assert main([*argv[:-3], "--json", str(tmp_path / "g.json"), "--brightness-gain", "2", "-q"]) == 0
    assert json.loads((tmp_path / "g.json").read_text())["brightness"] == pytest.approx(2 * d["brightness"])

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
    # rounding the points to 4 decimals moves this set's EDR in the 4th decimal
    assert f"{emotion_dynamic_range(points.round(4)).area:.4f}" != f"{emotion_dynamic_range(points).area:.4f}"
    score = _edr_of([tuple(p) for p in points])
    path = tmp_path / "run.json"
    path.write_text(json.dumps(Edr.to_json(score)))
    printed = Edr.report_rows(score)[0][1].split()[0]
    assert f"{compare_plot([path], tmp_path / 'c.png')['run']:.4f}" == printed == f"{score.area:.4f}"
    old = {**Edr.to_json(score), "edr_va_points": points.round(4).tolist()}  # a file with rounded points
    path.write_text(json.dumps(old))
    assert f"{compare_plot([path], tmp_path / 'c.png')['run']:.4f}" == printed


def test_an_unknown_metric_name_is_a_config_error(tmp_path):
    with pytest.raises(UnknownPluginError) as info:
        evaluate(tmp_path / "none.mp4", tmp_path / "none.wav", metrics=("lse-d",))
    assert isinstance(info.value, ConfigError)
    assert str(info.value) == "unknown metric 'lse-d'; expected one of lse, envelope_sync, edr, fidelity"


def test_an_unknown_metric_on_the_command_line_is_one_line_exit_2(capsys):
    with pytest.raises(SystemExit) as info:
        eval_parser().parse_args(["eval", "v.mp4", "--audio", "a.wav", "--metrics", "lse,lse-d"])
    assert info.value.code == 2
    assert capsys.readouterr().err == (
        "singingbot eval: error: argument --metrics: unknown metric 'lse-d'; "
        "expected one of lse, envelope_sync, edr, fidelity (see --help)\n"
    )


def test_an_option_no_metric_declares_is_refused_before_any_work(tmp_path):
    with pytest.raises(TypeError) as info:
        evaluate(tmp_path / "none.mp4", tmp_path / "none.wav", syncnet_weight="x")
    assert str(info.value) == (
        "evaluate() got unexpected option(s) syncnet_weight; "
        "metric options: syncnet_weights, plot, emotion_model, emotion_backend"
    )
