"""Speed and separation monitoring, ISO/TS 15066 5.5.4 (issue #7, item 6).

The protective separation distance for a robot point moving toward the person at v_r [m/s]:

    S_p(v_r) = v_h (T_r + T_s) + v_r T_r + S_s + C + Z_d + Z_r

with v_h = 1.6 m/s the person's speed, T_r the reaction time (sensing to stop command), T_s and S_s
the robot's stopping time and distance, C the intrusion distance, Z_d and Z_r the position
uncertainties of the person and the robot (reference.md). The stopping model is a latency t_0
followed by a constant deceleration a_s: T_s = t_0 + v_r / a_s, S_s = v_r t_0 + v_r^2 / (2 a_s),
so S_p is a quadratic in v_r and the largest speed allowed at a separation d is its positive root.

The person is their tracked hand, a sphere; the robot is its links, gripper and held profile
(safety.scene). For every robot part the separation d_i is the coal distance to the sphere and
v_i the speed toward the hand of the part's nearest point, from the robot's *nominal* joint
velocity (the one it has at speed scale 1). The speed scale is the smallest over the parts of
allowed(d_i) / v_i (at most 1). Below S_p(0), the distance needed even at rest, the robot stops;
it starts again only once every part is ``hysteresis`` further away, so that it does not chatter,
and the scale then rises at most at ``scale_rise_rate`` (it falls at once).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any, Mapping

import numpy as np
import pinocchio as pin

from ..kinematics import KinematicsSolver
from ..task import ProfileGeometry
from .scene import HAND_GROUPS, SafetyError, SafetyScene, check_vector


@dataclass(frozen=True)
class SSMParams:
    """The ``safety.ssm`` section (units in the YAML and in :func:`SSMParams.protective_distance`)."""

    human_speed: float
    reaction_time: float
    stop_latency: float
    stop_deceleration: float
    intrusion_distance: float
    human_uncertainty: float
    robot_uncertainty: float
    hand_radius: float
    hysteresis: float
    scale_rise_rate: float
    stop_when_hand_unknown: bool

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any]) -> "SSMParams":
        s = dict(cfg["safety"]["ssm"])
        names = {f.name for f in fields(cls)}
        if set(s) != names:
            raise SafetyError(f"safety.ssm: unknown keys {sorted(set(s) - names)}, missing {sorted(names - set(s))}")
        values: dict[str, Any] = {}
        for k, v in s.items():
            if k == "stop_when_hand_unknown":
                values[k] = bool(v)
                continue
            x = float(v)
            if not (math.isfinite(x) and x >= 0.0):
                raise SafetyError(f"safety.ssm.{k}: {v!r} must be a finite number >= 0")
            values[k] = x
        if values["stop_deceleration"] <= 0.0:
            raise SafetyError("safety.ssm.stop_deceleration must be positive")
        return cls(**values)

    def stopping_time(self, v_r: float) -> float:
        """T_s = t_0 + v_r / a_s [s]."""
        return self.stop_latency + v_r / self.stop_deceleration

    def stopping_distance(self, v_r: float) -> float:
        """S_s = v_r t_0 + v_r^2 / (2 a_s) [m]."""
        return v_r * self.stop_latency + v_r * v_r / (2.0 * self.stop_deceleration)

    def protective_distance(self, v_r: float) -> float:
        """S_p = v_h (T_r + T_s) + v_r T_r + S_s + C + Z_d + Z_r [m] for a robot speed v_r [m/s] toward the person."""
        return (self.human_speed * (self.reaction_time + self.stopping_time(v_r)) + v_r * self.reaction_time
                + self.stopping_distance(v_r) + self.intrusion_distance + self.human_uncertainty + self.robot_uncertainty)

    def allowed_speeds(self, d: np.ndarray) -> np.ndarray:
        """:meth:`allowed_speed` of every separation in d [m] [m/s]."""
        c0 = self.protective_distance(0.0) - np.asarray(d, dtype=float)
        a = 1.0 / (2.0 * self.stop_deceleration)
        b = self.human_speed / self.stop_deceleration + self.reaction_time + self.stop_latency
        return np.where(c0 > 0.0, 0.0, (-b + np.sqrt(np.maximum(b * b - 4.0 * a * c0, 0.0))) / (2.0 * a))

    def allowed_speed(self, d: float) -> float:
        """The largest v_r >= 0 [m/s] with S_p(v_r) <= d [m]; 0 when even S_p(0) > d.

        S_p(v) = v^2 / (2 a_s) + v (v_h / a_s + T_r + t_0) + S_p(0): the positive root of S_p(v) = d.
        """
        c0 = self.protective_distance(0.0) - d
        if c0 > 0.0:
            return 0.0
        a = 1.0 / (2.0 * self.stop_deceleration)
        b = self.human_speed / self.stop_deceleration + self.reaction_time + self.stop_latency
        return (-b + math.sqrt(b * b - 4.0 * a * c0)) / (2.0 * a)


@dataclass(frozen=True)
class SSMStatus:
    """One update's result.

    distance: the smallest separation between the robot and the hand sphere [m] (inf: no hand);
    protective_distance: S_p at the limiting part's speed [m]; robot_speed: that part's nominal
    speed toward the hand [m/s]; allowed_speed: the speed S_p allows it at its separation [m/s];
    scale: the speed scale in [0, 1] to apply; stopped: below S_p(0) (with hysteresis);
    closest: the robot part nearest the hand ("panda_link7", "held_profile", "" if no hand);
    reason: for the operator.
    """

    distance: float
    protective_distance: float
    robot_speed: float
    allowed_speed: float
    scale: float
    stopped: bool
    closest: str
    reason: str


class SpeedSeparationMonitor:
    """Speed and separation monitoring against the tracked hand (see the module docstring).

    Args:
        kinematics: the robot's KinematicsSolver.
        config: the package configuration (``safety.scene``, ``safety.ssm``).
        robot_profile, human_profile: the profiles' dimensions [m].
    """

    def __init__(
        self,
        kinematics: KinematicsSolver,
        config: Mapping[str, Any],
        robot_profile: ProfileGeometry,
        human_profile: ProfileGeometry,
    ) -> None:
        self.params = SSMParams.from_config(config)
        self.kinematics = kinematics
        self.scene = SafetyScene(kinematics, config, robot_profile, human_profile, hand_radius=self.params.hand_radius)
        self.scene.set_groups(HAND_GROUPS)
        model = self.scene.model
        # support[j, v] = 1 when velocity v belongs to a joint body j hangs from (model.supports).
        self._support = np.zeros((model.njoints, model.nv))
        for j in range(model.njoints):
            for k in model.supports[j]:
                if k > 0:
                    self._support[j, model.idx_vs[k]] = 1.0
        self.reset()

    def reset(self) -> None:
        """Forget the state: not stopped, and the next update's scale is what the separation allows."""
        self._stopped = False
        self._scale = 1.0
        self._t: float | None = None

    @property
    def stopped(self) -> bool:
        return self._stopped

    def update(
        self,
        hand_position: np.ndarray | None,
        q: np.ndarray,
        dq_nominal: np.ndarray,
        t: float,
        held_profile: pin.SE3 | None = None,
        finger_opening: float | None = None,
    ) -> SSMStatus:
        """The speed scale for the robot at joints q [rad] moving at dq_nominal [rad/s] (its speed at
        scale 1), the hand's centre at hand_position [m, panda_link0] (None: not tracked), at time t [s].

        held_profile: the held profile's pose in panda_ee (ee_T_profile), None if nothing is held.
        """
        P = self.params
        qv = self.kinematics.check_q(q, "q")
        dqv = self.kinematics.check_q(dq_nominal, "dq_nominal")
        if not math.isfinite(t):
            raise SafetyError(f"t: {t!r} is not a time [s]")
        dt = 0.0 if self._t is None else max(t - self._t, 0.0)
        self._t = t
        sp0 = P.protective_distance(0.0)
        if hand_position is None:
            if P.stop_when_hand_unknown:
                self._stopped, self._scale = True, 0.0
                return SSMStatus(math.inf, sp0, 0.0, 0.0, 0.0, True, "", "the person's hand is not tracked: stopped")
            return self._rise(dt, 1.0, math.inf, sp0, 0.0, math.inf, "", "the person's hand is not tracked: not monitored")
        hand = check_vector(hand_position, 3, "hand_position")
        self.scene.set_scene(held_profile=held_profile, finger_opening=finger_opening, hand_position=hand)
        d, p_robot, p_hand, joints, pairs = self.scene.distance_arrays(qv)
        i_min = int(np.argmin(d))
        d_min, closest = float(d[i_min]), self.scene.contact(pairs[i_min], d[i_min]).robot_part
        resume = sp0 + (P.hysteresis if self._stopped else 0.0)
        if d_min < resume:
            self._stopped, self._scale = True, 0.0
            return SSMStatus(d_min, sp0, 0.0, 0.0, 0.0, True, closest,
                             f"{closest} is {1000.0 * d_min:.0f} mm from the person's hand, "
                             f"under the {1000.0 * resume:.0f} mm needed: stopped")
        self._stopped = False
        allowed = P.allowed_speeds(d)
        # The speed toward the hand of each part's nearest point p: v = v_0 + w x p, (v_0, w) the
        # twist of the part's body in the world frame, J_world dq over the joints supporting it.
        model, data = self.scene.model, self.scene.data
        dq_full = np.zeros(model.nv)
        dq_full[self.scene.arm_v] = dqv
        J = pin.computeJointJacobians(model, data, self.scene.full_q(qv))
        V = ((J * dq_full) @ self._support.T).T[joints]
        w, p = V[:, 3:], p_robot
        v_point = V[:, :3] + np.column_stack((w[:, 1] * p[:, 2] - w[:, 2] * p[:, 1],
                                              w[:, 2] * p[:, 0] - w[:, 0] * p[:, 2],
                                              w[:, 0] * p[:, 1] - w[:, 1] * p[:, 0]))
        toward = p_hand - p_robot
        n = np.linalg.norm(toward, axis=1)
        touching = n < 1e-9
        toward[touching] = hand - p_robot[touching]
        n[touching] = np.linalg.norm(toward[touching], axis=1)
        v_dir = np.maximum(0.0, np.einsum("ij,ij->i", v_point, toward) / np.maximum(n, 1e-9))
        scales = np.where(v_dir <= allowed, 1.0, allowed / np.maximum(v_dir, 1e-12))
        k = int(np.lexsort((d, scales))[0])  # the smallest scale, the nearest part among equals
        scale, part = float(scales[k]), self.scene.contact(pairs[k], d[k]).robot_part
        reason = ("clear of the person's hand" if scale >= 1.0 else
                  f"{part} is {1000.0 * d[k]:.0f} mm from the person's hand: slowed to {100.0 * scale:.0f} %")
        return self._rise(dt, scale, d_min, P.protective_distance(float(v_dir[k])), float(v_dir[k]), float(allowed[k]),
                          closest, reason)

    def _rise(self, dt: float, target: float, d: float, sp: float, v: float, allowed: float, closest: str,
              reason: str) -> SSMStatus:
        """Falls at once, rises at most scale_rise_rate [1/s]."""
        self._scale = min(target, self._scale + self.params.scale_rise_rate * dt)
        return SSMStatus(d, sp, v, allowed, self._scale, False, closest, reason)
