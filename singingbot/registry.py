"""One registry pattern for every extension point: a plug-in is one file in a plug-in folder, or an entry point.

A :class:`Registry` is made over a plug-in package (a folder such as ``singingbot/metrics/plugins``). Each module
in that folder whose name does not start with ``_`` is one plug-in: its name is the module's name (or its
``NAME`` string), its one-line help is the first line of its docstring, and what it provides is its module
attribute ``attribute`` (``PLUGIN`` unless the registry says otherwise). Names and help are read from the file
without importing it, so listing plug-ins (``--help``) stays cheap; a plug-in is imported when it is used.

A package outside this repository adds a plug-in with an entry point in the registry's group (for example
``[project.entry-points."singingbot.metrics"] mine = "my_pkg.my_metric:PLUGIN"``); its help is the first
docstring line of the module the entry point names.

Examples
--------
>>> from singingbot.registry import Registry
>>> metrics = Registry("metric", "singingbot.metrics.plugins", order=("lse",))  # doctest: +SKIP
>>> metrics.names()  # doctest: +SKIP
('lse', 'envelope_sync', 'edr', 'fidelity')
"""

from __future__ import annotations

import ast
import importlib
import importlib.metadata
import importlib.util
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any, Generic, TypeVar

from singingbot.errors import ConfigError, SingingBotError

T = TypeVar("T")

__all__ = ["PluginLoadError", "Registry", "RegistryEntry", "UnknownPluginError"]


class UnknownPluginError(ConfigError):
    """A plug-in name that no file of the plug-in folder and no entry point provides."""


class PluginLoadError(SingingBotError):
    """A plug-in exists but cannot be imported, or does not provide what its registry expects."""


@dataclass(frozen=True)
class RegistryEntry:
    """Where one plug-in lives, known without importing it.

    Attributes
    ----------
    name : str
        The plug-in's name, as users type it (``--robot sim``, ``--metrics edr``).
    module : str
        Dotted module path.
    attribute : str
        The module attribute that is the plug-in.
    summary : str
        One line of help (the first docstring line of the module; empty if it has none).
    origin : str
        ``"builtin"`` for a file of the plug-in folder, else the distribution of the entry point.
    """

    name: str
    module: str
    attribute: str
    summary: str
    origin: str = "builtin"


def _module_header(path: Path) -> tuple[str, str | None]:
    """``(first docstring line, NAME string or None)`` of a Python source file, read without importing it."""
    try:
        tree = ast.parse(path.read_text(encoding="utf-8"))
    except (OSError, SyntaxError, UnicodeDecodeError):
        return "", None
    doc = ast.get_docstring(tree) or ""
    summary = doc.strip().splitlines()[0].strip() if doc.strip() else ""
    name = None
    for node in tree.body:
        if isinstance(node, ast.Assign) and len(node.targets) == 1:
            target, value = node.targets[0], node.value
        elif isinstance(node, ast.AnnAssign) and node.value is not None:
            target, value = node.target, node.value
        else:
            continue
        if isinstance(target, ast.Name) and target.id == "NAME" and isinstance(value, ast.Constant):
            if isinstance(value.value, str):
                name = value.value
    return summary, name


class Registry(Generic[T]):
    """The plug-ins of one extension point.

    Parameters
    ----------
    kind : str
        What one plug-in is, for messages and help (``"metric"``, ``"robot"``).
    package : str
        Dotted name of the plug-in folder; every public module in it is a plug-in.
    attribute : str, optional
        The module attribute each plug-in module provides. Default ``"PLUGIN"``.
    group : str or None, optional
        Entry-point group for plug-ins of other packages (default ``"singingbot." + kind + "s"``); ``""`` for none.
    order : sequence of str, optional
        Names listed first, in this order (report and table order); the others follow sorted by name.
    """

    def __init__(
        self,
        kind: str,
        package: str,
        *,
        attribute: str = "PLUGIN",
        group: str | None = None,
        order: Sequence[str] = (),
    ) -> None:
        self.kind = kind
        self.package = package
        self.attribute = attribute
        self.group = f"singingbot.{kind}s" if group is None else group
        self.order = tuple(order)

    @cached_property
    def _entries(self) -> dict[str, RegistryEntry]:
        found: dict[str, RegistryEntry] = {}
        spec = importlib.util.find_spec(self.package)
        folders = list(spec.submodule_search_locations or []) if spec else []
        for folder in folders:
            for path in sorted(Path(folder).glob("*.py")):
                if path.stem.startswith("_"):
                    continue
                summary, declared = _module_header(path)
                name = declared or path.stem
                found[name] = RegistryEntry(name, f"{self.package}.{path.stem}", self.attribute, summary)
        if self.group:
            for point in importlib.metadata.entry_points(group=self.group):
                if point.name in found:
                    continue  # a built-in keeps its name; an outside package cannot replace it silently
                module, _, attribute = point.value.partition(":")
                origin = point.dist.name if point.dist is not None else "entry point"
                found[point.name] = RegistryEntry(
                    point.name,
                    module.strip(),
                    attribute.strip() or self.attribute,
                    _entry_point_summary(module.strip()),
                    origin,
                )
        first = [name for name in self.order if name in found]
        rest = sorted(name for name in found if name not in first)
        return {name: found[name] for name in [*first, *rest]}

    def names(self) -> tuple[str, ...]:
        """Every plug-in name: those of ``order`` first, then the rest sorted."""
        return tuple(self._entries)

    def entries(self) -> tuple[RegistryEntry, ...]:
        """Every plug-in's :class:`RegistryEntry`, in :meth:`names` order."""
        return tuple(self._entries.values())

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def entry(self, name: str) -> RegistryEntry:
        """The entry of ``name``.

        Raises
        ------
        UnknownPluginError
            No plug-in has that name; the message lists the names there are.
        """
        try:
            return self._entries[name]
        except KeyError:
            raise UnknownPluginError(
                f"unknown {self.kind} {name!r}; expected one of {', '.join(self._entries) or '(none installed)'}"
            ) from None

    def load(self, name: str) -> T:
        """What plug-in ``name`` provides (its module's ``attribute``), importing the module on first use.

        Raises
        ------
        UnknownPluginError
            No plug-in has that name.
        PluginLoadError
            Its module cannot be imported or lacks the attribute.
        """
        entry = self.entry(name)
        try:
            module = importlib.import_module(entry.module)
        except ImportError as exc:
            from singingbot.signals import interrupt_behind

            if interrupt_behind(exc) is not None:
                raise
            raise PluginLoadError(f"{self.kind} {name!r}: cannot import {entry.module}: {exc}") from exc
        try:
            return getattr(module, entry.attribute)
        except AttributeError:
            raise PluginLoadError(f"{self.kind} {name!r}: module {entry.module} has no {entry.attribute!r}") from None

    def help_text(self) -> str:
        """``"name: summary"`` of every plug-in, comma-separated, for an option's ``--help``."""
        return "; ".join(f"{e.name}: {e.summary}" if e.summary else e.name for e in self.entries())

    def refresh(self) -> None:
        """Forget what was discovered (after installing a package that adds an entry point)."""
        self.__dict__.pop("_entries", None)

    def __repr__(self) -> str:
        return f"Registry({self.kind!r}, {self.package!r})"


def _entry_point_summary(module: str) -> str:
    spec = importlib.util.find_spec(module) if module else None
    if spec is None or not spec.origin or not spec.origin.endswith(".py"):
        return ""
    return _module_header(Path(spec.origin))[0]


def load_all(registry: Registry[Any]) -> dict[str, Any]:
    """``{name: plug-in}`` of every plug-in of ``registry``, importing each (for code that needs them all)."""
    return {name: registry.load(name) for name in registry.names()}
