"""The linkages: which servo moves which skin carrier, along which axis, how far -- read from a table.

The table is data (``singingbot/data/models/hobbs/linkages.yaml``, its format is described in its header); this module turns
it into :class:`Chain` objects, placing each chain at its skin region's centroid, its eyeball centre or the
jaw pivot, and computing the one geometric entry (the upper-lid closing angles) from the mesh.
"""

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from singingbot.errors import ConfigError
from singingbot.motor_layout import MotorLayout
from singingbot.paths import models_dir
from singingbot.sim.face_regions import EYE_LOWER, EYE_UPPER, FaceLayout
from singingbot.yaml_io import load_yaml

CM = 0.01
JAW_PIVOT = np.array([0.0, -1.2, -2.6]) * CM
LID_OVERLAP = 0.0015
"""m the shut upper lid passes below its lower-lid partner (no gap; 1.5 mm read as more closed than 0.4 or 3)."""
SIDES = (("l", 1.0), ("r", -1.0))


def linkage_table_path() -> Path:
    return models_dir() / "hobbs" / "linkages.yaml"


@dataclass(frozen=True)
class Stage:
    """One joint of an effector chain, coupled to a servo horn.

    ``travel`` is the joint displacement (metres for slides, radians for hinges) between command 0
    and command 1 of ``motor``; the linkage ratio is travel / horn span.
    """

    motor: str
    kind: str
    axis: tuple[float, float, float]
    travel: float


@dataclass
class Chain:
    """A serial chain of coupled joints whose last body (named ``name``) owns skin vertices."""

    name: str
    parent: str
    pos: np.ndarray
    stages: list[Stage]
    geoms: list[str] = field(default_factory=list)


def _unit(v: tuple[float, float, float]) -> tuple[float, float, float]:
    a = np.asarray(v, dtype=float)
    a = a / np.linalg.norm(a)
    return (float(a[0]), float(a[1]), float(a[2]))


def _deg(x: float) -> float:
    return float(np.deg2rad(x))


def lid_closing_angles(vertices: np.ndarray, center: np.ndarray, side: str) -> list[float]:
    """Hinge angle (rad, about +x through the eyeball centre) that brings each inner upper-lid contour vertex
    (outer -> inner) down onto its lower-lid partner (same index, same x in the canonical mesh)."""
    angles = []
    for iu, il in zip(EYE_UPPER[side][1:-1], EYE_LOWER[side], strict=True):
        u, low = vertices[iu] - center, vertices[il] - center
        r = np.hypot(u[1], u[2])
        target = np.clip((low[1] - LID_OVERLAP) / r, -1.0, 1.0)
        angles.append(float(np.arctan2(u[1], u[2]) - np.arcsin(target)))
    return angles


def _mirror(axis: list[float], sx: float) -> tuple:
    """A slide axis for side ``sx`` (x flips on the right; zeros stay zeros, not -0)."""
    x = axis[0] * sx if axis[0] != 0 else axis[0]
    return (x, *axis[1:])


def _stage(entry: dict[str, Any], s: str, sx: float, lid_travel: list[float], where: str) -> Stage:
    motor = str(entry["motor"]).format(s=s)
    if "slide" in entry:
        return Stage(motor, "slide", _unit(_mirror(entry["slide"], sx)), float(entry["travel_m"]))
    if "along" in entry:
        parts = [np.array(_unit(_mirror(axis, sx))) * length for axis, length in entry["along"]]
        total = parts[0]
        for p in parts[1:]:
            total = total + p
        d = total / len(parts) if len(parts) > 1 else total
        return Stage(motor, "slide", _unit(tuple(d)), float(np.linalg.norm(d)))
    if "hinge" in entry:
        return Stage(motor, "hinge", tuple(entry["hinge"]), _deg(entry["travel_deg"]))
    if "lid" in entry:
        return Stage(motor, "hinge", (1, 0, 0), lid_travel[int(entry["lid"])])
    raise ConfigError(f"{where}: stage {entry!r} has none of slide, along, hinge, lid")


def load_linkage_table(path: str | Path | None = None) -> list[dict[str, Any]]:
    """The table's ``groups`` (see the YAML's header)."""
    path = Path(path) if path is not None else linkage_table_path()
    groups = load_yaml(path).get("groups")
    if not isinstance(groups, list) or not groups:
        raise ConfigError(f"{path}: expected a non-empty list under 'groups'")
    return groups


def effector_chains(
    layout: FaceLayout, vertices: np.ndarray, motors: MotorLayout, *, table: str | Path | None = None
) -> list[Chain]:
    """The linkages of the table ``table`` (default ``singingbot/data/models/hobbs/linkages.yaml``) as chains, in table order.

    ``motors`` gives the upper lids' rest command: the canonical mesh is the rest pose, and each lid vertex
    must close onto its partner at command 1.
    """
    owner = np.array([o or "" for o in layout.owner])

    def centroid(name: str) -> np.ndarray:
        idx = np.flatnonzero(owner == name)
        return vertices[idx].mean(axis=0) if len(idx) else np.zeros(3)

    chains: list[Chain] = []
    for group in load_linkage_table(table):
        for s, sx in SIDES if group.get("sided") else (("", 1.0),):
            c = layout.eye_center[s] if s else None
            lid_travel = []
            if s:
                rest = motors.motor(f"upper_lid_{s}").rest
                lid_travel = list(np.array(lid_closing_angles(vertices, c, s)) / (1.0 - rest))
            for entry in group["chains"]:
                name = str(entry["name"]).format(s=s)
                at = entry.get("at", "region")
                if at == "region":
                    pos = centroid(name)
                elif at == "eye" and c is not None:
                    pos = c
                elif at == "jaw_pivot":
                    pos = JAW_PIVOT
                else:
                    raise ConfigError(f"{name}: 'at: {at}' must be region, eye (sided chains only) or jaw_pivot")
                stages = [_stage(st, s, sx, lid_travel, name) for st in entry["stages"]]
                chains.append(Chain(name, entry.get("parent", "head"), pos, stages))
    return chains
