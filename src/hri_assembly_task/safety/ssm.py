"""Speed and separation monitoring, ISO/TS 15066 5.5.4 (issue #7, item 6).

The protective separation distance for a robot point moving toward the person at v_r [m/s]:

    S_p = v_h (T_r + T_s) + v_r T_r + S_s + C + Z_d + Z_r

with v_h = 1.6 m/s the person's speed, T_r the reaction time (sensing to stop command), T_s and S_s
the robot's stopping time and distance, C the intrusion distance, Z_d and Z_r the position
uncertainties of the person and the robot (docs/reference.md).

The stopping model is the robot's own stop (JointTrajectory.stop: every joint brakes at Table
4.1's acceleration): a latency t_0, then the braking time t_b = max_i |dq_i| / (k ddq_max_i) of
the slowest joint to stop, k = ``stop_acceleration_scale``; T_s = t_0 + t_b and, for a point
slowing down from v_r, S_s = v_r (t_0 + t_b / 2). A tool-speed model (S_s from v_r alone) is not
enough: an elbow can move fast while the fingertip barely moves, and braking takes the joints' time
(test_safety_ssm.py checks the model against real stops).

Slowing the robot down by a scale s scales every joint velocity, so v_r = s v and t_b = s t_b^nom,
and S_p(s) = S_p(0) + s (v_h t_b^nom + v (T_r + t_0)) + s^2 v t_b^nom / 2 is a quadratic in s: the
largest scale allowed at a separation d is its positive root of S_p(s) = d.

The person is their tracked hand, a sphere; the robot is its links, gripper and held profile
(safety.collision_scene). For every robot part the separation d_i is the coal distance to the sphere and
v_i the speed toward the hand of the part's nearest point, from the robot's *nominal* joint
velocity (the one it has at scale 1). The scale is the smallest over the parts (at most 1). Below
S_p(0), the distance needed even at rest, the robot stops; it starts again only once every part
is ``hysteresis`` further away, so that it does not chatter, and the scale then rises at most at
``scale_rise_rate`` (it falls at once). One exception: a motion that brings no part within that
distance nearer the hand than the nearest part is now (over the reaction and stopping time, at
``retreat_scale``; a part's speed toward the hand up to ``retreat_speed_tolerance`` counts as
none: the numerics of a path the planner keeps within 0.2 mm of its start's distance) may go on at
``retreat_scale``: standing still there helps no one (a start posture beside the person's hand,
a stop that left the arm close), and moving away only widens the separation the standard asks
for. The planner keeps the same rule (motion_planning: a path may start near the hand, never get
nearer). ``retreat_scale`` 0 keeps the strict stop.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..config import Config, JointLimits
from ..kinematics import KinematicsSolver
from ..task import ProfileGeometry
from .collision_scene import HAND_GROUPS, SafetyError, SafetyScene, check_vector


@dataclass(frozen=True)
class SSMParams:
    """The ``safety.ssm`` section (units in the YAML and in :meth:`SSMParams.protective_distance`)."""

    human_speed: float
    reaction_time: float
    stop_latency: float
    stop_acceleration_scale: float
    intrusion_distance: float
    human_uncertainty: float
    robot_uncertainty: float
    hand_radius: float
    hysteresis: float
    scale_rise_rate: float
    stop_when_hand_unknown: bool
    retreat_scale: float
    retreat_speed_tolerance: float

    @classmethod
    def from_config(cls, cfg: Config) -> "SSMParams":
        """From ``safety.ssm`` (ranges checked by its schema)."""
        return cls(**dict(cfg.safety.ssm))

    def stopping_time(self, t_b: float) -> float:
        """T_s = t_0 + t_b [s] for a braking time t_b [s]."""
        return self.stop_latency + t_b

    def stopping_distance(self, v_r: float, t_b: float) -> float:
        """S_s = v_r (t_0 + t_b / 2) [m] for a point at v_r [m/s] and a braking time t_b [s]."""
        return v_r * (self.stop_latency + 0.5 * t_b)

    def protective_distance(self, v_r: float, t_b: float) -> float:
        """S_p = v_h (T_r + T_s) + v_r T_r + S_s + C + Z_d + Z_r [m] for a robot point moving at
        v_r [m/s] toward the person, the robot braking in t_b [s]."""
        return (self.human_speed * (self.reaction_time + self.stopping_time(t_b)) + v_r * self.reaction_time
                + self.stopping_distance(v_r, t_b) + self.intrusion_distance + self.human_uncertainty
                + self.robot_uncertainty)

    def scales(self, d: np.ndarray, v_r: np.ndarray, t_b: float) -> np.ndarray:
        """The largest scales s in [0, 1] with S_p(s v_r, s t_b) <= d, per separation d [m] and
        nominal speed v_r [m/s], t_b [s] the nominal braking time; 0 where d < S_p(0).

        S_p(s) = a s^2 + b s + S_p(0), a = v_r t_b / 2, b = v_h t_b + v_r (T_r + t_0); s = (-b +
        sqrt(b^2 + 4 a (d - S_p(0)))) / (2 a), or (d - S_p(0)) / b when a = 0.
        """
        d, v = np.asarray(d, dtype=float), np.asarray(v_r, dtype=float)
        room = d - self.protective_distance(0.0, 0.0)
        a = 0.5 * v * t_b
        b = self.human_speed * t_b + v * (self.reaction_time + self.stop_latency)
        with np.errstate(divide="ignore", invalid="ignore"):
            quadratic = 2.0 * room / (b + np.sqrt(b * b + 4.0 * a * np.maximum(room, 0.0)))  # the root, stably
        s = np.where(b > 0.0, quadratic, np.inf)
        return np.where(room < 0.0, 0.0, np.minimum(s, 1.0))


@dataclass(frozen=True)
class SSMStatus:
    """One update's result.

    distance: the smallest separation between the robot and the hand sphere [m] (inf: no hand);
    protective_distance: S_p the limiting part needs at the nominal speed [m]; robot_speed: that
    part's nominal speed toward the hand [m/s]; braking_time: the nominal t_b [s]; scale: the
    speed scale in [0, 1] to apply; stopped: below S_p(0) (with hysteresis); closest: the robot
    part nearest the hand ("panda_link7", "held_profile", "" if no hand); reason: for the operator.
    """

    distance: float
    protective_distance: float
    robot_speed: float
    braking_time: float
    scale: float
    stopped: bool
    closest: str
    reason: str


class SpeedSeparationMonitor:
    """Speed and separation monitoring against the tracked hand (see the module docstring).

    Args:
        kinematics: the robot's KinematicsSolver.
        config: the package configuration (``robot.limits``, ``safety.scene``, ``safety.ssm``).
        robot_profile, human_profile: the profiles' dimensions [m].
    """

    def __init__(
        self,
        kinematics: KinematicsSolver,
        config: Config,
        robot_profile: ProfileGeometry,
        human_profile: ProfileGeometry,
    ) -> None:
        self.params = SSMParams.from_config(config)
        self.kinematics = kinematics
        self._brake = JointLimits.from_config(config).ddq_max * self.params.stop_acceleration_scale
        self.scene = SafetyScene(kinematics, config, robot_profile, human_profile, hand_radius=self.params.hand_radius)
        self.scene.set_groups(HAND_GROUPS)
        model = self.scene.model
        # support[j, v] = 1 when velocity v belongs to a joint body j hangs from (model.supports).
        support = np.zeros((model.njoints, model.nv))
        for j in range(model.njoints):
            for k in model.supports[j]:
                if k > 0:
                    support[j, model.idx_vs[k]] = 1.0
        self._support_arm = support[:, self.scene.arm_v]      # the arm's velocities only: the fingers' are 0
        self._sp0 = self.params.protective_distance(0.0, 0.0)
        self.reset()

    def reset(self) -> None:
        """Forget the state: not stopped, and the next update's scale is what the separation allows."""
        self._stopped = False
        self._scale = 1.0
        self._t: float | None = None

    @property
    def stopped(self) -> bool:
        return self._stopped

    def separation(self, hand_position: np.ndarray, q: np.ndarray, held_profile: pin.SE3 | None = None) -> float:
        """The smallest separation between the robot at q [rad] and the hand sphere at hand_position [m]."""
        self.scene.set_scene(held_profile=held_profile, hand_position=check_vector(hand_position, 3, "hand_position"))
        return float(np.min(self.scene.signed_distances(self.kinematics.check_q(q, "q"))[0]))

    def braking_time(self, dq: np.ndarray) -> float:
        """t_b = max_i |dq_i| / (k ddq_max_i) [s] for joint velocities dq [rad/s]."""
        return float(np.max(np.abs(dq) / self._brake))

    def update(
        self,
        hand_position: np.ndarray | None,
        q: np.ndarray,
        dq_nominal: np.ndarray,
        t: float,
        held_profile: pin.SE3 | None = None,
        finger_opening: float | None = None,
    ) -> SSMStatus:
        """The speed scale for the robot at joints q [rad] moving at dq_nominal [rad/s] (its velocity
        at scale 1), the hand's centre at hand_position [m, panda_link0] (None: not tracked), at
        time t [s]. held_profile: the held profile's pose in panda_ee (ee_T_profile), None if
        nothing is held; finger_opening [m] as for SafetyScene.set_scene.
        """
        P = self.params
        qv = self.kinematics.check_q(q, "q")
        dqv = self.kinematics.check_q(dq_nominal, "dq_nominal")
        if not math.isfinite(t):
            raise SafetyError(f"t: {t!r} is not a time [s]")
        dt = 0.0 if self._t is None else max(t - self._t, 0.0)
        self._t = t
        t_b = self.braking_time(dqv)
        sp0 = self._sp0
        if hand_position is None:
            if P.stop_when_hand_unknown:
                self._stopped, self._scale = True, 0.0
                return SSMStatus(math.inf, sp0, 0.0, t_b, 0.0, True, "", "the person's hand is not tracked: stopped")
            return self._rise(dt, 1.0, math.inf, sp0, 0.0, t_b, "", "the person's hand is not tracked: not monitored")
        hand = check_vector(hand_position, 3, "hand_position")
        scene = self.scene
        scene.set_scene(held_profile=held_profile, finger_opening=finger_opening, hand_position=hand)
        d, joints, pairs = scene.signed_distances(qv)
        i_min = int(np.argmin(d))
        d_min, closest = float(d[i_min]), scene.part_name(pairs[i_min])
        resume = sp0 + (P.hysteresis if self._stopped else 0.0)
        if d_min < resume:
            self._stopped = True
            near = np.flatnonzero(d < resume)
            v_near = self._speeds_toward(qv, dqv, hand, joints[near], *scene.nearest_points(near))
            # Over the time to the next stop (T_r + T_s), at retreat_scale, no near part may come
            # nearer than the nearest is now: the separation does not shrink.
            travel = np.maximum(v_near - P.retreat_speed_tolerance, 0.0) * P.retreat_scale * (
                P.reaction_time + P.stopping_time(P.retreat_scale * t_b))
            if P.retreat_scale > 0.0 and bool(np.all(d[near] - travel >= d_min)):
                self._scale = min(self._scale, P.retreat_scale) if self._scale > 0.0 else P.retreat_scale
                return SSMStatus(d_min, sp0, 0.0, t_b, self._scale, False, closest,
                                 f"{closest} is {1000.0 * d_min:.0f} mm from the person's hand, under the "
                                 f"{1000.0 * resume:.0f} mm needed, moving away: slowed to {100.0 * self._scale:.0f} %")
            self._scale = 0.0
            return SSMStatus(d_min, sp0, 0.0, t_b, 0.0, True, closest,
                             f"{closest} is {1000.0 * d_min:.0f} mm from the person's hand, "
                             f"under the {1000.0 * resume:.0f} mm needed: stopped")
        self._stopped = False
        # No point of the robot moves faster than v_bound (SafetyScene.reach_bounds); when even that
        # speed leaves the nearest part at full speed, every part is (S_p grows with the speed), and
        # only the nearest part's speed is needed for the status.
        v_bound = float(np.abs(dqv) @ scene.reach_bounds())
        if d_min > P.protective_distance(v_bound, t_b):
            k, scale = i_min, 1.0
            v_k = self._speed_toward(qv, dqv, hand, int(joints[i_min]), *scene.nearest_points([i_min]))
        else:
            v_dir = self._speeds_toward(qv, dqv, hand, joints, *scene.nearest_points(range(len(d))))
            scales = P.scales(d, v_dir, t_b)
            # The smallest scale, the nearest part among equals (all 1: the nearest part).
            k = i_min if scales.min() >= 1.0 else int(np.lexsort((d, scales))[0])
            scale, v_k = float(scales[k]), float(v_dir[k])
        part = scene.part_name(pairs[k])
        reason = ("clear of the person's hand" if scale >= 1.0 else
                  f"{part} is {1000.0 * d[k]:.0f} mm from the person's hand: slowed to {100.0 * scale:.0f} %")
        return self._rise(dt, scale, d_min, P.protective_distance(v_k, t_b), v_k, t_b, closest, reason)

    def _speed_toward(self, q: np.ndarray, dq: np.ndarray, hand: np.ndarray, joint: int,
                      p_robot: np.ndarray, p_hand: np.ndarray) -> float:
        """:meth:`_speeds_toward` of one part (its body's joint, its nearest points (1 x 3)), in scalars."""
        scene = self.scene
        J = pin.computeJointJacobians(scene.model, scene.data, scene.full_q(q))
        vx, vy, vz, wx, wy, wz = (J[:, scene.arm_v] @ (self._support_arm[joint] * dq)).tolist()
        px, py, pz = p_robot[0].tolist()
        tx, ty, tz = (p_hand[0] - p_robot[0]).tolist()
        n = math.sqrt(tx * tx + ty * ty + tz * tz)
        if n < 1e-9:
            tx, ty, tz = (hand - p_robot[0]).tolist()
            n = math.sqrt(tx * tx + ty * ty + tz * tz)
        ux, uy, uz = vx + wy * pz - wz * py, vy + wz * px - wx * pz, vz + wx * py - wy * px
        return max(0.0, (ux * tx + uy * ty + uz * tz) / max(n, 1e-9))

    def _speeds_toward(self, q: np.ndarray, dq: np.ndarray, hand: np.ndarray, joints: np.ndarray,
                       p_robot: np.ndarray, p_hand: np.ndarray) -> np.ndarray:
        """Each part's nearest point's speed toward the hand [m/s] (>= 0): v = v_0 + w x p, (v_0, w)
        the twist of the part's body in the world frame, J_world dq over the joints supporting it;
        the direction is the nearest points' (the hand's centre where they touch)."""
        scene = self.scene
        J = pin.computeJointJacobians(scene.model, scene.data, scene.full_q(q))
        V = ((self._support_arm * dq) @ J[:, scene.arm_v].T)[joints]       # (parts, 6): body twists
        w, p = V[:, 3:], p_robot
        v_point = V[:, :3] + np.column_stack((w[:, 1] * p[:, 2] - w[:, 2] * p[:, 1],
                                              w[:, 2] * p[:, 0] - w[:, 0] * p[:, 2],
                                              w[:, 0] * p[:, 1] - w[:, 1] * p[:, 0]))
        toward = p_hand - p_robot
        n = np.linalg.norm(toward, axis=1)
        touching = n < 1e-9
        if touching.any():
            toward[touching] = hand - p_robot[touching]
            n[touching] = np.linalg.norm(toward[touching], axis=1)
        return np.maximum(0.0, np.einsum("ij,ij->i", v_point, toward) / np.maximum(n, 1e-9))

    def _rise(self, dt: float, target: float, d: float, sp: float, v: float, t_b: float, closest: str,
              reason: str) -> SSMStatus:
        """Falls at once, rises at most scale_rise_rate [1/s]."""
        self._scale = min(target, self._scale + self.params.scale_rise_rate * dt)
        return SSMStatus(d, sp, v, t_b, self._scale, False, closest, reason)
