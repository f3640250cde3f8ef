"""``singingbot eval-plot``: several eval JSONs -> one Fig. 3-style PNG with each method's EDR."""

import json

import numpy as np
import pytest

from singingbot.errors import ConfigError
from singingbot.metrics.compare_plot import compare_plot, load_edr_json


def _write(path, points, backend="fer-7class-tflite+RussellMehrabian1977-VA"):
    path.write_text(json.dumps({"edr_va_points": np.asarray(points).tolist(), "edr_backend": backend}))
    return path


def test_two_methods_in_one_plot(tmp_path):
    rng = np.random.default_rng(0)
    square = np.vstack([[[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]], rng.uniform(-0.4, 0.4, (15, 2))])
    tri = np.array([[0, 0], [0.2, 0], [0, 0.2], [0.05, 0.05]])
    a, b = _write(tmp_path / "ours.json", square), _write(tmp_path / "nnr.json", tri)
    out = tmp_path / "fig3.png"
    edrs = compare_plot([a, b], out, labels=["Ours", "NNR"])
    assert edrs == {"Ours": pytest.approx(1.0), "NNR": pytest.approx(0.02)}
    assert out.read_bytes()[:4] == b"\x89PNG" and out.stat().st_size > 10_000
    res, backend = load_edr_json(a)
    assert backend.startswith("fer-") and res.area == pytest.approx(1.0)


def test_errors_name_the_file_and_the_problem(tmp_path):
    with pytest.raises(ConfigError, match=r"none\.json: eval JSON not found"):
        load_edr_json(tmp_path / "none.json")
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(ConfigError, match=r"bad\.json: not a readable JSON file"):
        load_edr_json(tmp_path / "bad.json")
    (tmp_path / "noedr.json").write_text(json.dumps({"edr": None, "edr_va_points": None}))
    with pytest.raises(ConfigError, match=r"noedr\.json: key 'edr_va_points' is missing or empty"):
        load_edr_json(tmp_path / "noedr.json")
    a = _write(tmp_path / "a.json", [[0, 0], [1, 0], [0, 1]])
    b = _write(tmp_path / "b.json", [[0, 0], [1, 0], [0, 1]], backend="hsemotion:enet_b0_8_va_mtl")
    with pytest.raises(ConfigError, match="different emotion backends are not comparable"):
        compare_plot([a, b], tmp_path / "x.png")
    with pytest.raises(ConfigError, match="got 1 labels for 2 JSON files"):
        compare_plot([a, a], tmp_path / "x.png", labels=["one"])


def test_eval_plot_command(tmp_path, capsys):
    import argparse

    from singingbot.cli import common_options, run_guarded
    from singingbot.metrics.cli import register

    parser = argparse.ArgumentParser(prog="singingbot")
    register(parser.add_subparsers(dest="command", required=True), common_options())
    a = _write(tmp_path / "ours.json", [[0, 0], [1, 0], [0, 1], [0.1, 0.1]])
    args = parser.parse_args(["eval-plot", str(a), "-o", str(tmp_path / "f.png")])
    assert run_guarded("singingbot eval-plot", args.func, args) == 0
    assert capsys.readouterr().out.splitlines()[0] == "ours\tEDR 0.5000"
    args = parser.parse_args(["eval-plot", str(tmp_path / "gone.json"), "-o", str(tmp_path / "f.png")])
    assert run_guarded("singingbot eval-plot", args.func, args) == 2
    assert (
        capsys.readouterr().err.strip() == f"singingbot eval-plot: error: {tmp_path / 'gone.json'}: eval JSON not found"
    )
