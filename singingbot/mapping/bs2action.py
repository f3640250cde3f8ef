"""BS2Action: blendshape track -> motor track (the paper's Eq. 3-4, neck map, clip, slew limit)."""

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from singingbot.mapping.config import MappingConfig, load_mapping_config
from singingbot.mapping.latency import compensate_latency as shift_for_latency
from singingbot.mapping.slew import safe_commands
from singingbot.motor_layout import MotorLayout
from singingbot.smoothing import smooth_track
from singingbot.tracks.blendshape_track import BlendshapeTrack
from singingbot.tracks.motor_track import MotorTrack
from singingbot.vocabulary import ARKIT_INDEX, HEAD_POSE_NAMES


class BS2Action:
    """The semantic piecewise mapping of one config, evaluated a whole track at once.

    ``m = m_rest + sum_j Psi_j(beta_j)`` (Eq. 4), where ``beta_j`` is a blendshape weight, or the
    mean of a pair that shares an actuator; excluded blendshapes contribute 0. The neck motors add
    ``gain * head angle``, clipped to their limits. The sum is clipped to [0, 1] and then
    rate-limited per motor (starting from the rest pose), so the output is safe to send to a head.
    """

    def __init__(self, config: MappingConfig):
        self.config = config
        # Rewrite every Psi_j as a sum over its segments, w_jk * clip(beta_j - tau_jk, 0, len_jk):
        # exact for a piecewise-linear function through (0, 0) that holds past its last anchor,
        # and it maps a whole track with one gather, one clip and one matrix product.
        self._input_cols = [np.array([ARKIT_INDEX[n] for n in f.inputs]) for f in config.functions]
        seg_function, seg_start, seg_len, slopes = [], [], [], []
        for j, f in enumerate(config.functions):
            w, _ = f.function.segments()
            seg_function += [j] * len(w)
            seg_start += list(f.function.knots[:-1])
            seg_len += list(np.diff(f.function.knots))
            slopes.append(w)
        seg_function = np.array(seg_function, dtype=int)
        # Each segment reads its function's first input; functions of pairs are then overwritten
        # with the pair's mean.
        self._seg_col = np.array([self._input_cols[j][0] for j in seg_function], dtype=int)
        self._seg_pairs = [
            (np.flatnonzero(seg_function == j), cols) for j, cols in enumerate(self._input_cols) if len(cols) > 1
        ]
        self._seg_start = np.array(seg_start)
        self._seg_len = np.array(seg_len)
        layout = config.robot
        self._slopes = np.vstack([np.zeros((0, layout.n_motors))] + slopes)
        self._neck = [
            (layout.motor_index[n.motor], HEAD_POSE_NAMES.index(n.source), n.gain_per_rad, n.limits)
            for n in config.neck
        ]

    def intensities(self, track: BlendshapeTrack) -> np.ndarray:
        """The mapping inputs ``beta_j`` (pairs averaged), one column per function, shape (T, J)."""
        columns = [track.weights[:, cols].mean(axis=1) for cols in self._input_cols]
        return np.column_stack(columns) if columns else np.zeros((track.n_frames, 0))

    def unlimited(self, track: BlendshapeTrack) -> np.ndarray:
        """Eq. 4 plus the neck map and the [0, 1] clip, before slew limiting; shape (T, n_motors)."""
        fill = track.weights[:, self._seg_col]
        for segments, cols in self._seg_pairs:
            fill[:, segments] = track.weights[:, cols].mean(axis=1, keepdims=True)
        fill -= self._seg_start
        np.clip(fill, 0.0, self._seg_len, out=fill)  # how far each segment is traversed
        motors = self.config.rest + fill @ self._slopes
        for col, src, gain, (lo, hi) in self._neck:
            motors[:, col] = np.clip(motors[:, col] + gain * track.head_pose[:, src], lo, hi)
        np.minimum(motors, 1.0, out=motors)
        return np.maximum(motors, 0.0, out=motors)

    def map(self, track: BlendshapeTrack) -> MotorTrack:
        """Map a whole track; the result is in [0, 1] and within every motor's slew limit."""
        robot = self.config.robot
        values = safe_commands(self.unlimited(track), track.fps, robot.max_slew_per_s, self.config.rest)
        meta = {"mapping": str(self.config.path), "fps": track.fps}
        return MotorTrack(values, track.fps, meta, layout=robot)


def load_mapping(path: str | Path | None = None, *, layout: MotorLayout | None = None) -> BS2Action:
    """Load a mapping config (default ``singingbot/data/configs/bs2action.yaml``) as a ready mapper.

    ``layout``: the head it maps onto (default: the one the config's ``robot`` key names; see
    :func:`~singingbot.mapping.config.load_mapping_config`).
    """
    return BS2Action(load_mapping_config(path, layout=layout))


def retarget(
    track: BlendshapeTrack,
    *,
    config: str | Path | BS2Action | None = None,
    smooth: bool = True,
    sigmas: Mapping[str, float] | None = None,
    compensate_latency: bool = True,
) -> MotorTrack:
    """Smoothing + BS2Action mapping (+ latency compensation): the one call other stages use.

    With ``compensate_latency`` (default) each motor's commands are sent earlier by the lag that
    ``singingbot latency`` measured for its group and stored as ``latency_s`` in the robot config
    (no shift where none was measured), so the face, not the command, lines up with the song.
    """
    mapper = config if isinstance(config, BS2Action) else load_mapping(config)
    motors = mapper.map(smooth_track(track, sigmas) if smooth else track)
    if compensate_latency:
        motors = shift_for_latency(motors, mapper.config.robot, rest=mapper.config.rest)
    return motors
