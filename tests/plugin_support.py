"""Adding a plug-in for one test, the two ways a user adds one: a file in the plug-in folder, or an entry point."""

import importlib
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from singingbot.registry import Registry


def _forget(prefix: str) -> None:
    for name in [m for m in sys.modules if m == prefix or m.startswith(prefix + ".")]:
        del sys.modules[name]


@contextmanager
def plugin_file(registry: Registry, name: str, text: str, folder: Path) -> Iterator[str]:
    """``text`` as plug-in ``name`` of ``registry``: the file ``name.py`` in ``folder``, which joins the registry's
    plug-in package for the duration (the repository's own folder is left untouched)."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{name}.py").write_text(text)
    package = importlib.import_module(registry.package)
    package.__path__.append(str(folder))
    importlib.invalidate_caches()
    registry.refresh()
    try:
        yield name
    finally:
        package.__path__.remove(str(folder))
        _forget(f"{registry.package}.{name}")
        registry.refresh()


@contextmanager
def plugin_distribution(
    registry: Registry, name: str, text: str, root: Path, *, module: str, distribution: str
) -> Iterator[str]:
    """``text`` as module ``module`` (dotted: its packages are made) of an installed distribution ``distribution``
    under ``root``, whose entry point ``name`` in the registry's group is ``module:PLUGIN``."""
    *packages, leaf = module.split(".")
    folder = root
    for part in packages:
        folder = folder / part
        folder.mkdir(exist_ok=True)
        (folder / "__init__.py").write_text("")
    (folder / f"{leaf}.py").write_text(text)
    dist = root / f"{distribution.replace('-', '_')}-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {distribution}\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text(f"[{registry.group}]\n{name} = {module}:PLUGIN\n")
    sys.path.insert(0, str(root))
    importlib.invalidate_caches()
    registry.refresh()
    try:
        yield name
    finally:
        sys.path.remove(str(root))
        _forget(module.split(".")[0])
        registry.refresh()
