"""The assembled relative pose of the two profiles: what an L or a T is (thesis Figure 3.3, Eq. 5.3).

The pose is that of the robot-held profile's frame r in the person's profile frame h (both frames at
the geometric centre, x along the profile toward the free end, z the outward normal of a face,
docs/interfaces.md), when the parts are assembled:

- the robot's profile is perpendicular to the person's and its free end (+x_r) butts against the
  person's face z_h: x_r = -z_h, and its centre sits L_r / 2 + h_h / 2 along z_h (h_h: the person's
  profile's extent along z_h);
- along x_h it meets the person's profile at s (L_h / 2 - e_r / 2), e_r the robot's profile's extent
  along x_h, s = 1 for an L (flush with the tip, Eq. 5.3: off_x_h = x_h / 2 - z_r / 2) and
  s = t_percentage / 100 for a T (0 = the middle, 100 = the tip, docs/interfaces.md); centred along y_h;
- HumV_RobH (the person's profile upright, x_h down, z_h toward the robot): the robot's profile is
  horizontal with z_r up, as it lay on the table (z_r = -x_h, since Algorithm 7 turns the gripper's
  approach axis z_ee = -z_r to x_h); so e_r is its height;
- HumH_RobV (the person's profile horizontal, z_h up): the robot's profile stands on z_h, free end
  down (x_r = -z_h, as Algorithm 6 turns x_ee = x_r to -z_world); its turn about x_r is free up to the
  square section's symmetry (:func:`hri_assembly_task.metrics.profile_symmetries`); we take
  z_r = x_h, so e_r is again its height.

Eq. 5.3 is the end-effector position for this pose: p_align = p_h + (x_r / 2 - x_g + z_h / 2) z_h +
(x_h / 2 - z_r / 2) x_h, with the grasp at x_g along x_r = -z_h.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from ..config import load_config
from ..task import ProfileGeometry, TaskSpec


def profiles_from_config(cfg: Mapping[str, Any] | None = None) -> tuple[ProfileGeometry, ProfileGeometry]:
    """(robot-held, human-held) profile geometry from ``evaluation.profiles`` [m]."""
    prof = (load_config() if cfg is None else cfg)["evaluation"]["profiles"]
    return tuple(  # type: ignore[return-value]
        ProfileGeometry(float(prof[k]["length"]), float(prof[k]["width"]), float(prof[k]["height"]))
        for k in ("robot", "human")
    )


def assembled_relative_pose(spec: TaskSpec, robot: ProfileGeometry, human: ProfileGeometry) -> np.ndarray:
    """T_h_r, the robot-held profile in the person's profile frame when assembled (4x4, [m]).

    See the module docstring for the geometry; ``spec`` is validated first.
    """
    s = spec.validated()
    frac = s.effective_t_percentage() / 100.0
    # Columns: x_r, y_r, z_r in the person's frame.
    if s.assignment == "HumV_RobH":
        R = np.array([[0.0, 0.0, -1.0], [0.0, -1.0, 0.0], [-1.0, 0.0, 0.0]])  # x_r=-z_h, y_r=-y_h, z_r=-x_h
    else:
        R = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])  # x_r=-z_h, y_r=y_h, z_r=x_h
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = [frac * (human.length / 2.0 - robot.height / 2.0), 0.0, robot.length / 2.0 + human.height / 2.0]
    return T
