"""The assembled pose of Eq. 5.3 and the alignment error."""

import numpy as np
import pinocchio as pin

from hri_assembly_task.alignment import alignment_error, assembled_robot_profile_pose
from hri_assembly_task.task import ProfileGeometry, TaskSpec

ROBOT, HUMAN = ProfileGeometry(0.33), ProfileGeometry(0.35)
# The default scenario's human pose: upright, x_h down, z_h toward the robot (-x).
H = pin.SE3(np.array([[0.0, 0.0, -1.0], [0.0, -1.0, 0.0], [-1.0, 0.0, 0.0]]), np.array([0.6, 0.05, 0.3]))


def test_l_shape_geometry():
    """L: the robot's profile ends at the person's face, flush with the bottom end (hand-computed)."""
    T = assembled_robot_profile_pose(H, TaskSpec(task="L"), ROBOT, HUMAN)
    # centre: p_h + 0.165 x_h + 0.175 z_h = (0.6 - 0.175, 0.05, 0.3 - 0.165)
    np.testing.assert_allclose(T.translation, [0.425, 0.05, 0.135], atol=1e-12)
    np.testing.assert_allclose(T.rotation[:, 0], [1.0, 0.0, 0.0], atol=1e-12)  # x_r = -z_h
    tip = T.translation + 0.165 * T.rotation[:, 0]
    np.testing.assert_allclose(tip, [0.59, 0.05, 0.135], atol=1e-12)  # on the face at x = 0.6 - 0.01
    assert abs(np.linalg.det(T.rotation) - 1.0) < 1e-12


def test_t_middle():
    """T at 0 %: the robot's profile meets the middle of the person's."""
    T = assembled_robot_profile_pose(H, TaskSpec(task="T", t_percentage=0), ROBOT, HUMAN)
    np.testing.assert_allclose(T.translation, [0.425, 0.05, 0.3], atol=1e-12)


def test_error_is_zero_at_the_target_and_symmetric():
    """Zero at the assembled pose and at its quarter turns about x_r; a 2 mm, 1 deg offset is measured."""
    spec = TaskSpec()
    want = assembled_robot_profile_pose(H, spec, ROBOT, HUMAN)
    for k in range(4):
        turned = pin.SE3(want.rotation @ pin.exp3(np.array([k * np.pi / 2, 0, 0])), want.translation)
        pos, ang = alignment_error(H, turned, spec, ROBOT, HUMAN)
        assert pos < 1e-12 and ang < 1e-7
    moved = pin.SE3(want.rotation @ pin.exp3(np.array([0, 0, np.radians(1.0)])), want.translation + [0, 0.002, 0])
    pos, ang = alignment_error(H, moved, spec, ROBOT, HUMAN)
    assert abs(pos - 0.002) < 1e-12 and abs(np.degrees(ang) - 1.0) < 1e-9
