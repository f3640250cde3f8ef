"""docs/extending.md names every registry's plug-in folder and entry-point group, as the code has them."""

import ast
import re
from pathlib import Path

from singingbot.paths import project_root

ROOT = project_root()


def _registries() -> list[tuple[str, str]]:
    """``(package, group)`` of every ``Registry(...)`` made in the package's code."""
    found = []
    for path in (ROOT / "singingbot").rglob("*.py"):
        if path.name == "registry.py" and path.parent.name == "singingbot":
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "Registry":
                kind, package = (a.value for a in node.args[:2])
                group = next((k.value.value for k in node.keywords if k.arg == "group"), f"singingbot.{kind}s")
                found.append((package, group))
    return found


def test_every_registry_is_a_row_of_the_extending_page():
    page = (ROOT / "docs" / "extending.md").read_text(encoding="utf-8")
    rows = [line for line in page.splitlines() if line.startswith("| ") and "`" in line]
    registries = _registries()
    assert len(registries) == 6
    for package, group in registries:
        folder = package.removeprefix("singingbot.").replace(".", "/") + "/"
        assert any(f"`{folder}`" in row and f"`{group}`" in row for row in rows), (folder, group)
    assert len([r for r in rows if re.search(r"`singingbot\.\w+`", r)]) == len(registries)


def test_every_plugin_folder_holds_only_plugins_and_its_files_have_a_help_line():
    from singingbot.registry import Registry

    for package, _group in _registries():
        registry = Registry("x", package, group="")
        assert registry.names(), package
        for entry in registry.entries():
            assert entry.summary, f"{entry.module}: no docstring line to show in --help"
        assert Path(ROOT, *package.split(".")).is_dir()
