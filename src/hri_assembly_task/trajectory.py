"""Joint trajectories with Ruckig: offline segments and on-line retargeting (thesis 4.4.2, 5.1.4).

Every segment starts at the current *desired* state (q_d, dq_d, ddq_d) and ends at rest at its
target, under Table 4.1's velocity, acceleration and jerk limits scaled by configurable fractions.
A retarget is a new segment from that same state, so position, velocity and acceleration stay
continuous and the jerk bounded whatever the target does (the thesis replanned at 1 Hz from the
measured state; issue #4 retargets on every motion-capture frame).

The DoFs are phase-synchronised (Ruckig's Synchronization.Phase: time-synchronised, and for a
segment from rest a straight line in joint space); when the start velocity makes a straight line
impossible Ruckig falls back to plain time synchronisation. Durations are multiples of dt
(DurationDiscretization.Discrete) so that a segment ends exactly on a control sample.

Stepping samples the precomputed segment (Trajectory.at_time, well under a microsecond in C++);
only plan/retarget run Ruckig's calculation (a few microseconds).
"""

from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np
import ruckig

from .config import JointLimits
from .kinematics import KinematicsSolver

_DOFS = 7


class TrajectoryError(RuntimeError):
    """A segment cannot be planned: bad target, target outside the position limits, Ruckig failed."""


def _readonly(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


def _scale(name: str, value: float) -> float:
    v = float(value)
    if not (math.isfinite(v) and 0.0 < v <= 1.0):
        raise TrajectoryError(f"{name}: {value!r} is not in (0, 1]")
    return v


class JointTrajectory:
    """The desired joint state of the arm, advanced one control sample at a time.

    Args:
        limits: Table 4.1's limits (position, velocity, acceleration, jerk).
        dt: control period [s] (1 ms, the Panda's 1 kHz loop).
        velocity_scale, acceleration_scale, jerk_scale: fractions in (0, 1] of dq_max, ddq_max,
            dddq_max used for every segment (velocity_scale can be lowered per segment).
    """

    def __init__(
        self,
        limits: JointLimits,
        dt: float = 0.001,
        velocity_scale: float = 0.5,
        acceleration_scale: float = 0.3,
        jerk_scale: float = 0.05,
    ) -> None:
        if not (math.isfinite(dt) and dt > 0.0):
            raise TrajectoryError(f"dt: {dt!r} is not a positive period [s]")
        self.limits = limits
        self.dt = float(dt)
        self.velocity_scale = _scale("velocity_scale", velocity_scale)
        self.acceleration_scale = _scale("acceleration_scale", acceleration_scale)
        self.jerk_scale = _scale("jerk_scale", jerk_scale)
        self._otg = ruckig.Ruckig(_DOFS, self.dt)
        self._inp = ruckig.InputParameter(_DOFS)
        self._inp.synchronization = ruckig.Synchronization.Phase
        self._inp.duration_discretization = ruckig.DurationDiscretization.Discrete
        self._inp.max_acceleration = limits.ddq_max * self.acceleration_scale
        self._inp.max_jerk = limits.dddq_max * self.jerk_scale
        self._inp.target_velocity = np.zeros(_DOFS)
        self._inp.target_acceleration = np.zeros(_DOFS)
        # Two Trajectory buffers: a new segment is calculated into the spare one and swapped in
        # only once it is valid, so a failed retarget leaves the active segment untouched.
        self._buffers = [ruckig.Trajectory(_DOFS), ruckig.Trajectory(_DOFS)]
        self._active: ruckig.Trajectory | None = None
        self._k = 0
        self._duration = 0.0
        self._zero = _readonly(np.zeros(_DOFS))
        self._q_d = self._zero
        self._dq_d = self._zero
        self._ddq_d = self._zero
        self._target = self._zero
        self._initialised = False

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any], limits: JointLimits, dt: float = 0.001) -> "JointTrajectory":
        """From the ``trajectory`` section: velocity_scale, acceleration_scale, jerk_scale."""
        t = cfg["trajectory"]
        return cls(limits, dt, float(t["velocity_scale"]), float(t["acceleration_scale"]), float(t["jerk_scale"]))

    # ------------------------------------------------------------------ state

    @property
    def q_d(self) -> np.ndarray:
        """Desired joint positions [rad] (read-only)."""
        return self._q_d

    @property
    def dq_d(self) -> np.ndarray:
        """Desired joint velocities [rad/s] (read-only)."""
        return self._dq_d

    @property
    def ddq_d(self) -> np.ndarray:
        """Desired joint accelerations [rad/s^2] (read-only)."""
        return self._ddq_d

    @property
    def target(self) -> np.ndarray:
        """The active (or last) segment's target [rad] (read-only)."""
        return self._target

    @property
    def done(self) -> bool:
        """True when the target is reached and the arm is desired at rest."""
        return self._active is None

    @property
    def time_in_segment(self) -> float:
        """Time since the active segment started [s]."""
        return self._k * self.dt

    @property
    def duration(self) -> float:
        """The active (or last) segment's duration [s]."""
        return self._duration

    def _check_q(self, q: Any, name: str) -> np.ndarray:
        arr = np.array(q, dtype=float).reshape(-1)
        if arr.shape != (_DOFS,):
            raise TrajectoryError(f"{name}: expected 7 joint values, got shape {np.shape(q)}")
        if not np.all(np.isfinite(arr)):
            raise TrajectoryError(f"{name}: non-finite joint values {arr}")
        return arr

    def reset(self, q: np.ndarray, dq: np.ndarray | None = None, ddq: np.ndarray | None = None) -> None:
        """Stand still at q [rad]: desired state (q, 0, 0), no active segment.

        With dq [rad/s] (and ddq [rad/s^2]) the desired state is a moving one, to plan from a
        measured state as the thesis' Algorithm 8 does; the next plan then starts from it (holding
        still at a moving state is not possible, so plan at once).
        """
        self._q_d = _readonly(self._check_q(q, "q"))
        self._dq_d = self._zero if dq is None else _readonly(self._check_q(dq, "dq"))
        self._ddq_d = self._zero if ddq is None else _readonly(self._check_q(ddq, "ddq"))
        self._target = self._q_d
        self._active = None
        self._k = 0
        self._duration = 0.0
        self._initialised = True

    # ------------------------------------------------------------------ planning

    def plan(self, q_target: np.ndarray, velocity_scale: float | None = None, min_duration: float | None = None) -> float:
        """A new segment from the current desired state to rest at ``q_target`` [rad]; its duration [s].

        ``velocity_scale`` overrides the default fraction of dq_max for this segment (e.g. the
        result of :func:`tool_speed_scale`); ``min_duration`` [s] stretches it (the thesis gave its
        offline segments 3-7 s). TrajectoryError, with the active segment kept, if the target is
        outside the position limits, the motion would leave them, or Ruckig fails.
        """
        if not self._initialised:
            raise TrajectoryError("plan before reset: the start state is unknown")
        q_t = self._check_q(q_target, "q_target")
        lim = self.limits
        out = (q_t < lim.q_min) | (q_t > lim.q_max)
        if out.any():
            bad = ", ".join(f"J{i + 1} {q_t[i]:.4f} not in [{lim.q_min[i]:.4f}, {lim.q_max[i]:.4f}]" for i in np.flatnonzero(out))
            raise TrajectoryError(f"q_target outside the position limits (Table 4.1): {bad}")
        vs = self.velocity_scale if velocity_scale is None else _scale("velocity_scale", velocity_scale)
        inp = self._inp
        inp.current_position = self._q_d
        inp.current_velocity = self._dq_d
        inp.current_acceleration = self._ddq_d
        inp.target_position = q_t
        inp.max_velocity = lim.dq_max * vs
        if min_duration is None:
            inp.minimum_duration = None
        else:
            md = float(min_duration)
            if not (math.isfinite(md) and md >= 0.0):
                raise TrajectoryError(f"min_duration: {min_duration!r} is not a duration [s]")
            inp.minimum_duration = md
        spare = self._buffers[1] if self._active is self._buffers[0] else self._buffers[0]
        try:
            result = self._otg.calculate(inp, spare)
        except RuntimeError as e:  # ruckig.RuckigError: input rejected by Ruckig's validation
            raise TrajectoryError(f"Ruckig rejected the segment: {e}") from None
        if result != ruckig.Result.Working:
            raise TrajectoryError(f"Ruckig failed to plan the segment: {result}")
        # Ruckig (community) does not enforce position limits: braking from the current velocity
        # can overshoot a target near a limit; such a segment is refused.
        for i, ext in enumerate(spare.position_extrema):
            if ext.min < lim.q_min[i] - 1e-9 or ext.max > lim.q_max[i] + 1e-9:
                raise TrajectoryError(
                    f"the segment would leave J{i + 1}'s position limits "
                    f"([{ext.min:.4f}, {ext.max:.4f}] vs [{lim.q_min[i]:.4f}, {lim.q_max[i]:.4f}])"
                )
        self._active = spare
        self._duration = float(spare.duration)
        self._k = 0
        self._target = _readonly(q_t)
        return self._duration

    def retarget(self, q_target: np.ndarray, velocity_scale: float | None = None) -> None:
        """Replace the target on-line, continuing from the current desired state (one Ruckig calculation).

        Position, velocity and acceleration stay continuous and the jerk within its limit. Same
        errors as :meth:`plan`, again with the active segment kept.
        """
        self.plan(q_target, velocity_scale)

    def stop(self) -> float:
        """Brake to rest from the current desired state, jerk-limited, wherever that ends [s to rest].

        Ruckig's velocity interface with target velocity and acceleration zero: no target position,
        so a stop never turns back. Braking uses the full acceleration and jerk of Table 4.1 (the
        segments' scales are for smoothness, not for a stop). At rest it just holds.
        """
        if not self._initialised:
            raise TrajectoryError("stop before reset: the state is unknown")
        if not (np.any(self._dq_d) or np.any(self._ddq_d)):
            self.reset(self._q_d)
            return 0.0
        inp = ruckig.InputParameter(_DOFS)
        inp.control_interface = ruckig.ControlInterface.Velocity
        inp.synchronization = ruckig.Synchronization.No
        inp.duration_discretization = ruckig.DurationDiscretization.Discrete
        inp.current_position, inp.current_velocity, inp.current_acceleration = self._q_d, self._dq_d, self._ddq_d
        inp.target_velocity = np.zeros(_DOFS)
        inp.target_acceleration = np.zeros(_DOFS)
        inp.max_velocity = self.limits.dq_max
        inp.max_acceleration = self.limits.ddq_max
        inp.max_jerk = self.limits.dddq_max
        spare = self._buffers[1] if self._active is self._buffers[0] else self._buffers[0]
        result = self._otg.calculate(inp, spare)
        if result != ruckig.Result.Working:
            raise TrajectoryError(f"Ruckig failed to plan the stop: {result}")
        self._active = spare
        self._duration = float(spare.duration)
        self._k = 0
        self._target = _readonly(np.array(spare.at_time(self._duration)[0]))
        return self._duration

    # ------------------------------------------------------------------ execution

    def step(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Advance one dt; the new desired (q_d [rad], dq_d [rad/s], ddq_d [rad/s^2]), read-only.

        Once the segment ends the target is held at rest.
        """
        traj = self._active
        if traj is None:
            return self._q_d, self._dq_d, self._ddq_d
        self._k += 1
        t = self._k * self.dt
        if t >= self._duration - 1e-12:
            self._q_d, self._dq_d, self._ddq_d = self._target, self._zero, self._zero
            self._active = None
        else:
            p, v, a = traj.at_time(t)
            self._q_d = _readonly(np.array(p))
            self._dq_d = _readonly(np.array(v))
            self._ddq_d = _readonly(np.array(a))
        return self._q_d, self._dq_d, self._ddq_d

    def path(self, n: int = 30) -> np.ndarray:
        """n x 7 joint positions [rad] sampled along the rest of the active segment (for RViz).

        From the current desired position to the target; all rows equal when at rest.
        """
        if n < 2:
            raise TrajectoryError(f"path: n = {n} must be at least 2")
        traj = self._active
        if traj is None:
            return np.tile(self._q_d, (n, 1))
        times = np.linspace(self._k * self.dt, self._duration, n)
        return np.array([traj.at_time(float(t))[0] for t in times])


def tool_speed_scale(
    kinematics: KinematicsSolver,
    q_from: np.ndarray,
    q_to: np.ndarray,
    v_max: float,
    dq_max: np.ndarray,
    samples: int = 32,
    margin: float = 0.9,
) -> float:
    """Velocity-limit scale in (0, 1] (a fraction of dq_max) keeping panda_ee's speed <= v_max [m/s].

    For a segment from rest, phase synchronisation makes the motion the straight joint line
    q(s) = q_from + s dq with dq = q_to - q_from, so dq/dt = s'(t) dq. With joint velocity limits
    k dq_max, s' <= k min_i(dq_max_i / |dq_i|), and the tool speed |J_v(q(s)) dq| s' is at most
    k min_i(dq_max_i / |dq_i|) max_s |J_v(q(s)) dq|. The maximum over s is taken at ``samples``
    points and ``margin`` < 1 covers what lies between them; a segment that starts moving (a
    retarget) bends away from the line, for which the margin is the only allowance. ISO 10218-1's
    reduced speed next to a person is 250 mm/s.
    """
    if not (math.isfinite(v_max) and v_max > 0.0):
        raise TrajectoryError(f"v_max: {v_max!r} is not a positive speed [m/s]")
    if samples < 2 or not 0.0 < margin <= 1.0:
        raise TrajectoryError(f"samples ({samples}) must be >= 2 and margin ({margin}) in (0, 1]")
    qa = kinematics.check_q(q_from, "q_from")
    qb = kinematics.check_q(q_to, "q_to")
    dq_lim = np.asarray(dq_max, dtype=float)
    if dq_lim.shape != (_DOFS,) or not np.all(dq_lim > 0.0):
        raise TrajectoryError(f"dq_max: expected 7 positive velocities, got {dq_max!r}")
    dq = qb - qa
    moving = np.abs(dq) > 1e-12
    if not moving.any():
        return 1.0
    rate = float(np.min(dq_lim[moving] / np.abs(dq[moving])))
    peak = max(
        float(np.linalg.norm(kinematics.frame_jacobian(qa + s * dq)[:3] @ dq)) for s in np.linspace(0.0, 1.0, samples)
    )
    if peak * rate <= 0.0:
        return 1.0
    return float(min(1.0, margin * v_max / (peak * rate)))
