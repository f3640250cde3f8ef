"""Train and save all (or some) baselines from a pairs file."""

from pathlib import Path

from singingbot.baselines.base import Baseline
from singingbot.baselines.registry import BASELINES
from singingbot.dataset.pairs import PairedData
from singingbot.errors import ConfigError


def train_baselines(
    data: PairedData, out_dir: str | Path, methods: tuple[str, ...] = tuple(BASELINES), seed: int = 0
) -> dict[str, dict]:
    """Fit each method on ``data`` and save it as ``out_dir/<method>.npz``; returns each fit report.

    All methods are fitted before any file is written, so a fit that fails leaves ``out_dir`` as it was.
    """
    unknown = [m for m in methods if m not in BASELINES]
    if unknown:
        raise ConfigError(f"baseline(s) {', '.join(unknown)}: expected some of {', '.join(BASELINES)}")
    out = Path(out_dir)
    reports, models = {}, {}
    for name in methods:
        cls = BASELINES[name]
        model: Baseline = cls(seed=seed) if name in ("rt", "zhu") else cls()
        reports[name] = model.fit(data)
        models[name] = model
    for name, model in models.items():
        reports[name]["path"] = str(model.save(out / f"{name}.npz"))
    return reports
