"""Calibrate a mapping config's anchors against a perceived face (sim or camera), resumably."""

import hashlib
import json
import sys
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from singingbot.calibration.perception import Perception
from singingbot.calibration.search import Evaluation, search_anchor
from singingbot.calibration.targets import AnchorTarget, anchor_targets
from singingbot.errors import ConfigError, NoFaceError
from singingbot.io.outputs import atomic_output, write_text
from singingbot.mapping.config import MappingConfig, MappingFunction
from singingbot.mapping.piecewise import PiecewiseLinear
from singingbot.motor_layout import default_layout
from singingbot.progress import progress
from singingbot.vocabulary import ARKIT_NAMES

STATE_FILE = "calibration_state.json"
REST_READINGS = 3
SETTING_OPTIONS = {"budget": "--budget", "size": "--size", "settle": "--settle", "mapping": "--config"}
"""Command-line option of each stored setting (for the message when a rerun differs)."""


@dataclass(frozen=True)
class AnchorResult:
    """Before/after figures of one anchor (JSON-serializable)."""

    key: str
    functions: tuple[str, ...]
    anchor: int
    intensity: float
    achieved_before: float | None
    achieved_after: float | None
    side_effect_before: float | None
    side_effect_after: float | None
    pose_before: dict[str, float]
    pose_after: dict[str, float]

    @property
    def error_before(self) -> float | None:
        return None if self.achieved_before is None else abs(self.achieved_before - self.intensity)

    @property
    def error_after(self) -> float | None:
        return None if self.achieved_after is None else abs(self.achieved_after - self.intensity)


def _nan_to_none(x: float) -> float | None:
    return None if x != x else round(float(x), 4)


def _pose_dict(command: np.ndarray, motors: np.ndarray) -> dict[str, float]:
    return {default_layout().motor_names[m]: round(float(command[m]), 4) for m in motors}


def _save_image(path: Path, image: np.ndarray) -> None:
    from PIL import Image

    with atomic_output(path) as tmp:
        Image.fromarray(image).save(tmp, format="PNG")


def calibrate(
    config: MappingConfig,
    perception: Perception,
    work_dir: str | Path,
    *,
    budget: int = 40,
    functions: list[str] | None = None,
    quiet: bool = False,
    move_unreachable: bool = True,
    settings: dict[str, float | int | str] | None = None,
) -> tuple[MappingConfig, list[AnchorResult]]:
    """Search every anchor's pose so that the perceived face reads as its blendshape at its intensity.

    Parameters
    ----------
    config : MappingConfig
        The starting mapping (its anchors are the search starts; other motors stay as they are).
    perception : Perception
        The face to look at (e.g. :class:`~singingbot.calibration.perception.SimPerception`).
    work_dir : path
        Where the resumable state, the report images and JSON go. Anchors already in its state
        file are not searched again (one stderr line says how many are resumed), provided the state was
        made with the same budget, mapping and ``settings``.
    budget : int
        Face readings per anchor.
    functions : list of str, optional
        Only these mapping functions or Left/Right pair stems, e.g. ``mouthSmile`` (default: all).
    move_unreachable : bool
        Move anchors the face cannot reach to the intensity it does reach (see :func:`reanchor`).
    settings : dict, optional
        Further settings the readings depend on (the CLI passes ``size`` and ``settle``), stored in the
        state with the budget and :func:`mapping_digest` and compared on resume.

    Returns
    -------
    (calibrated config, one AnchorResult per anchor)

    Raises
    ------
    NoFaceError
        If the extractor does not find a face at the rest pose.
    ConfigError
        If ``work_dir`` holds anchors made with other settings, or an unreadable state file.
    """
    work = Path(work_dir)
    work.mkdir(parents=True, exist_ok=True)
    state_path = work / STATE_FILE
    state = _load_state(state_path)
    targets = anchor_targets(config, functions=functions)
    current = {"budget": int(budget), "mapping": mapping_digest(config), **(settings or {})}
    resumed = [t.key for t in targets if t.key in state.get("anchors", {})]
    _check_settings(work, state, current)
    state["settings"] = {**state.get("settings", {}), **current}
    if resumed and not quiet:
        print(f"calibrate: resuming {len(resumed)} of {len(targets)} anchors from {work}", file=sys.stderr)
    rest_reading = None
    for _ in range(REST_READINGS):  # let a tracking extractor converge on the neutral face
        rest_reading = perception.observe(config.rest)
    if rest_reading is None:
        raise NoFaceError("calibration: no face found at the rest pose; check the camera/renderer framing")
    _save_image(work / "images" / "rest.png", rest_reading.image)
    state["rest_weights"] = dict(zip(ARKIT_NAMES, np.round(rest_reading.weights, 4).tolist(), strict=True))
    results: dict[str, AnchorResult] = {}
    for target in progress(targets, total=len(targets), desc="calibrate", quiet=quiet, unit="anchor"):
        done = state.get("anchors", {}).get(target.key)
        if done is not None:
            results[target.key] = AnchorResult(**dict(done, functions=tuple(done["functions"])))
            continue
        before, after = search_anchor(perception, target, rest_reading.weights, budget)
        result = _result(target, before, after)
        for tag, ev in (("before", before), ("after", after)):
            if ev.reading is not None:
                _save_image(work / "images" / f"{target.key}_{tag}.png", ev.reading.image)
        results[target.key] = result
        state.setdefault("anchors", {})[target.key] = asdict(result)
        write_text(state_path, json.dumps(state, indent=1))  # atomic: never a half-written state
    ordered = [results[t.key] for t in targets]
    calibrated = apply_results(config, targets, ordered)
    return (reanchor(calibrated, targets, ordered) if move_unreachable else calibrated), ordered


def mapping_digest(config: MappingConfig) -> str:
    """12 hex digits identifying a mapping's rest pose and anchors (changes when any pose or intensity does)."""
    h = hashlib.sha256(np.round(config.rest, 6).tobytes())
    for f in config.functions:
        h.update(f"{f.name}:{','.join(f.inputs)}".encode())
        h.update(np.round(f.function.intensities, 6).tobytes() + np.round(f.function.deltas, 6).tobytes())
    return h.hexdigest()[:12]


def _load_state(path: Path) -> dict:
    if not path.exists():
        return {}
    try:
        state = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise ConfigError(f"{path}: not a readable calibration state ({exc}); delete it to start over") from None
    if not isinstance(state, dict):
        raise ConfigError(f"{path}: not a calibration state (expected a JSON object); delete it to start over")
    return state


def _setting(key: str, value: object) -> str:
    option = SETTING_OPTIONS.get(key, key)
    return f"{option} (mapping {value})" if key == "mapping" else f"{option} {value}"


def _check_settings(work: Path, state: dict, current: dict) -> None:
    """Refuse to resume anchors searched with other settings (one line naming them and the way out)."""
    stored = state.get("settings", {})
    n = len(state.get("anchors", {}))
    differ = [k for k in current if k in stored and stored[k] != current[k]]
    if n and differ:
        raise ConfigError(
            f"{work}: its {n} calibrated anchor(s) were made with {', '.join(_setting(k, stored[k]) for k in differ)}; "
            f"this run has {', '.join(_setting(k, current[k]) for k in differ)}; rerun with those settings to "
            f"resume, or delete {work} (or pass another --work-dir) to start over"
        )


def _result(target: AnchorTarget, before: Evaluation, after: Evaluation) -> AnchorResult:
    return AnchorResult(
        key=target.key,
        functions=target.functions,
        anchor=target.anchor,
        intensity=target.intensity,
        achieved_before=_nan_to_none(before.achieved),
        achieved_after=_nan_to_none(after.achieved),
        side_effect_before=_nan_to_none(before.side_effect),
        side_effect_after=_nan_to_none(after.side_effect),
        pose_before=_pose_dict(before.command, target.motors),
        pose_after=_pose_dict(after.command, target.motors),
    )


def apply_results(config: MappingConfig, targets: list[AnchorTarget], results: list[AnchorResult]) -> MappingConfig:
    """A copy of ``config`` whose anchors use the calibrated poses.

    A motor that two functions of a pair both move gets half of its offset in each.
    """
    deltas = {f.name: f.function.deltas.copy() for f in config.functions}
    by_key = {r.key: r for r in results}
    for t in targets:
        r = by_key.get(t.key)
        if r is None:
            continue
        for m, owners in zip(t.motors, t.owners, strict=True):
            offset = r.pose_after[default_layout().motor_names[m]] - config.rest[m]
            for name in owners:
                deltas[name][t.anchor, m] = offset / len(owners)
    functions = tuple(
        MappingFunction(f.name, f.inputs, PiecewiseLinear(f.function.intensities, deltas[f.name]))
        for f in config.functions
    )
    return replace(config, functions=functions)


REACH_TOLERANCE = 0.05
REANCHOR_MIN_FRACTION = 0.5


def reanchor(config: MappingConfig, targets: list[AnchorTarget], results: list[AnchorResult]) -> MappingConfig:
    """Move unreachable anchors to the intensity their best pose really reads as.

    When the best pose of an anchor at intensity ``tau`` reads only ``a < tau - 0.05`` (the face
    cannot show more), the anchor moves to intensity ``max(a, previous anchor + 0.01)`` with that
    pose, so the robot reaches its strongest expression when the driving face reads ``a`` and holds
    it above, instead of reaching only ``a * a / tau`` there. Anchors that read at or above their
    target keep their intensity, and so do anchors whose best reading is below half their target
    (``a < 0.5 tau``): the face cannot really show that blendshape, and moving the anchor that low
    would turn a faint input into the full pose. A pair's two functions move together.
    """
    by_key = {r.key: r for r in results}
    new_tau = {f.name: f.function.intensities.copy() for f in config.functions}
    for t in sorted(targets, key=lambda t: t.anchor):
        r = by_key.get(t.key)
        if r is None or r.achieved_after is None or r.achieved_after >= t.intensity - REACH_TOLERANCE:
            continue
        if r.achieved_after < REANCHOR_MIN_FRACTION * t.intensity:
            continue
        for name in t.functions:
            tau = new_tau[name]
            floor = tau[t.anchor - 1] + 0.01 if t.anchor > 0 else 0.01
            tau[t.anchor] = min(max(r.achieved_after, floor), tau[t.anchor])
            for k in range(t.anchor + 1, len(tau)):  # keep later anchors strictly above
                tau[k] = max(tau[k], tau[k - 1] + 0.01)
    functions = []
    for f in config.functions:
        tau = np.minimum(new_tau[f.name], 1.0)
        if np.any(np.diff(tau) <= 0):  # squeezed against 1.0: keep the original anchors
            tau = f.function.intensities
        functions.append(MappingFunction(f.name, f.inputs, PiecewiseLinear(tau, f.function.deltas)))
    return replace(config, functions=tuple(functions))


def summarize_anchor_errors(
    results: list[AnchorResult], channels: tuple[str, ...] | None = None
) -> dict[str, float | None]:
    """Mean absolute error of achieved vs target intensity, before and after, over the given functions."""
    chosen = [r for r in results if channels is None or set(r.functions) & set(channels)]

    def mae(values: list[float | None]) -> float | None:
        vals = [v for v in values if v is not None]
        return float(np.mean(vals)) if vals else None

    return {
        "anchors": len(chosen),
        "mae_before": mae([r.error_before for r in chosen]),
        "mae_after": mae([r.error_after for r in chosen]),
        "no_face_after": sum(r.achieved_after is None for r in chosen),
    }


def write_report(results: list[AnchorResult], path: str | Path, calibrated: MappingConfig | None = None) -> None:
    """A Markdown table of every anchor: target, achieved before/after, largest side effect
    before/after and, given the calibrated config, the intensity the anchor sits at now."""
    lines = [
        "| anchor | target | before | after | abs error before | abs error after | side effect before "
        "| side effect after | anchor now at |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    now = {f.name: f.function.intensities for f in calibrated.functions} if calibrated is not None else {}

    def fmt(x: float | None) -> str:
        return "no face" if x is None else f"{x:.3f}"

    for r in results:
        lines.append(
            f"| {r.key} | {r.intensity:.2f} | {fmt(r.achieved_before)} | {fmt(r.achieved_after)} | "
            f"{fmt(r.error_before)} | {fmt(r.error_after)} | {fmt(r.side_effect_before)} | {fmt(r.side_effect_after)} "
            f"| {fmt(float(now[r.functions[0]][r.anchor])) if now else '-'} |"
        )
    s = summarize_anchor_errors(results)
    lines.append("")
    lines.append(f"{s['anchors']} anchors: mean abs error {fmt(s['mae_before'])} before, {fmt(s['mae_after'])} after.")
    write_text(path, "\n".join(lines) + "\n")
