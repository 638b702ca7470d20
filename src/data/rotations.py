"""Rotation helpers in the project's quaternion convention: w, x, y, z (MuJoCo's order).

Thin wrappers over scipy.spatial.transform.Rotation, which uses x, y, z, w; the conversion happens here
and nowhere else. All functions take and return numpy arrays with any leading batch shape.
"""

from __future__ import annotations

import numpy as np
import torch
from scipy.spatial.transform import Rotation, Slerp

from src import quat


def _xyzw(q: np.ndarray) -> np.ndarray:
    return np.asarray(q, dtype=np.float64)[..., [1, 2, 3, 0]]


def _wxyz(q: np.ndarray) -> np.ndarray:
    return np.asarray(q)[..., [3, 0, 1, 2]]


def _rot(q: np.ndarray) -> Rotation:
    q = np.asarray(q, dtype=np.float64)
    return Rotation.from_quat(_xyzw(q.reshape(-1, 4)))


def aa_to_quat(aa: np.ndarray) -> np.ndarray:
    """Axis-angle (..., 3) in rad -> unit quaternion (..., 4) wxyz."""
    aa = np.asarray(aa, dtype=np.float64)
    q = _wxyz(Rotation.from_rotvec(aa.reshape(-1, 3)).as_quat())
    return q.reshape(*aa.shape[:-1], 4)


def quat_to_aa(q: np.ndarray) -> np.ndarray:
    """Quaternion (..., 4) wxyz -> axis-angle (..., 3) rad, angle in [0, pi]."""
    q = np.asarray(q, dtype=np.float64)
    return _rot(q).as_rotvec().reshape(*q.shape[:-1], 3)


def mat_to_quat(m: np.ndarray) -> np.ndarray:
    """Rotation matrices (..., 3, 3) -> quaternions (..., 4) wxyz with w >= 0."""
    m = np.asarray(m, dtype=np.float64)
    q = _wxyz(Rotation.from_matrix(m.reshape(-1, 3, 3)).as_quat())
    q = np.where(q[:, :1] < 0, -q, q)
    return q.reshape(*m.shape[:-2], 4)


def quat_to_mat(q: np.ndarray) -> np.ndarray:
    """Quaternions (..., 4) wxyz -> rotation matrices (..., 3, 3)."""
    q = np.asarray(q, dtype=np.float64)
    return _rot(q).as_matrix().reshape(*q.shape[:-1], 3, 3)


def aa_to_mat(aa: np.ndarray) -> np.ndarray:
    """Axis-angle (..., 3) -> rotation matrices (..., 3, 3)."""
    aa = np.asarray(aa, dtype=np.float64)
    return Rotation.from_rotvec(aa.reshape(-1, 3)).as_matrix().reshape(*aa.shape[:-1], 3, 3)


def rpy_to_mat(rpy: np.ndarray) -> np.ndarray:
    """URDF roll, pitch, yaw (rad; about the fixed x, y, z axes in turn) -> rotation matrix (3, 3)."""
    return Rotation.from_euler("xyz", np.asarray(rpy, dtype=np.float64)).as_matrix()


def mat_to_aa(m: np.ndarray) -> np.ndarray:
    """Rotation matrices (..., 3, 3) -> axis-angle (..., 3)."""
    m = np.asarray(m, dtype=np.float64)
    return Rotation.from_matrix(m.reshape(-1, 3, 3)).as_rotvec().reshape(*m.shape[:-2], 3)


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product a * b of wxyz quaternions (rotation b first, then a); the sign is kept."""
    t = lambda x: torch.as_tensor(np.asarray(x, dtype=np.float64))  # noqa: E731
    return quat.mul(*torch.broadcast_tensors(t(a), t(b))).numpy()


def quat_conj(q: np.ndarray) -> np.ndarray:
    """Conjugate (= inverse for unit quaternions), wxyz."""
    return np.asarray(q, dtype=np.float64) * np.array([1.0, -1.0, -1.0, -1.0])


def quat_rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate vectors v (..., 3) by quaternions q (..., 4); q and v broadcast over leading dims."""
    m = quat_to_mat(q)
    return np.einsum("...ij,...j->...i", m, np.asarray(v, dtype=np.float64))


def continuous(q: np.ndarray) -> np.ndarray:
    """Flip signs along axis 0 of a (T, 4) quaternion track so consecutive frames have dot >= 0.

    q and -q are the same rotation; a track without sign jumps interpolates and differentiates cleanly.
    """
    q = np.array(q, dtype=np.float64)
    if len(q) and q[0, 0] < 0:
        q[0] = -q[0]
    for t in range(1, len(q)):
        if np.dot(q[t], q[t - 1]) < 0:
            q[t] = -q[t]
    return q


def slerp(times: np.ndarray, quats: np.ndarray, new_times: np.ndarray) -> np.ndarray:
    """Spherical-linear interpolation of a (T, 4) wxyz track sampled at `times` onto `new_times`."""
    s = Slerp(np.asarray(times, dtype=np.float64), _rot(quats))
    return continuous(_wxyz(s(np.clip(new_times, times[0], times[-1])).as_quat()))


def hinge_quat(angle: np.ndarray) -> np.ndarray:
    """Rotation of the top part relative to the canonical frame: `angle` rad about -z (ARCTIC), (..., 4)."""
    half = 0.5 * np.asarray(angle, dtype=np.float64)
    zeros = np.zeros_like(half)
    return np.stack([np.cos(half), zeros, zeros, -np.sin(half)], axis=-1)
