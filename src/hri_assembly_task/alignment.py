"""The assembled relative pose of the two profiles (what an L or a T is), and the alignment error.

The pose is that of the robot-held profile's frame r in the person's profile frame h (both at the
geometric centre, x along the profile toward the free end, z the outward normal of a face; thesis
Figure 3.3, docs/interfaces.md), once the parts are assembled:

- the robot's profile is perpendicular to the person's and its free end (+x_r) butts against the
  person's face z_h: x_r = -z_h, its centre L_r/2 + t_h/2 along z_h (t_h the person's profile's
  extent along z_h);
- along x_h it meets the person's profile at s (L_h/2 - t_r/2), t_r the robot's profile's extent
  along x_h: s = 1 for an L (flush with the tip; Eq. 5.3's off_x_h = x_h/2 - z_r/2) and
  s = t_percentage / 100 for a T (0 = the middle, 100 = the tip); centred along y_h;
- its turn about its own axis: y_r = -y_h, z_r = -x_h. In HumV_RobH that is the robot's profile
  horizontal with z_r up as it lay on the table (Algorithm 7 turns the gripper's approach axis
  z_ee = -z_r to x_h). The extrusions' square section with a groove on every face makes the four
  quarter turns about x_r equally good assemblies, so the angle error is the smallest over them
  (which also covers both approaches of HumH_RobV).

Eq. 5.3 is the end-effector position for this pose: p_align = p_h + (L_r/2 - x_g + t_h/2) z_h +
(L_h/2 - t_r/2) x_h, with the grasp at x_g along x_r = -z_h.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .metrics import alignment_error as _relative_error
from .metrics import profile_symmetries
from .task import ProfileGeometry, TaskSpec


def assembled_relative_pose(spec: TaskSpec, robot: ProfileGeometry, human: ProfileGeometry) -> pin.SE3:
    """h_T_r: the robot-held profile in the person's profile frame when assembled [m]."""
    s = spec.validated().effective_t_percentage() / 100.0
    R = np.array([[0.0, 0.0, -1.0], [0.0, -1.0, 0.0], [-1.0, 0.0, 0.0]])  # columns x_r, y_r, z_r in h
    p = np.array([s * (human.length / 2.0 - robot.width / 2.0), 0.0, robot.length / 2.0 + human.height / 2.0])
    return pin.SE3(R, p)


def assembled_robot_profile_pose(human_pose: pin.SE3, spec: TaskSpec, robot: ProfileGeometry,
                                 human: ProfileGeometry) -> pin.SE3:
    """Where the robot-held profile is (panda_link0) when assembled to the person's at ``human_pose``."""
    return human_pose * assembled_relative_pose(spec, robot, human)


def alignment_error(human_pose: pin.SE3, robot_pose: pin.SE3, spec: TaskSpec, robot: ProfileGeometry,
                    human: ProfileGeometry) -> tuple[float, float]:
    """(position error [mm], rotation error [deg]) of the robot's profile against the assembled pose,
    the angle the smallest over the section's four quarter turns."""
    return _relative_error(robot_pose, human_pose, assembled_relative_pose(spec, robot, human), profile_symmetries(4))
