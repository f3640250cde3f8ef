"""The metrics ``singingbot eval`` computes: every file of :mod:`singingbot.metrics.plugins`, then entry points.

A metric is one module providing ``PLUGIN = <a Metric subclass>`` whose ``name`` is the plug-in's name (the file's
name, or its ``NAME`` string). A package outside this repository adds one with an entry point in the group
``singingbot.metrics`` (``mine = "my_pkg.my_metric:PLUGIN"``). ``eval``'s JSON, report and flags, and the benchmark
tables (:mod:`singingbot.benchmarking.aggregate`, ``benchmarks/table1.py``) read this registry; none of them names a
metric.
"""

from __future__ import annotations

from collections.abc import Iterable

from singingbot.metrics.metric import Column, Metric, MetricOption
from singingbot.registry import PluginLoadError, Registry

BUILTIN_ORDER: tuple[str, ...] = ("lse", "envelope_sync", "edr", "fidelity")
"""The built-in metrics in report and table order; other metrics follow, sorted by name."""

METRICS: Registry[type[Metric]] = Registry("metric", "singingbot.metrics.plugins", order=BUILTIN_ORDER)

OLD_METRIC_NAMES: dict[str, str] = {"sync": "envelope_sync"}
"""Earlier names of metrics, still accepted where a name is typed (``--metrics``, ``evaluate(metrics=...)``)."""

OLD_COLUMN_KEYS: dict[str, str] = {
    "sync_r0": "envelope_sync_r0",
    "sync_best": "envelope_sync_best",
    "sync_offset": "envelope_sync_offset",
}
"""Earlier benchmark-table column keys, still accepted by :func:`column_key` (saved tables, ``markdown_table``)."""


def metric_name(name: str) -> str:
    """The registered name of ``name`` (an earlier name maps to today's).

    Raises
    ------
    UnknownPluginError
        No metric has that name: ``unknown metric 'x'; expected one of lse, envelope_sync, edr, fidelity``.
    """
    name = OLD_METRIC_NAMES.get(name, name)
    return METRICS.entry(name).name


def metric_names() -> tuple[str, ...]:
    """Names of the registered metrics, in order."""
    return METRICS.names()


def metric_class(name: str) -> type[Metric]:
    """The class of metric ``name`` (an earlier name is accepted), imported on first use.

    Raises
    ------
    UnknownPluginError
        An unknown name.
    PluginLoadError
        The plug-in cannot be imported, or its ``PLUGIN`` is not a Metric subclass named as the plug-in.
    """
    name = metric_name(name)
    cls = METRICS.load(name)
    if not (isinstance(cls, type) and issubclass(cls, Metric)):
        raise PluginLoadError(f"metric {name!r}: PLUGIN of {METRICS.entry(name).module} is not a Metric subclass")
    if getattr(cls, "name", None) != name:
        raise PluginLoadError(
            f"metric {name!r}: {cls.__name__}.name is {getattr(cls, 'name', None)!r}; expected {name!r}"
        )
    return cls


def metric_classes() -> dict[str, type[Metric]]:
    """``{name: class}`` of every registered metric, in :func:`metric_names` order."""
    return {name: metric_class(name) for name in metric_names()}


def metric_options(classes: Iterable[type[Metric]] | None = None) -> tuple[MetricOption, ...]:
    """Every option the metrics declare, in metric order; an option two metrics share is listed once."""
    seen: dict[str, MetricOption] = {}
    for cls in metric_classes().values() if classes is None else classes:
        for option in cls.options:
            seen.setdefault(option.name, option)
    return tuple(seen.values())


def table_columns() -> tuple[Column, ...]:
    """Every registered metric's benchmark-table columns, in order."""
    return tuple(col for cls in metric_classes().values() for col in cls.columns())


def column_index() -> dict[str, Column]:
    """``{column key: Column}`` of :func:`table_columns`."""
    return {c.key: c for c in table_columns()}


def column_key(key: str) -> str:
    """Today's key of a benchmark-table column (an earlier key such as ``sync_r0`` maps to today's)."""
    return OLD_COLUMN_KEYS.get(key, key)
