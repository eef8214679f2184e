"""The grasp QP (thesis 3.2, Eq. 3.1-3.3, Algorithm 2) against hand-computed values."""

import math

import pytest

from hri_assembly_task.grasp import GraspError, grasp_interval, position_grasp_qp, preferred_grasp


class TestInterval:
    def test_robot_profile(self):
        """Eq. 3.1 for the 330 mm robot profile: x_min = -0.165 + 0.07, x_max = 0.165 - 0.08."""
        x_min, x_max = grasp_interval(0.33, 0.07, 0.08)
        assert x_min == pytest.approx(-0.095, abs=1e-12)
        assert x_max == pytest.approx(0.085, abs=1e-12)

    def test_human_profile(self):
        """Eq. 3.1 for the 350 mm profile: [-0.105, 0.095]."""
        assert grasp_interval(0.35, 0.07, 0.08) == pytest.approx((-0.105, 0.095), abs=1e-12)

    @pytest.mark.parametrize("length", [0.14, 0.0, -0.3, math.nan, "long"])
    def test_no_region(self, length):
        """A profile shorter than c_s + c_a (0.15 m), or a non-positive / non-numeric length, is refused."""
        with pytest.raises(GraspError):
            grasp_interval(length, 0.07, 0.08)

    def test_negative_margin(self):
        """Negative margins are refused with a message naming them."""
        with pytest.raises(GraspError, match="margins"):
            grasp_interval(0.33, -0.01, 0.08)


class TestPreferred:
    def test_eq_3_2(self):
        """x_d = x_min + delta (horizontal robot profile), x_max - delta (vertical), Eq. 3.2."""
        assert preferred_grasp("HumV_RobH", -0.095, 0.085, 0.02) == pytest.approx(-0.075, abs=1e-12)
        assert preferred_grasp("HumH_RobV", -0.095, 0.085, 0.02) == pytest.approx(0.065, abs=1e-12)

    def test_unknown_assignment(self):
        """An unknown assignment is a GraspError naming it."""
        with pytest.raises(GraspError, match="assignment"):
            preferred_grasp("robot", -0.1, 0.1, 0.02)


class TestQP:
    @pytest.mark.parametrize("assignment,expected", [("HumV_RobH", -0.075), ("HumH_RobV", 0.065)])
    def test_thesis_defaults(self, assignment, expected):
        """With the thesis' margins the QP returns x_d itself (inside the interval), to 1e-9 m."""
        assert position_grasp_qp(0.33, assignment) == pytest.approx(expected, abs=1e-9)

    @pytest.mark.parametrize("assignment,expected", [("HumV_RobH", 0.0), ("HumH_RobV", -0.01)])
    def test_clipped_to_the_interval(self, assignment, expected):
        """L = 0.16 m: interval [-0.01, 0]; x_d = 0.01 or -0.02 lies outside, so the QP returns the bound."""
        assert position_grasp_qp(0.16, assignment) == pytest.approx(expected, abs=1e-9)

    def test_single_point(self):
        """L = c_s + c_a = 0.15 m: the interval is the point -0.005 m, whatever x_d."""
        assert position_grasp_qp(0.15, "HumV_RobH") == pytest.approx(-0.005, abs=1e-9)

    def test_custom_margins(self):
        """Margins from the configuration are used: L = 0.4, c_s = 0.1, c_a = 0.05, delta = 0.03 -> -0.07."""
        assert position_grasp_qp(0.4, "HumV_RobH", c_s=0.1, c_a=0.05, delta=0.03) == pytest.approx(-0.07, abs=1e-9)

    def test_infeasible(self):
        """Too short a profile raises GraspError with the dimensions in the message."""
        with pytest.raises(GraspError, match="no graspable region"):
            position_grasp_qp(0.1, "HumH_RobV")
