"""Emotion backends as plug-ins: one file each, found by the Registry, listed in ``--emotion-backend``."""

import pytest
from plugin_support import plugin_file

from singingbot.errors import ConfigError
from singingbot.metrics.emotion_recognition.recognizer import EmotionFrame
from singingbot.metrics.emotion_recognition.registry import (
    EMOTION_BACKENDS,
    backend_name,
    backend_names,
    load_backend,
    open_backend,
)
from singingbot.registry import UnknownPluginError

FIXED_BACKEND = '''"""Fixed: every face is mildly happy (a toy)"""

from singingbot.metrics.emotion_recognition.recognizer import EmotionBackend, EmotionFrame


class Fixed:
    name = "fixed-toy"
    paper_comparable = False

    def predict(self, rgb, landmarks):
        return EmotionFrame(0.5, 0.25, "happy", {"happy": 1.0})


PLUGIN = EmotionBackend(lambda model: Fixed())
'''


@pytest.fixture
def fixed_backend(tmp_path):
    with plugin_file(EMOTION_BACKENDS, "fixed", FIXED_BACKEND, tmp_path / "more_backends") as name:
        yield name


def test_builtin_backends_default_first_with_one_line_help():
    assert backend_names() == ("facs", "fer", "hsemotion")
    summaries = {e.name: e.summary for e in EMOTION_BACKENDS.entries()}
    assert summaries["facs"].startswith("Offline default: MediaPipe's blendshapes -> FACS action units")
    assert summaries["hsemotion"].startswith("Paper-comparable: a user-supplied HSEmotion")
    assert load_backend("hsemotion").model_env == "SINGINGBOT_HSEMOTION_MODEL"
    assert load_backend("facs").model_env is None


def test_a_backend_file_in_the_plugin_folder_is_found_opened_and_offered(fixed_backend, monkeypatch):
    monkeypatch.delenv("SINGINGBOT_EMOTION_BACKEND", raising=False)
    assert backend_names() == ("facs", "fer", "fixed", "hsemotion")
    assert backend_name("fixed") == "fixed"
    recognizer = open_backend("fixed")
    assert recognizer.name == "fixed-toy"
    assert recognizer.predict(None, None) == EmotionFrame(0.5, 0.25, "happy", {"happy": 1.0})

    from test_metrics_plugins import eval_parser

    parser = eval_parser()
    assert parser.parse_args(["eval", "v.mp4", "--audio", "a.wav", "--emotion-backend", "fixed"]).emotion_backend == (
        "fixed"
    )
    text = " ".join(parser._subparsers._group_actions[0].choices["eval"].format_help().split())
    assert "{facs,fer,fixed,hsemotion}" in text and "fixed: Fixed: every face is mildly happy" in text


def test_unknown_backend_fails_before_any_work(tmp_path, monkeypatch):
    from singingbot.metrics import evaluate

    monkeypatch.delenv("SINGINGBOT_EMOTION_BACKEND", raising=False)
    with pytest.raises(UnknownPluginError) as info:  # the video does not exist: nothing was read
        evaluate(tmp_path / "none.mp4", tmp_path / "none.wav", metrics=("envelope_sync",), emotion_backend="affect")
    assert isinstance(info.value, ConfigError)
    assert str(info.value) == "unknown emotion backend 'affect'; expected one of facs, fer, hsemotion"


def test_unknown_backend_on_the_command_line_is_one_line_exit_2(capsys):
    from test_metrics_plugins import eval_parser

    with pytest.raises(SystemExit) as info:
        eval_parser().parse_args(["eval", "v.mp4", "--audio", "a.wav", "--emotion-backend", "affect"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.endswith(") (see --help)\n")  # argparse quotes the choices per Python version
    assert err.startswith("singingbot eval: error: argument --emotion-backend: invalid choice: 'affect' (choose from ")
    assert err.replace("'", "").split("(choose from ")[1].startswith("facs, fer, hsemotion)")
