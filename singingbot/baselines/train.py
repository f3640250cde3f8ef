"""Train and save all (or some) baselines from a pairs file."""

import inspect
from pathlib import Path

from singingbot.baselines.base import Baseline
from singingbot.baselines.registry import baseline_class, baseline_names
from singingbot.dataset.pairs import PairedData
from singingbot.registry import UnknownPluginError


def check_methods(methods: tuple[str, ...]) -> None:
    """Refuse names that are not baselines.

    Raises
    ------
    UnknownPluginError
        ``baseline(s) svm: expected some of rt, nnr, zhu`` (every unknown name, then every baseline).
    """
    known = baseline_names()
    unknown = [m for m in methods if m not in known]
    if unknown:
        raise UnknownPluginError(f"baseline(s) {', '.join(unknown)}: expected some of {', '.join(known)}")


def train_baselines(
    data: PairedData, out_dir: str | Path, *, methods: tuple[str, ...] | None = None, seed: int = 0
) -> dict[str, dict]:
    """Fit each method (default: every baseline) on ``data`` and save it as ``out_dir/<method>.npz``; returns each
    fit report. A baseline whose constructor takes ``seed`` gets ``seed``.

    All methods are fitted before any file is written, so a fit that fails leaves ``out_dir`` as it was.
    """
    methods = baseline_names() if methods is None else tuple(methods)
    check_methods(methods)
    out = Path(out_dir)
    reports, models = {}, {}
    for name in methods:
        cls = baseline_class(name)
        model: Baseline = cls(seed=seed) if "seed" in inspect.signature(cls).parameters else cls()
        reports[name] = model.fit(data)
        models[name] = model
    for name, model in models.items():
        reports[name]["path"] = str(model.save(out / f"{name}.npz"))
    return reports
