"""The grasp coordinate along the robot-held profile: thesis 3.2 (Eq. 3.1-3.3), Algorithm 2, Listing A.7.

The grasp coordinate x [m] runs along the profile's x axis with the origin at its centre. End
margins keep the gripper off the marker base at the negative end (c_s) and off the assembly
region at the positive end (c_a). The preferred grasp x_d sits a small delta inside the margin
next to the marker end when the robot holds the horizontal profile and next to the assembly end
when it holds the vertical one; a bounded QP then keeps x inside the graspable region. The thesis
solved it with qpOASES; here qpsolvers with the PIQP backend.
"""

from __future__ import annotations

import math

import numpy as np
import qpsolvers

from .task import ASSIGNMENTS

QP_SOLVER = "piqp"
_EPS = 1e-12  # [m] rounding allowance when the margins take up the whole profile


class GraspError(ValueError):
    """No admissible grasp: bad input, or a profile too short for its end margins."""


def _finite(name: str, value: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise GraspError(f"{name}: {value!r} is not a number") from None
    if not math.isfinite(v):
        raise GraspError(f"{name}: {value!r} is not finite")
    return v


def grasp_interval(length: float, c_s: float, c_a: float) -> tuple[float, float]:
    """The graspable interval [x_min, x_max] [m] of a profile of ``length`` [m], Eq. 3.1.

    x_min = -L/2 + c_s (Eq. 3.1a, sensor end), x_max = +L/2 - c_a (Eq. 3.1b, assembly end).
    GraspError for a non-positive length, negative margins or x_min > x_max (the margins leave
    nothing to grasp).
    """
    L = _finite("length", length)
    cs = _finite("c_s", c_s)
    ca = _finite("c_a", c_a)
    if L <= 0.0:
        raise GraspError(f"length: {L} m is not positive")
    if cs < 0.0 or ca < 0.0:
        raise GraspError(f"margins must not be negative (c_s = {cs} m, c_a = {ca} m)")
    x_min, x_max = -L / 2.0 + cs, L / 2.0 - ca
    if x_min > x_max + _EPS:
        raise GraspError(
            f"a {L * 1e3:.0f} mm profile has no graspable region with margins c_s = {cs * 1e3:.0f} mm "
            f"and c_a = {ca * 1e3:.0f} mm (x_min {x_min:.4f} m > x_max {x_max:.4f} m)"
        )
    if x_min > x_max:  # L = c_s + c_a up to rounding: a single point
        x_min = x_max = 0.5 * (x_min + x_max)
    return x_min, x_max


def preferred_grasp(assignment: str, x_min: float, x_max: float, delta: float) -> float:
    """The preferred grasp x_d [m], Eq. 3.2.

    x_d = x_min + delta when the robot holds the horizontal profile ("HumV_RobH"), x_max - delta
    when it holds the vertical one ("HumH_RobV").
    """
    d = _finite("delta", delta)
    if assignment == "HumV_RobH":
        return _finite("x_min", x_min) + d
    if assignment == "HumH_RobV":
        return _finite("x_max", x_max) - d
    raise GraspError(f"assignment: {assignment!r} is not one of {ASSIGNMENTS}")


def position_grasp_qp(
    length: float, assignment: str, c_s: float = 0.07, c_a: float = 0.08, delta: float = 0.02, eps: float = 1e-12
) -> float:
    """The grasp coordinate x_g [m] along the profile, Eq. 3.3 (Algorithm 2, POSITIONGRASPQP).

    min_x (x - x_d)^2  s.t.  x_min <= x <= x_max, written as 1/2 x^T P x + q^T x with P = 2,
    q = -2 x_d (Listing A.7's H and g), solved with PIQP. Defaults are the thesis' margins
    (Algorithm 2); ``eps`` is PIQP's absolute and relative tolerance (its default, 1e-8, leaves
    x about 1e-7 m off). GraspError when the interval is empty or the solver finds no solution.
    """
    x_min, x_max = grasp_interval(length, c_s, c_a)
    x_d = preferred_grasp(assignment, x_min, x_max, delta)
    x = qpsolvers.solve_qp(
        P=np.array([[2.0]]), q=np.array([-2.0 * x_d]), lb=np.array([x_min]), ub=np.array([x_max]),
        solver=QP_SOLVER, eps_abs=eps, eps_rel=eps,
    )
    if x is None or not np.all(np.isfinite(x)):
        raise GraspError(f"grasp QP ({QP_SOLVER}) found no solution in [{x_min:.4f}, {x_max:.4f}] m")
    # The interior-point solution may sit a solver tolerance outside the box; the bounds are exact.
    return float(np.clip(x[0], x_min, x_max))
