"""Conversions between the core's types and ROS messages (no node logic here).

Quaternions: the core keeps them scalar-first [w, x, y, z] (thesis 3.3, MuJoCo); geometry_msgs
has x, y, z, w fields. Times: the core counts integer nanoseconds of sim time.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..sim.transforms import Pose


def stamp_ns(stamp: Any) -> int:
    """A rospy/genpy Time as integer nanoseconds."""
    return int(stamp.secs) * 1_000_000_000 + int(stamp.nsecs)


def set_stamp(stamp: Any, t_ns: int) -> None:
    """Write integer nanoseconds into an existing rospy/genpy Time (no allocation)."""
    stamp.secs, stamp.nsecs = divmod(int(t_ns), 1_000_000_000)


def pose_to_msg(position: np.ndarray, quat_wxyz: np.ndarray, msg: Any) -> None:
    """Fill a geometry_msgs/Pose in place from a position [m] and a [w, x, y, z] quaternion."""
    p, o = msg.position, msg.orientation
    p.x, p.y, p.z = float(position[0]), float(position[1]), float(position[2])
    o.w, o.x, o.y, o.z = float(quat_wxyz[0]), float(quat_wxyz[1]), float(quat_wxyz[2]), float(quat_wxyz[3])


def msg_to_pose(msg: Any) -> Pose:
    """A geometry_msgs/Pose as a Pose (quaternion normalised); ValueError when not finite or zero."""
    p, o = msg.position, msg.orientation
    pos = np.array([p.x, p.y, p.z], dtype=float)
    q = np.array([o.w, o.x, o.y, o.z], dtype=float)
    n = float(np.linalg.norm(q))
    if not (np.all(np.isfinite(pos)) and np.isfinite(n)) or n < 0.5:
        raise ValueError(f"pose is not finite or its quaternion is not unit: position {pos}, quaternion {q}")
    return Pose(pos, q / n)


def transform_to_msg(pose: Pose, msg: Any) -> None:
    """Fill a geometry_msgs/Transform in place."""
    t, r = msg.translation, msg.rotation
    t.x, t.y, t.z = (float(v) for v in pose.position)
    r.w, r.x, r.y, r.z = (float(v) for v in pose.quat)
