"""One tuning session: the driving blendshapes, the mapping being edited, its undo history, the face's read-back.

Everything here is synchronous and runs on one thread (the app's face worker, which also owns the renderer's
OpenGL context); the web app only translates requests into these calls.
"""

import base64
import difflib
import io
import tempfile
from dataclasses import replace
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from singingbot.calibration.perception import Perception
from singingbot.errors import ConfigError, SingingBotError
from singingbot.io.outputs import atomic_output
from singingbot.mapping.bs2action import BS2Action
from singingbot.mapping.config import MappingConfig, MappingFunction, did_you_mean, load_mapping_config
from singingbot.mapping.piecewise import PiecewiseLinear
from singingbot.mapping.writer import mapping_config_text
from singingbot.tracks.blendshape_track import BlendshapeTrack
from singingbot.vocabulary import ARKIT_INDEX, ARKIT_NAMES

DESCRIPTION = "tuned with singingbot tune"
MAX_UNDO = 200


class TuneInputError(SingingBotError):
    """A tuning request names an unknown channel, function, anchor or motor, or a value out of range."""

    def __init__(self, message: str, status: int = 422):
        super().__init__(message)
        self.status = status


class Face(Protocol):
    """What the session poses and reads: the sim head read by MediaPipe (:class:`singingbot.tune.face.SimFace`)."""

    def observe(self, command: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """Move to ``command`` (32,) in [0, 1] from where the face is, settle, render, read.

        Returns the image (H, W, 3) uint8 and the 52 ARKit weights read from it (None: no face found)."""
        ...

    def perception(self, rest: np.ndarray) -> Perception:
        """The face as ``singingbot calibrate`` looks at it (each pose reached from ``rest``)."""
        ...


class Mirror(Protocol):
    """A real head that follows every command (:class:`singingbot.tune.mirror.RobotMirror`)."""

    def move_to(self, command: np.ndarray) -> None: ...

    def status(self) -> str | None: ...


def _number(value: Any, what: str, lo: float = 0.0, hi: float = 1.0) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value):
        raise TuneInputError(f"{what}: expected a number in [{lo:g}, {hi:g}], got {value!r}")
    if not lo <= value <= hi:
        raise TuneInputError(f"{what}: {value:g} is outside [{lo:g}, {hi:g}]")
    return float(value)


def png_data_url(image: np.ndarray) -> str:
    """An RGB uint8 image as a ``data:image/png;base64,...`` URL."""
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(image).save(buf, format="PNG")
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


class TuneSession:
    """The state behind ``singingbot tune``.

    Parameters
    ----------
    config : MappingConfig
        The mapping to start from (usually loaded from ``--config``).
    face : Face
        The face that shows each command and is read back.
    output : path
        Where :meth:`save` writes the mapping (the YAML ``singingbot map --config`` reads).
    mirror : Mirror, optional
        A real head that receives every command too (through the safety layer).
    budget : int
        Face readings per anchor for :meth:`calibrate`.
    """

    def __init__(
        self,
        config: MappingConfig,
        face: Face,
        *,
        output: str | Path,
        mirror: Mirror | None = None,
        budget: int = 12,
    ):
        self.config = config
        self.face = face
        self.output = Path(output)
        self.mirror = mirror
        self.budget = int(budget)
        self.saved_text = self.output.read_text(encoding="utf-8") if self.output.is_file() else ""
        self.history: list[MappingConfig] = []
        self.drive = np.zeros(len(ARKIT_NAMES))
        self.command = config.rest.copy()
        self.image = np.zeros((2, 2, 3), np.uint8)
        self.weights: np.ndarray | None = None
        self.message = ""
        self.last_calibration: list[dict] = []
        self.added_motors: dict[str, set[str]] = {}  # shown in the editor though still at rest
        self._mapped = {n for f in config.functions for n in f.inputs}
        self._clean_text = self.text()  # what the mapping as opened (or as last saved) writes
        self.refresh()

    # ------------------------------------------------------------------ the face
    def command_for(self, config: MappingConfig | None = None) -> np.ndarray:
        """The mapping's command (32,) for the current driving blendshapes (Eq. 4, clipped; no slew: a hold)."""
        track = BlendshapeTrack(self.drive[None, :].copy(), np.zeros((1, 3)), 30.0)
        return BS2Action(config or self.config).unlimited(track)[0]

    def refresh(self) -> None:
        """Pose the face (and the mirrored head) for the current drive and mapping, and read it back."""
        self.command = self.command_for()
        if self.mirror is not None:
            self.mirror.move_to(self.command)
        self.image, self.weights = self.face.observe(self.command)

    # ------------------------------------------------------------------ edits
    def set_drive(self, values: Any) -> None:
        """Set driving blendshapes: ``{ARKit name: weight in [0, 1]}``; others keep their value."""
        if not isinstance(values, dict) or not values:
            raise TuneInputError("values: expected an object {blendshape: weight in [0, 1]}")
        new = self.drive.copy()
        for name, value in values.items():
            if name not in ARKIT_INDEX:
                raise TuneInputError(f"values: unknown blendshape {name!r}{did_you_mean(str(name), ARKIT_NAMES)}")
            new[ARKIT_INDEX[name]] = _number(value, f"values.{name}")
        self.drive = new
        self.refresh()

    def reset_drive(self) -> None:
        """All driving blendshapes back to 0 (the rest face)."""
        self.drive = np.zeros(len(ARKIT_NAMES))
        self.refresh()

    def function(self, name: Any) -> MappingFunction:
        for f in self.config.functions:
            if f.name == name:
                return f
        names = [f.name for f in self.config.functions]
        raise TuneInputError(f"function: no mapping function {name!r}{did_you_mean(str(name), names)}")

    def set_anchor(
        self, function: Any, anchor: Any, *, motor: Any = None, value: Any = None, intensity: Any = None
    ) -> None:
        """Edit one anchor of one function: a motor's pose value (normalized, [0, 1]) and/or its intensity.

        A motor the function did not move yet is added to it (its other anchors keep it at rest). An intensity
        must stay strictly between its neighbours' (anchor intensities increase, in (0, 1]).
        """
        f = self.function(function)
        k_max = len(f.function.intensities) - 1
        if isinstance(anchor, bool) or not isinstance(anchor, int) or not 0 <= anchor <= k_max:
            raise TuneInputError(f"anchor: expected an anchor index 0-{k_max} of {f.name}, got {anchor!r}")
        if value is None and intensity is None:
            raise TuneInputError("expected 'value' (with 'motor') or 'intensity'")
        taus, deltas = f.function.intensities.copy(), f.function.deltas.copy()
        if value is not None:
            if motor not in self.config.robot.motor_index:
                raise TuneInputError(
                    f"motor: unknown motor {motor!r}{did_you_mean(str(motor), self.config.robot.motor_names)}"
                )
            m = self.config.robot.motor_index[motor]
            self.added_motors.setdefault(f.name, set()).add(motor)
            deltas[anchor, m] = _number(value, f"{f.name}[{anchor}].{motor}") - self.config.rest[m]
        if intensity is not None:
            beta = _number(intensity, f"{f.name}[{anchor}].intensity", 0.01, 1.0)
            lo = taus[anchor - 1] if anchor > 0 else 0.0
            hi = taus[anchor + 1] if anchor < k_max else 1.0 + 1e-12
            if not lo < beta < hi or (anchor == k_max and beta > 1.0):
                raise TuneInputError(
                    f"{f.name}[{anchor}].intensity: {beta:g} must lie strictly between the neighbouring "
                    f"anchors ({lo:g}, {min(hi, 1.0):g}{']' if anchor == k_max else ')'}"
                )
            taus[anchor] = beta
        new_f = MappingFunction(f.name, f.inputs, PiecewiseLinear(taus, deltas))
        self._replace_config(
            replace(self.config, functions=tuple(new_f if g.name == f.name else g for g in self.config.functions))
        )
        self.message = f"edited {f.name} anchor {anchor}"
        self.refresh()

    def _replace_config(self, config: MappingConfig) -> None:
        self.history.append(self.config)
        del self.history[:-MAX_UNDO]
        self.config = config

    def undo(self) -> None:
        """Go back to the mapping before the last edit or calibration."""
        if not self.history:
            raise TuneInputError("nothing to undo", status=409)
        self.config = self.history.pop()
        self.message = "undone"
        self.refresh()

    def calibrate(self, name: Any, *, budget: Any = None) -> list[dict]:
        """Run the closed-loop calibration (:func:`singingbot.calibration.calibrate`) for one function or pair stem.

        Its anchors are searched on the face from the current mapping; the result becomes the current
        mapping (undoable). Returns one ``{anchor, target, before, after}`` per anchor.
        """
        from singingbot.calibration.anchor_calibration import calibrate

        budget = self.budget if budget is None else int(_number(budget, "budget", 2, 400))
        try:
            with tempfile.TemporaryDirectory(prefix="singingbot-tune-") as work:
                calibrated, results = calibrate(
                    self.config,
                    self.face.perception(self.config.rest),
                    work,
                    budget=budget,
                    functions=[str(name)],
                    quiet=True,
                )
        except ConfigError as exc:
            raise TuneInputError(str(exc)) from None
        self._replace_config(calibrated)
        self.last_calibration = [
            {
                "anchor": r.key,
                "target": r.intensity,
                "before": r.achieved_before,
                "after": r.achieved_after,
            }
            for r in results
        ]
        self.message = f"calibrated {name} ({len(results)} anchors, budget {budget})"
        self.refresh()
        return self.last_calibration

    # ------------------------------------------------------------------ saving
    def text(self) -> str:
        """The YAML the current mapping saves as."""
        return mapping_config_text(self.config, self.output, DESCRIPTION)

    def diff(self) -> str:
        """Unified diff from the file as last saved (or as it was at start) to what :meth:`save` would write."""
        before, after = self.saved_text.splitlines(keepends=True), self.text().splitlines(keepends=True)
        return "".join(difflib.unified_diff(before, after, str(self.output), str(self.output) + " (tuned)"))

    def save(self) -> str:
        """Validate and write the mapping to :attr:`output` atomically; returns the diff that was saved.

        The temporary file is read back with :func:`~singingbot.mapping.config.load_mapping_config` (the
        reader ``singingbot map`` uses) before it replaces the output; an invalid mapping leaves it as it was.
        """
        diff, text = self.diff(), self.text()
        with atomic_output(self.output) as tmp:
            tmp.write_text(text, encoding="utf-8")
            load_mapping_config(tmp)
        self.saved_text = self._clean_text = text
        self.message = f"saved {self.output}"
        return diff

    @property
    def unsaved(self) -> bool:
        """The mapping differs from the one opened or last saved."""
        return self.text() != self._clean_text

    # ------------------------------------------------------------------ the page's view
    def state(self) -> dict:
        """What the page shows: channels (driving / read), functions and their anchors, command, image."""
        weights = self.weights
        channels = []
        for i, name in enumerate(ARKIT_NAMES):
            channels.append(
                {
                    "name": name,
                    "drive": round(float(self.drive[i]), 4),
                    "read": None if weights is None else round(float(weights[i]), 4),
                    "mapped": name in self._mapped,
                    "excluded": self.config.excluded.get(name),
                }
            )
        functions = []
        for f in self.config.functions:
            moved = np.flatnonzero(np.any(np.abs(f.function.deltas) > 1e-9, axis=0))
            added = [self.config.robot.motor_index[n] for n in self.added_motors.get(f.name, ())]
            moved = np.array(sorted(set(moved.tolist()) | set(added)), dtype=int)
            functions.append(
                {
                    "name": f.name,
                    "inputs": list(f.inputs),
                    "motors": [self.config.robot.motor_names[m] for m in moved],
                    "anchors": [
                        {
                            "intensity": round(float(b), 4),
                            "pose": {
                                self.config.robot.motor_names[m]: round(
                                    float(np.clip(self.config.rest[m] + d[m], 0, 1)), 4
                                )
                                for m in moved
                            },
                        }
                        for b, d in zip(f.function.intensities, f.function.deltas, strict=True)
                    ],
                }
            )
        return {
            "channels": channels,
            "functions": functions,
            "motors": list(self.config.robot.motor_names),
            "rest": {
                n: round(float(v), 4) for n, v in zip(self.config.robot.motor_names, self.config.rest, strict=True)
            },
            "command": {
                n: round(float(v), 4) for n, v in zip(self.config.robot.motor_names, self.command, strict=True)
            },
            "face_found": weights is not None,
            "image": png_data_url(self.image),
            "can_undo": bool(self.history),
            "unsaved": self.unsaved,
            "output": str(self.output),
            "message": self.message,
            "calibration": self.last_calibration,
            "robot": None if self.mirror is None else self.mirror.status(),
        }
