"""Calibrate a mapping config's anchors against a perceived face (sim or camera), resumably."""

import json
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from singingbot.calibration.perception import Perception
from singingbot.calibration.search import Evaluation, search_anchor
from singingbot.calibration.targets import AnchorTarget, anchor_targets
from singingbot.errors import NoFaceError
from singingbot.mapping.config import MappingConfig, MappingFunction
from singingbot.mapping.piecewise import PiecewiseLinear
from singingbot.progress import progress
from singingbot.robot import MOTOR_NAMES
from singingbot.vocabulary import ARKIT_NAMES

STATE_FILE = "calibration_state.json"


@dataclass(frozen=True)
class AnchorResult:
    """Before/after figures of one anchor (JSON-serializable)."""

    key: str
    function: str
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
    return {MOTOR_NAMES[m]: round(float(command[m]), 4) for m in motors}


def _save_image(path: Path, image: np.ndarray) -> None:
    from PIL import Image

    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(image).save(path)


def calibrate(
    config: MappingConfig,
    perception: Perception,
    work_dir: str | Path,
    budget: int = 40,
    functions: list[str] | None = None,
    quiet: bool = False,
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
        file are not searched again.
    budget : int
        Face readings per anchor.
    functions : list of str, optional
        Only these mapping functions (default: all).

    Returns
    -------
    (calibrated config, one AnchorResult per anchor)

    Raises
    ------
    NoFaceError
        If the extractor does not find a face at the rest pose.
    """
    work = Path(work_dir)
    work.mkdir(parents=True, exist_ok=True)
    state_path = work / STATE_FILE
    state: dict = json.loads(state_path.read_text()) if state_path.exists() else {}
    rest_reading = perception.observe(config.rest)
    if rest_reading is None:
        raise NoFaceError("calibration: no face found at the rest pose; check the camera/renderer framing")
    _save_image(work / "images" / "rest.png", rest_reading.image)
    state["rest_weights"] = dict(zip(ARKIT_NAMES, np.round(rest_reading.weights, 4).tolist(), strict=True))
    targets = anchor_targets(config, functions)
    results: dict[str, AnchorResult] = {}
    for target in progress(targets, total=len(targets), desc="calibrate", quiet=quiet, unit="anchor"):
        done = state.get("anchors", {}).get(target.key)
        if done is not None:
            results[target.key] = AnchorResult(**done)
            continue
        before, after = search_anchor(perception, target, rest_reading.weights, budget)
        result = _result(target, before, after)
        for tag, ev in (("before", before), ("after", after)):
            if ev.reading is not None:
                _save_image(work / "images" / f"{target.key}_{tag}.png", ev.reading.image)
        results[target.key] = result
        state.setdefault("anchors", {})[target.key] = asdict(result)
        tmp = state_path.with_suffix(".tmp")
        tmp.write_text(json.dumps(state, indent=1))
        tmp.replace(state_path)  # atomic: an interrupted run never leaves a half-written state
    ordered = [results[t.key] for t in targets]
    return apply_results(config, targets, ordered), ordered


def _result(target: AnchorTarget, before: Evaluation, after: Evaluation) -> AnchorResult:
    return AnchorResult(
        key=target.key,
        function=target.function,
        intensity=target.intensity,
        achieved_before=_nan_to_none(before.achieved),
        achieved_after=_nan_to_none(after.achieved),
        side_effect_before=_nan_to_none(before.side_effect),
        side_effect_after=_nan_to_none(after.side_effect),
        pose_before=_pose_dict(before.command, target.motors),
        pose_after=_pose_dict(after.command, target.motors),
    )


def apply_results(config: MappingConfig, targets: list[AnchorTarget], results: list[AnchorResult]) -> MappingConfig:
    """A copy of ``config`` whose anchors use the calibrated poses."""
    poses = {r.key: r.pose_after for r in results}
    functions = []
    for f in config.functions:
        deltas = f.function.deltas.copy()
        for t in targets:
            if t.function == f.name and t.key in poses:
                for motor, value in poses[t.key].items():
                    m = MOTOR_NAMES.index(motor)
                    deltas[t.anchor, m] = value - config.rest[m]
        functions.append(MappingFunction(f.name, f.inputs, PiecewiseLinear(f.function.intensities, deltas)))
    return replace(config, functions=tuple(functions))


def summarize(results: list[AnchorResult], channels: tuple[str, ...] | None = None) -> dict[str, float | None]:
    """Mean absolute error of achieved vs target intensity, before and after, over the given functions."""
    chosen = [r for r in results if channels is None or r.function in channels]

    def mae(values: list[float | None]) -> float | None:
        vals = [v for v in values if v is not None]
        return float(np.mean(vals)) if vals else None

    return {
        "anchors": len(chosen),
        "mae_before": mae([r.error_before for r in chosen]),
        "mae_after": mae([r.error_after for r in chosen]),
        "no_face_after": sum(r.achieved_after is None for r in chosen),
    }


def write_report(results: list[AnchorResult], path: str | Path) -> None:
    """A Markdown table of every anchor (target, achieved before/after, side effect before/after)."""
    lines = [
        "| anchor | target | before | after | abs error before | abs error after | side effect before | side effect after |",
        "|---|---|---|---|---|---|---|---|",
    ]

    def fmt(x: float | None) -> str:
        return "no face" if x is None else f"{x:.3f}"

    for r in results:
        lines.append(
            f"| {r.key} | {r.intensity:.2f} | {fmt(r.achieved_before)} | {fmt(r.achieved_after)} | "
            f"{fmt(r.error_before)} | {fmt(r.error_after)} | {fmt(r.side_effect_before)} | {fmt(r.side_effect_after)} |"
        )
    s = summarize(results)
    lines.append("")
    lines.append(f"{s['anchors']} anchors: mean abs error {fmt(s['mae_before'])} before, {fmt(s['mae_after'])} after.")
    Path(path).write_text("\n".join(lines) + "\n")
