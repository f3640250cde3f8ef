"""The paper's baselines by name: every file of :mod:`singingbot.baselines.plugins`, then entry points.

A baseline is one module providing ``PLUGIN = <a Baseline subclass>`` whose ``kind`` is the plug-in's name (the
``kind`` saved in its model files) and whose ``label`` is its row in the paper's Table I. A package outside this
repository adds one with an entry point in the group ``singingbot.baselines``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from singingbot.registry import PluginLoadError, Registry

if TYPE_CHECKING:
    from singingbot.baselines.base import Baseline

PAPER_ORDER: tuple[str, ...] = ("rt", "nnr", "zhu")
"""The built-in baselines in the paper's row order; others follow, sorted by name."""

BASELINES: Registry[type[Baseline]] = Registry("baseline", "singingbot.baselines.plugins", order=PAPER_ORDER)


def baseline_names() -> tuple[str, ...]:
    """Every baseline name, in row order."""
    return BASELINES.names()


def baseline_class(name: str) -> type[Baseline]:
    """The class of baseline ``name``, imported on first use.

    Raises
    ------
    UnknownPluginError
        An unknown name: ``unknown baseline 'svm'; expected one of rt, nnr, zhu``.
    PluginLoadError
        The plug-in cannot be imported, or its ``PLUGIN`` is not a Baseline subclass of that ``kind``.
    """
    from singingbot.baselines.base import Baseline

    cls = BASELINES.load(name)
    if not (isinstance(cls, type) and issubclass(cls, Baseline)):
        raise PluginLoadError(f"baseline {name!r}: PLUGIN of {BASELINES.entry(name).module} is not a Baseline subclass")
    if cls.kind != name:
        raise PluginLoadError(f"baseline {name!r}: {cls.__name__}.kind is {cls.kind!r}; expected {name!r}")
    return cls


def baseline_labels() -> dict[str, str]:
    """``{name: row label}`` of every baseline (``{"rt": "RT", "nnr": "NNR", "zhu": "Zhu et al."}``)."""
    return {name: baseline_class(name).label for name in baseline_names()}
