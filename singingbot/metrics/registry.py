"""The metrics ``singingbot eval`` computes: the built-in plug-ins listed here, then any other
:class:`~singingbot.metrics.metric.Metric` subclass defined (a metric of your own registers itself by being
defined). ``eval``'s JSON and report, and the benchmark tables (:mod:`singingbot.benchmarking.aggregate`,
``benchmarks/table1.py``) read this list; none of them names a metric.
"""

import importlib

from singingbot.metrics.metric import Column, Metric, defined_metrics

BUILTIN_MODULES: tuple[str, ...] = (
    "singingbot.metrics.plugins.lse",
    "singingbot.metrics.plugins.envelope_sync",
    "singingbot.metrics.plugins.edr",
    "singingbot.metrics.plugins.fidelity",
)
"""Modules of the built-in metrics, in report and table order."""


def metric_classes() -> dict[str, type[Metric]]:
    """``{name: class}`` of every registered metric: the built-ins in :data:`BUILTIN_MODULES` order, then others."""
    for module in BUILTIN_MODULES:
        importlib.import_module(module)
    classes = defined_metrics()
    builtin = [name for name, cls in classes.items() if cls.__module__ in BUILTIN_MODULES]
    builtin.sort(key=lambda name: BUILTIN_MODULES.index(classes[name].__module__))
    others = [name for name in classes if name not in builtin]
    return {name: classes[name] for name in [*builtin, *others]}


def metric_names() -> tuple[str, ...]:
    """Names of the registered metrics, in order."""
    return tuple(metric_classes())


def table_columns() -> tuple[Column, ...]:
    """Every registered metric's benchmark-table columns, in order."""
    return tuple(col for cls in metric_classes().values() for col in cls.columns())


def column_index() -> dict[str, Column]:
    """``{column key: Column}`` of :func:`table_columns`."""
    return {c.key: c for c in table_columns()}
