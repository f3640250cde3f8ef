"""Write a MappingConfig back as a readable, hand-editable YAML mapping config (inline, normalized)."""

import os
from pathlib import Path

import numpy as np
import yaml

from singingbot.io.outputs import write_text
from singingbot.mapping.config import MappingConfig

_DECIMALS = 4


def _pose(values: np.ndarray, motors: np.ndarray, names: tuple[str, ...]) -> dict[str, float]:
    return {names[m]: round(float(values[m]), _DECIMALS) for m in motors}


def config_to_dict(config: MappingConfig, out_dir: Path, description: str) -> dict:
    """The YAML document for ``config``; the robot config is referenced relative to ``out_dir``."""
    doc: dict = {"description": description}
    doc["robot"] = os.path.relpath(config.robot.path.resolve(), out_dir.resolve())
    doc["units"] = "normalized"
    differs = np.flatnonzero(np.abs(config.rest - config.robot.rest) > 1e-9)
    names = config.robot.motor_names
    doc["rest"] = _pose(config.rest, differs, names)
    single, merged = {}, {}
    for f in config.functions:
        moved = np.flatnonzero(np.any(np.abs(f.function.deltas) > 1e-9, axis=0))
        anchors = [
            {"intensity": round(float(b), _DECIMALS), "pose": _pose(np.clip(config.rest + d, 0, 1), moved, names)}
            for b, d in zip(f.function.intensities, f.function.deltas, strict=True)
        ]
        if len(f.inputs) == 1:
            single[f.name] = anchors
        else:
            merged[f.name] = {"inputs": list(f.inputs), "anchors": anchors}
    doc["blendshapes"] = single
    doc["merged"] = merged
    doc["excluded"] = dict(config.excluded)
    doc["neck"] = {
        n.motor: {
            "source": n.source,
            "scale": round(float(n.gain_per_rad * config.robot.motor(n.motor).span_deg / np.degrees(1.0)), 6),
            "limits": [float(n.limits[0]), float(n.limits[1])],
        }
        for n in config.neck
    }
    return doc


class _FlowPoses(yaml.SafeDumper):
    """Block style overall, but each anchor ``{intensity, pose}`` on one line, like the shipped config."""


def _represent_dict(dumper: yaml.SafeDumper, data: dict) -> yaml.Node:
    flow = "intensity" in data or all(isinstance(v, (int, float)) for v in data.values()) and bool(data)
    return dumper.represent_mapping("tag:yaml.org,2002:map", data, flow_style=flow)


_FlowPoses.add_representer(dict, _represent_dict)


def mapping_config_text(config: MappingConfig, path: str | Path, description: str) -> str:
    """The YAML text :func:`write_mapping_config` writes for ``config`` at ``path`` (robot named relative to it)."""
    doc = config_to_dict(config, Path(path).parent, description)
    text = yaml.dump(doc, Dumper=_FlowPoses, sort_keys=False, width=200, allow_unicode=True)
    return f"# BS2Action mapping written by singingbot ({description}); edit freely.\n" + text


def write_mapping_config(config: MappingConfig, path: str | Path, description: str) -> Path:
    """Write ``config`` to ``path``; :func:`~singingbot.mapping.load_mapping_config` reads it back."""
    return write_text(path, mapping_config_text(config, path, description))
