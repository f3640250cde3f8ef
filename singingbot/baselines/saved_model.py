"""A saved baseline model back from its ``.npz``: the class is the registry's baseline of the file's ``kind``."""

import json
import zipfile
from pathlib import Path

import numpy as np

from singingbot.baselines.base import FORMAT_VERSION, Baseline
from singingbot.baselines.registry import baseline_class, baseline_names
from singingbot.errors import ConfigError, MissingResourceError
from singingbot.io.npz_files import not_npz_reason
from singingbot.motor_layout import MotorLayout, default_layout
from singingbot.registry import UnknownPluginError


def load_baseline(path: str | Path, *, layout: MotorLayout | None = None) -> Baseline:
    """Load any saved baseline (the class is chosen by the file's ``kind``); no retraining.

    ``layout`` is the head the model drives (default: the default head); a file that names its motors (every file
    :meth:`Baseline.save` writes) must name the same ones.
    """
    path = Path(path)
    layout = layout or default_layout()
    if not path.is_file():
        raise MissingResourceError(f"{path}: baseline model not found (train one with `singingbot baselines train`)")
    reason = not_npz_reason(path)
    if reason is not None:
        raise ConfigError(f"{path}: not an .npz baseline model ({reason}); train one with `singingbot baselines train`")
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        raise ConfigError(f"{path}: not a readable baseline npz ({exc})") from None
    if "meta" not in arrays:
        raise ConfigError(f"{path}: key 'meta' missing; expected a file written by Baseline.save")
    try:
        meta = json.loads(str(arrays.pop("meta")))
    except ValueError:
        meta = None
    if not isinstance(meta, dict):
        raise ConfigError(f"{path}: key 'meta' is not a JSON object; expected a file written by Baseline.save")
    kind = meta.get("kind")
    try:
        cls = baseline_class(kind) if isinstance(kind, str) else None
    except UnknownPluginError:
        cls = None
    if cls is None:
        raise ConfigError(f"{path}: key 'kind' is {kind!r}; expected one of {', '.join(baseline_names())}")
    if meta.get("format") != FORMAT_VERSION:
        raise ConfigError(f"{path}: key 'format' is {meta.get('format')!r}; expected {FORMAT_VERSION}")
    names = meta.get("motor_names")
    if names is not None and list(names) != list(layout.motor_names):
        raise ConfigError(
            f"{path}: the model drives a head with {len(names)} motors ({', '.join(map(str, names[:3]))} ...), "
            f"not this layout's {layout.n_motors} ({', '.join(layout.motor_names[:3])} ...); load it with that head's layout"
        )
    try:
        model = cls._restore(meta.get("params", {}), arrays)
    except (KeyError, TypeError, ValueError) as exc:
        raise ConfigError(f"{path}: not a usable {kind} model ({exc.__class__.__name__}: {exc})") from None
    model.report = meta.get("report", {})
    model.layout = layout
    return model
