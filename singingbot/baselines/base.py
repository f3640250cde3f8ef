"""Common frame for the paper's baselines: BlendshapeTrack -> MotorTrack through the same post-processing as ours.

Every baseline predicts raw motor vectors from per-frame blendshape features; :meth:`Baseline.map` then applies
exactly what BS2Action applies: the Gaussian smoothing of the input track (``singingbot.smoothing.smooth_track``),
the [0, 1] clip and the per-motor slew limit (``singingbot.mapping.slew.safe_commands`` with the robot's
``max_slew_per_s``, starting from rest). Models save to a single ``.npz`` (arrays + a JSON ``meta`` string; read
back by :func:`singingbot.baselines.saved_model.load_baseline`).
"""

import json
from abc import ABC, abstractmethod
from pathlib import Path
from typing import ClassVar

import numpy as np

from singingbot.dataset.pairs import PairedData, features_of
from singingbot.errors import ConfigError
from singingbot.io.outputs import atomic_output
from singingbot.mapping.slew import safe_commands
from singingbot.motor_layout import MotorLayout, default_layout
from singingbot.smoothing import smooth_track
from singingbot.tracks import BlendshapeTrack, MotorTrack

FORMAT_VERSION = 1


class Baseline(ABC):
    """A learned BlendshapeTrack -> MotorTrack map.

    A baseline is one file of :mod:`singingbot.baselines.plugins` providing ``PLUGIN = <its class>``.

    Parameters
    ----------
    include_head_pose : bool
        Use head pose (radians) next to the 52 ARKit weights as features (55 dims); otherwise 52.
    layout : MotorLayout, optional
        The head whose motors it predicts (column order, rest, slew limit). ``fit`` takes it from the paired data;
        default: the default head.

    Class attributes
    ----------------
    kind : str
        The plug-in's name, saved in model files (``"rt"``).
    label : str
        Its row in the paper's Table I (``"RT"``).
    """

    kind: ClassVar[str] = ""
    label: ClassVar[str] = ""

    def __init__(self, *, include_head_pose: bool = True, layout: MotorLayout | None = None):
        self.include_head_pose = include_head_pose
        self.layout = layout or default_layout()
        self.report: dict = {}

    # -- to implement -------------------------------------------------------------------------------------------
    @abstractmethod
    def fit(self, data: PairedData) -> dict:
        """Train on the detected pairs of ``data``; returns a report (also kept in ``self.report``)."""

    @abstractmethod
    def predict_values(self, features: np.ndarray, fps: float) -> np.ndarray:
        """Raw motor vectors (T, n_motors) for features (T, F), before clip and slew limit."""

    @abstractmethod
    def _arrays(self) -> dict[str, np.ndarray]:
        """Learned state as named arrays (saved in the npz)."""

    @abstractmethod
    def _params(self) -> dict:
        """Constructor parameters (saved as JSON)."""

    @classmethod
    @abstractmethod
    def _restore(cls, params: dict, arrays: dict[str, np.ndarray]) -> "Baseline":
        """Rebuild a fitted model from :meth:`_params` and :meth:`_arrays`."""

    # -- shared -------------------------------------------------------------------------------------------------
    def _training_set(self, data: PairedData) -> tuple[np.ndarray, np.ndarray]:
        d = data.only_detected()
        self.layout = data.layout
        if len(d) == 0:
            raise ConfigError("paired data: no sample with a detected face; cannot train a baseline")
        return d.features(self.include_head_pose), d.motors

    def map(self, track: BlendshapeTrack, *, smooth: bool = True, sigmas: dict | None = None) -> MotorTrack:
        """Predict a motor track: smoothing (as ours), prediction, clip to [0, 1], slew limit from rest."""
        src = smooth_track(track, sigmas) if smooth else track
        feats = features_of(src.weights, src.head_pose, self.include_head_pose)
        raw = np.asarray(self.predict_values(feats, src.fps), dtype=np.float64)
        layout = self.layout
        if raw.shape != (src.n_frames, layout.n_motors):
            raise ConfigError(
                f"{self.kind}: the model predicts motor arrays of shape {raw.shape[1:]}, expected ({layout.n_motors},) "
                "(a model file for another robot?)"
            )
        values = safe_commands(raw, src.fps, layout.max_slew_per_s, layout.rest)
        meta = {"baseline": self.kind, "smooth": smooth, "fps": src.fps}
        return MotorTrack(values, src.fps, meta, layout=layout)

    __call__ = map

    def save(self, path: str | Path) -> Path:
        """Write the fitted model to ``path`` (``.npz``); returns the path written."""
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_suffix(".npz")
        meta = {
            "kind": self.kind,
            "format": FORMAT_VERSION,
            "params": self._params(),
            "report": self.report,
            "motor_names": list(self.layout.motor_names),
        }
        with atomic_output(path) as tmp:
            np.savez(tmp, meta=np.array(json.dumps(meta)), **self._arrays())
        return path
