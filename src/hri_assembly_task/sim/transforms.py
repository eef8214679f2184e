"""Small rigid-transform helpers for the simulator: poses as (position, scalar-first quaternion).

MuJoCo keeps body orientations as unit quaternions [w, x, y, z]; these helpers stay in that
convention (as the scenario files do, thesis 3.3) and use MuJoCo's own quaternion routines.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin


@dataclass
class Pose:
    """A rigid transform: ``position`` [m] (3,) and unit quaternion ``quat`` [w, x, y, z] (4,)."""

    position: np.ndarray
    quat: np.ndarray

    @classmethod
    def identity(cls) -> "Pose":
        return cls(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0]))

    @classmethod
    def from_se3(cls, T: pin.SE3) -> "Pose":
        q = np.empty(4)
        mujoco.mju_mat2Quat(q, np.ascontiguousarray(T.rotation).reshape(9))
        return cls(np.array(T.translation, dtype=float), q)

    @classmethod
    def from_dict(cls, d: dict) -> "Pose":
        """``{position: [x, y, z], quaternion: [w, x, y, z]}``; the quaternion is normalised."""
        q = np.asarray(d["quaternion"], dtype=float)
        return cls(np.asarray(d["position"], dtype=float).copy(), q / np.linalg.norm(q))

    def to_se3(self) -> pin.SE3:
        return pin.SE3(self.rotation(), self.position.copy())

    def rotation(self) -> np.ndarray:
        """3x3 rotation matrix."""
        R = np.empty(9)
        mujoco.mju_quat2Mat(R, self.quat)
        return R.reshape(3, 3)

    def compose(self, other: "Pose") -> "Pose":
        """self * other (other expressed in self's frame)."""
        q = np.empty(4)
        mujoco.mju_mulQuat(q, self.quat, other.quat)
        return Pose(self.position + self.rotation() @ other.position, q)

    def inverse(self) -> "Pose":
        q = np.empty(4)
        mujoco.mju_negQuat(q, self.quat)
        return Pose(-(self.rotation().T @ self.position), q)

    def copy(self) -> "Pose":
        return Pose(self.position.copy(), self.quat.copy())


def quat_from_rotvec(v: np.ndarray) -> np.ndarray:
    """Unit quaternion [w, x, y, z] of the rotation vector ``v`` [rad] (axis * angle)."""
    angle = float(np.sqrt(v @ v))
    if angle < 1e-15:
        return np.array([1.0, 0.0, 0.0, 0.0])
    q = np.empty(4)
    mujoco.mju_axisAngle2Quat(q, v / angle, angle)
    return q


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Quaternion product a * b, both [w, x, y, z]."""
    q = np.empty(4)
    mujoco.mju_mulQuat(q, a, b)
    return q


def quat_angle(a: np.ndarray, b: np.ndarray) -> float:
    """Rotation angle between two orientations [rad], in [0, pi]."""
    d = abs(float(np.dot(a, b))) / (np.linalg.norm(a) * np.linalg.norm(b))
    return 2.0 * float(np.arccos(min(1.0, d)))


def quat_slerp(a: np.ndarray, b: np.ndarray, s: float) -> np.ndarray:
    """Spherical interpolation from a (s = 0) to b (s = 1), the short way round."""
    qa = pin.Quaternion(a[0], a[1], a[2], a[3])
    qb = pin.Quaternion(b[0], b[1], b[2], b[3])
    if float(np.dot(a, b)) < 0.0:
        qb = pin.Quaternion(-b[0], -b[1], -b[2], -b[3])
    q = qa.slerp(float(s), qb)
    return np.array([q.w, q.x, q.y, q.z])
