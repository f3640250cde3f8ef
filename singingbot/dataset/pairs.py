"""Paired (motor command, perceived blendshapes) data: the container, its npz file and feature matrices.

File layout (``np.savez``, no pickled objects):

- ``motors`` (N, 32) float64 in [0, 1]: commands held until the sim settled, in the layout's column order.
- ``weights`` (N, 52) float64 in [0, 1]: ARKit blendshapes read from the rendered face (0 where none found).
- ``head_pose`` (N, 3) float64, radians: pitch, yaw, roll read from the render (0 where none found).
- ``detected`` (N,) bool: whether the extractor found a face.
- ``confidence`` (N,) float64 in [0, 1].
- ``achieved`` (N, 32) float64 in [0, 1], optional: motor positions the sim reached (normalized).
- ``command_index`` (N,) int64, optional: each row's position in the generated command sequence (the chunks'
  ``chunk_commands`` one after the other). Rows are stored in the order the commands were held: as drawn
  (``arange(N)``), or in each chunk's nearest-neighbour chain (``--order chain``, :mod:`singingbot.dataset.order`);
  ``data.motors[argsort(command_index)]`` is the generated order. Files without it were held as drawn.
- ``seed`` () int64 and ``meta`` () str (JSON: sim size, settle seconds, chunking, timings).
- ``motor_names`` (32,) str, optional: the head's motor columns (older files have none and are read with the layout
  given to :func:`load_pairs`).
"""

import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from singingbot.errors import TrackFormatError
from singingbot.io.npz_files import not_npz_reason
from singingbot.io.outputs import atomic_output
from singingbot.motor_layout import MotorLayout, default_layout
from singingbot.vocabulary import ARKIT_NAMES

N_BLENDSHAPES = len(ARKIT_NAMES)
FEATURE_DIM = N_BLENDSHAPES + 3


@dataclass
class PairedData:
    """N (motor vector, blendshape vector) pairs; see the module docstring for shapes and units."""

    motors: np.ndarray
    weights: np.ndarray
    head_pose: np.ndarray
    detected: np.ndarray
    confidence: np.ndarray
    seed: int = 0
    meta: dict = field(default_factory=dict)
    achieved: np.ndarray | None = None
    layout: MotorLayout = field(default_factory=default_layout)
    command_index: np.ndarray | None = None

    def __post_init__(self) -> None:
        self.motors = np.asarray(self.motors, dtype=np.float64).reshape(-1, self.layout.n_motors)
        n = len(self.motors)
        self.weights = np.asarray(self.weights, dtype=np.float64).reshape(n, N_BLENDSHAPES)
        self.head_pose = np.asarray(self.head_pose, dtype=np.float64).reshape(n, 3)
        self.detected = np.asarray(self.detected, dtype=bool).reshape(n)
        self.confidence = np.asarray(self.confidence, dtype=np.float64).reshape(n)
        if self.achieved is not None:
            self.achieved = np.asarray(self.achieved, dtype=np.float64).reshape(n, self.layout.n_motors)
        if self.command_index is not None:
            self.command_index = np.asarray(self.command_index, dtype=np.int64).reshape(n)

    def __len__(self) -> int:
        return len(self.motors)

    @property
    def n_detected(self) -> int:
        return int(self.detected.sum())

    def features(self, include_head_pose: bool = True) -> np.ndarray:
        """Blendshape-space features: weights (N, 52), plus head pose in radians -> (N, 55)."""
        return features_of(self.weights, self.head_pose, include_head_pose)

    def only_detected(self) -> "PairedData":
        """The pairs where a face was found (what the baselines train on)."""
        d = self.detected
        ach = None if self.achieved is None else self.achieved[d]
        index = None if self.command_index is None else self.command_index[d]
        return PairedData(
            self.motors[d],
            self.weights[d],
            self.head_pose[d],
            d[d],
            self.confidence[d],
            self.seed,
            dict(self.meta),
            ach,
            self.layout,
            index,
        )

    @classmethod
    def concatenate(
        cls, parts: list["PairedData"], *, seed: int = 0, meta: dict | None = None, layout: MotorLayout | None = None
    ) -> "PairedData":
        """Join chunks in order; ``layout`` (default: the first part's, else the default head's) names the columns."""
        layout = layout or (parts[0].layout if parts else default_layout())
        if not parts:
            return cls(
                np.zeros((0, layout.n_motors)),
                np.zeros((0, N_BLENDSHAPES)),
                np.zeros((0, 3)),
                np.zeros(0, bool),
                np.zeros(0),
                seed,
                meta or {},
                layout=layout,
            )
        ach = None if any(p.achieved is None for p in parts) else np.concatenate([p.achieved for p in parts])
        index = None
        if all(p.command_index is not None for p in parts):
            index = np.concatenate([p.command_index for p in parts])
        return cls(
            np.concatenate([p.motors for p in parts]),
            np.concatenate([p.weights for p in parts]),
            np.concatenate([p.head_pose for p in parts]),
            np.concatenate([p.detected for p in parts]),
            np.concatenate([p.confidence for p in parts]),
            seed,
            meta or {},
            ach,
            layout,
            index,
        )


def features_of(weights: np.ndarray, head_pose: np.ndarray, include_head_pose: bool = True) -> np.ndarray:
    """Stack ARKit weights (T, 52) and head pose (T, 3, radians) into the baselines' feature matrix."""
    w = np.asarray(weights, dtype=np.float64)
    return np.hstack([w, np.asarray(head_pose, dtype=np.float64)]) if include_head_pose else w.copy()


def save_pairs(data: PairedData, path: str | Path) -> None:
    """Write ``data`` to ``path`` (npz) atomically: a partial file never replaces a good one."""
    extra = {} if data.achieved is None else {"achieved": data.achieved}
    if data.command_index is not None:
        extra["command_index"] = data.command_index
    with atomic_output(path) as tmp:
        _savez(tmp, data, extra)


def _savez(tmp: Path, data: PairedData, extra: dict[str, np.ndarray]) -> None:
    np.savez(
        tmp,
        **extra,
        motors=data.motors,
        weights=data.weights,
        head_pose=data.head_pose,
        detected=data.detected,
        confidence=data.confidence,
        seed=np.int64(data.seed),
        meta=np.array(json.dumps(data.meta)),
        motor_names=np.array(data.layout.motor_names),
    )


_KEYS = ("motors", "weights", "head_pose", "detected", "confidence")


def load_pairs(path: str | Path, *, layout: MotorLayout | None = None) -> PairedData:
    """Read a pairs npz written by :func:`save_pairs` (raises TrackFormatError naming the file and key).

    ``layout`` is the head the pairs were collected on (default: the default head); a file that names its motor
    columns must name the same ones.
    """
    path = Path(path)
    layout = layout or default_layout()
    if not path.is_file():
        raise TrackFormatError(f"{path}: paired-data file not found (make one with `singingbot dataset`)")
    reason = not_npz_reason(path)
    if reason is not None:
        raise TrackFormatError(f"{path}: not an .npz pairs file ({reason}); make one with `singingbot dataset`")
    try:
        with np.load(path, allow_pickle=False) as z:
            missing = [k for k in _KEYS if k not in z.files]
            if missing:
                raise TrackFormatError(f"{path}: missing array(s) {', '.join(missing)}; expected {', '.join(_KEYS)}")
            arrays = {k: z[k] for k in _KEYS}
            achieved = z["achieved"] if "achieved" in z.files else None
            index = z["command_index"] if "command_index" in z.files else None
            seed = int(z["seed"]) if "seed" in z.files else 0
            meta = json.loads(str(z["meta"])) if "meta" in z.files else {}
            names = [str(v) for v in z["motor_names"]] if "motor_names" in z.files else None
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        raise TrackFormatError(f"{path}: not a readable npz pairs file ({exc})") from None
    if names is not None and names != list(layout.motor_names):
        raise TrackFormatError(
            f"{path}: the pairs are for a head with motors {_motor_list(names)}, not this layout's "
            f"{_motor_list(layout.motor_names)}; load them with that head's layout"
        )
    n = len(arrays["motors"])
    shapes = {
        "motors": (n, layout.n_motors),
        "weights": (n, N_BLENDSHAPES),
        "head_pose": (n, 3),
        "detected": (n,),
        "confidence": (n,),
    }
    for k, shape in shapes.items():
        if arrays[k].shape != shape:
            raise TrackFormatError(f"{path}: array '{k}' has shape {arrays[k].shape}, expected {shape}")
    if achieved is not None and achieved.shape != (n, layout.n_motors):
        raise TrackFormatError(f"{path}: array 'achieved' has shape {achieved.shape}, expected {(n, layout.n_motors)}")
    if index is not None and (index.shape != (n,) or index.dtype.kind not in "iu"):
        raise TrackFormatError(
            f"{path}: array 'command_index' is {index.dtype} of shape {index.shape}, expected int ({n},)"
        )
    for k in ("motors", "weights", "head_pose", "confidence"):
        bad = ~np.isfinite(np.asarray(arrays[k], dtype=np.float64))
        if bad.any():
            row = int(np.argwhere(bad)[0][0])
            raise TrackFormatError(f"{path}: array '{k}' holds {int(bad.sum())} NaN/inf value(s), first in row {row}")
    return PairedData(**arrays, seed=seed, meta=meta, achieved=achieved, layout=layout, command_index=index)


def _motor_list(names: list[str] | tuple[str, ...]) -> str:
    """``'a, b, c ... (N)'``: the first three names and the count, short enough for a one-line error."""
    head = ", ".join(names[:3])
    return f"{head}{' ...' if len(names) > 3 else ''} ({len(names)})"
