"""Head pose: Euler angles from MediaPipe's facial transformation matrix, and poses relative to a clip.

MediaPipe's matrix maps the canonical face into a right-handed camera space (x to the image right,
y up, z toward the viewer). Its rotation is decomposed as ``R = Ry(yaw) @ Rx(pitch) @ Rz(roll)``,
which gives the signs of :data:`singingbot.vocabulary.HEAD_POSE_NAMES`: + pitch = nod down (chin toward
the chest), + yaw = turn toward the subject's left (image right for a face looking at the camera),
+ roll = the face turns counter-clockwise in the image (head tilts toward the subject's right shoulder).
"""

import numpy as np


def head_pose_from_matrix(matrix: np.ndarray) -> np.ndarray:
    """Pitch, yaw, roll (radians) of a 4x4 (or 3x3) facial transformation matrix.

    The rotation block is first replaced by the nearest rotation (SVD), then decomposed as
    ``R = Ry(yaw) @ Rx(pitch) @ Rz(roll)``.

    Returns
    -------
    np.ndarray, shape (3,), radians; pitch in [-pi/2, pi/2], yaw and roll in (-pi, pi].
    """
    m = np.asarray(matrix, dtype=np.float64)[:3, :3]
    u, _, vt = np.linalg.svd(m)
    if np.linalg.det(u @ vt) < 0:
        u[:, -1] *= -1
    r = u @ vt
    pitch = np.arcsin(np.clip(-r[1, 2], -1.0, 1.0))
    yaw = np.arctan2(r[0, 2], r[2, 2])
    roll = np.arctan2(r[1, 0], r[1, 1])
    return np.array([pitch, yaw, roll])


def rotation_from_pose(pose: np.ndarray) -> np.ndarray:
    """Inverse of :func:`head_pose_from_matrix`: (pitch, yaw, roll) radians -> 3x3 rotation."""
    p, y, r = (float(v) for v in pose)
    rx = np.array([[1, 0, 0], [0, np.cos(p), -np.sin(p)], [0, np.sin(p), np.cos(p)]])
    ry = np.array([[np.cos(y), 0, np.sin(y)], [0, 1, 0], [-np.sin(y), 0, np.cos(y)]])
    rz = np.array([[np.cos(r), -np.sin(r), 0], [np.sin(r), np.cos(r), 0], [0, 0, 1]])
    return ry @ rx @ rz


def relative_to_median(poses: np.ndarray, valid: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Express head poses relative to the clip's median pose.

    The reference is the per-angle median of the valid frames' (pitch, yaw, roll); each angle is
    then the difference from it, wrapped to (-pi, pi]. Per-angle differences are what a neck with
    one motor per axis can follow; for the small angles of a singer facing the camera they match the
    relative rotation to within a few percent.

    Parameters
    ----------
    poses : np.ndarray, shape (T, 3), radians
    valid : np.ndarray of bool, shape (T,), optional
        Frames that count for the median (default: all finite rows).

    Returns
    -------
    relative : np.ndarray, shape (T, 3), radians (rows that were NaN stay NaN)
    reference : np.ndarray, shape (3,), radians (zeros when no frame is valid)
    """
    poses = np.asarray(poses, dtype=np.float64)
    if valid is None:
        valid = np.isfinite(poses).all(axis=1)
    if not valid.any():
        return poses.copy(), np.zeros(3)
    reference = np.median(poses[valid], axis=0)
    relative = np.angle(np.exp(1j * (poses - reference)))
    return relative, reference
