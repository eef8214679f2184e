"""Where the robot's profile must be once assembled, and how far from it it is (the alignment error).

With the profile frames of Figure 3.3 the assembled pose follows from Eq. 5.3: the robot's profile
points its assembly end (+x_r) at the person's z_h face, x_r = -z_h, its axis crossing the person's
profile at off_x = (L_h/2 - t_r/2) t/100 along x_h (t = 100 for an L), its centre
(L_r/2 + t_h/2) from the person's axis along z_h. The extrusions' square cross-section with a groove
on every face makes the four rotations about the robot profile's own axis equally good assemblies,
so the angle error is the smallest over them.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .task import ProfileGeometry, TaskSpec


def assembled_robot_profile_pose(human_pose: pin.SE3, spec: TaskSpec, robot: ProfileGeometry,
                                 human: ProfileGeometry) -> pin.SE3:
    """The robot-held profile's pose (panda_link0) assembled to the person's at ``human_pose``."""
    R_h = human_pose.rotation
    x_h, y_h, z_h = R_h[:, 0], R_h[:, 1], R_h[:, 2]
    off_x = (human.length / 2.0 - robot.width / 2.0) * spec.effective_t_percentage() / 100.0
    p = human_pose.translation + off_x * x_h + (robot.length / 2.0 + human.height / 2.0) * z_h
    R = np.column_stack([-z_h, -y_h, -x_h])
    return pin.SE3(R, p)


def alignment_error(human_pose: pin.SE3, robot_pose: pin.SE3, spec: TaskSpec, robot: ProfileGeometry,
                    human: ProfileGeometry) -> tuple[float, float]:
    """(position error [m], rotation error [rad]) of the robot's profile against the assembled pose."""
    want = assembled_robot_profile_pose(human_pose, spec, robot, human)
    pos = float(np.linalg.norm(robot_pose.translation - want.translation))
    ang = min(
        float(np.linalg.norm(pin.log3((want.rotation @ pin.exp3(np.array([k * np.pi / 2, 0.0, 0.0]))).T @ robot_pose.rotation)))
        for k in range(4)
    )
    return pos, ang
