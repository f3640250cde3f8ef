"""The one registry pattern: plug-ins found by file and by entry point, named, listed and loaded."""

import sys

import pytest

from singingbot.errors import ConfigError
from singingbot.registry import PluginLoadError, Registry, UnknownPluginError, load_all


@pytest.fixture
def plugin_tree(tmp_path, monkeypatch):
    pkg = tmp_path / "demo_plugins"
    pkg.mkdir()
    (pkg / "__init__.py").write_text('"""Plug-in folder."""\n')
    (pkg / "_helpers.py").write_text("X = 1\n")
    (pkg / "zeta.py").write_text('"""The last one.\n\nMore text."""\nPLUGIN = "z"\n')
    (pkg / "alpha.py").write_text('"""Alpha does a."""\nPLUGIN = "a"\n')
    (pkg / "renamed.py").write_text('"""Goes by another name."""\nNAME = "beta"\nPLUGIN = "b"\n')
    (pkg / "broken.py").write_text('"""Imports fail."""\nimport no_such_module_xyz\n')
    (pkg / "empty.py").write_text('"""Provides nothing."""\n')
    dist = tmp_path / "outside_pkg-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: outside-pkg\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text("[demo.things]\nextra = outside_mod:THING\nalpha = outside_mod:THING\n")
    (tmp_path / "outside_mod.py").write_text('"""From another package."""\nTHING = "outside"\n')
    monkeypatch.syspath_prepend(str(tmp_path))
    yield
    for name in [m for m in sys.modules if m.startswith(("demo_plugins", "outside_mod"))]:
        del sys.modules[name]


def test_names_come_from_files_in_order_then_sorted(plugin_tree):
    reg = Registry("thing", "demo_plugins", group="", order=("zeta", "missing"))
    assert reg.names() == ("zeta", "alpha", "beta", "broken", "empty")
    assert "demo_plugins.broken" not in sys.modules  # listing imports nothing
    assert reg.entry("beta").module == "demo_plugins.renamed"
    assert reg.entry("zeta").summary == "The last one."


def test_load_returns_the_attribute(plugin_tree):
    reg = Registry("thing", "demo_plugins", group="")
    assert reg.load("alpha") == "a"
    assert reg.load("beta") == "b"


def test_unknown_name_is_a_config_error_with_the_choices(plugin_tree):
    reg = Registry("thing", "demo_plugins", group="")
    with pytest.raises(UnknownPluginError) as info:
        reg.load("gamma")
    assert isinstance(info.value, ConfigError)
    assert str(info.value) == "unknown thing 'gamma'; expected one of alpha, beta, broken, empty, zeta"


def test_broken_and_empty_plugins_raise_load_errors(plugin_tree):
    reg = Registry("thing", "demo_plugins", group="")
    with pytest.raises(PluginLoadError, match=r"^thing 'broken': cannot import demo_plugins.broken: No module"):
        reg.load("broken")
    with pytest.raises(PluginLoadError) as info:
        reg.load("empty")
    assert str(info.value) == "thing 'empty': module demo_plugins.empty has no 'PLUGIN'"


def test_entry_points_add_plugins_but_cannot_replace_builtins(plugin_tree):
    reg = Registry("thing", "demo_plugins", group="demo.things")
    assert "extra" in reg.names()
    assert reg.load("extra") == "outside"
    assert reg.load("alpha") == "a"
    assert reg.entry("extra").origin == "outside-pkg"
    assert reg.entry("extra").summary == "From another package."
    assert "; extra: From another package.; " in reg.help_text()


def test_help_text_and_load_all(plugin_tree):
    reg = Registry("thing", "demo_plugins", group="", order=("alpha",))
    assert reg.help_text().startswith("alpha: Alpha does a.; beta: Goes by another name.")
    (reg_ok := Registry("thing", "demo_plugins", group="")).refresh()
    with pytest.raises(PluginLoadError):
        load_all(reg_ok)
