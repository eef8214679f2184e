"""Collision-aware joint-space paths: the straight line first, a sampling planner when it fails (issue #13).

``MotionPlanner.plan_path(q_start, q_goal, scene)`` answers with a :class:`PlanResult` (plain data):

1. the goal alone is checked (safety.feasibility's goal check, and the hand): a goal in collision
   or at a joint limit is no planner's to fix (the goal choice's: goals.py);
2. the straight joint-space line, the path a Ruckig segment from rest takes (phase-synchronised),
   is checked as the controller checks it today; when it passes, and keeps the protective
   distance from the person's hand, it is the answer;
3. otherwise OMPL's RRT-Connect searches the joint space (inside Table 4.1's position limits less
   safety.feasibility.joint_margin) on the same collision scene (safety.collision_scene: the arm, the
   gripper, the table, both profiles, the held profile with its marker base, the person's hand
   as a sphere kept SSM's protective distance away), its edges checked every
   ``sampling.check_step``; OMPL's PathSimplifier shortens the path (reduceVertices,
   ropeShortcutPath);
4. the result is re-checked densely with the FeasibilityChecker the controller uses (every
   safety.feasibility.resolution of joint motion) and for the hand's distance; a path that fails
   there is searched again at half the step, while the deadline allows.

The hand's clearance is SSM's protective distance at rest, S_p(0) = v_h (T_r + t_0) + C + Z_d +
Z_r (ISO/TS 15066 5.5.4, safety/ssm.py), plus SSM's restart hysteresis and ``hand.margin``: a
robot that keeps it is never stopped by SSM (it may be slowed down).

Not thread-safe: each user (one planning-job thread) makes its own.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Any, Iterable, Mapping

import numpy as np
import pinocchio as pin

from ..config import Config, JointLimits, as_config
from ..kinematics import KinematicsSolver
from ..safety.feasibility import FeasibilityChecker, FeasibilityResult, resample_path
from ..safety.collision_scene import HAND, HAND_GROUPS, HELD_HAND, OBSTACLE_GROUPS, SafetyScene
from ..safety.ssm import SSMParams
from ..task import ProfileGeometry
from ..trajectory import CartesianLimits, SampledSegment, TrajectoryError, sample_cartesian
from .ompl_search import OmplSearch
from .params import MotionPlanningParams
from .timing import time_parametrize

STRAIGHT, SAMPLED, NONE = "straight", "sampled", "none"


class PlanningError(ValueError):
    """Invalid input to the planner (wrong shape, NaN, a start outside the position limits)."""


@dataclass(frozen=True)
class PlanningScene:
    """What a motion may meet, in panda_link0 (the arguments of FeasibilityChecker.check, and the hand).

    held_profile: the held profile's pose in panda_ee (ee_T_profile), None when nothing is held;
    human_profile_pose, robot_profile_pose: the tracked poses, None when not known (not checked);
    hand_position: the centre of the person's hand [m], None when not tracked or not watched (the
    collaborative states, where SSM does not run); hand_clearance: the distance kept from the
    hand's sphere [m], None: SSM's protective distance (see the module docstring); allow: pair
    groups left out (safety.collision_scene.OBSTACLE_GROUPS, e.g. the fingers vs the robot's profile);
    finger_opening [m]: as FeasibilityChecker.check.
    """

    held_profile: pin.SE3 | None = None
    human_profile_pose: pin.SE3 | None = None
    robot_profile_pose: pin.SE3 | None = None
    hand_position: np.ndarray | None = None
    hand_clearance: float | None = None
    allow: tuple[str, ...] = ()
    finger_opening: float | None = None

    @classmethod
    def from_check(cls, check_scene: Mapping[str, Any], hand_position: np.ndarray | None = None,
                   hand_clearance: float | None = None) -> "PlanningScene":
        """From the keyword arguments of FeasibilityChecker.check (Controller._scene's dict)."""
        return cls(check_scene.get("held_profile"), check_scene.get("human_profile_pose"),
                   check_scene.get("robot_profile_pose"), hand_position, hand_clearance,
                   tuple(check_scene.get("allow", ())), check_scene.get("finger_opening"))

    def check_arguments(self) -> dict[str, Any]:
        """The keyword arguments of FeasibilityChecker.check for this scene."""
        return {"held_profile": self.held_profile, "human_profile_pose": self.human_profile_pose,
                "robot_profile_pose": self.robot_profile_pose, "allow": self.allow,
                "finger_opening": self.finger_opening}


@dataclass(frozen=True)
class PlannerStats:
    """How a plan was found. planner: the OMPL planner ("" when the straight line passed);
    attempts: searches run; states_checked: the search's state validity checks; raw_waypoints,
    waypoints: the path's vertices as found and after simplification; search_time,
    simplify_time, check_time: wall time [s] of each phase; path_length: sum of the legs'
    Euclidean joint distances [rad]; hand_distance: the smallest distance of the robot (and held
    profile) to the hand's sphere at the path's waypoints [m] (inf: no hand)."""

    planner: str = ""
    attempts: int = 0
    states_checked: int = 0
    raw_waypoints: int = 0
    waypoints: int = 0
    search_time: float = 0.0
    simplify_time: float = 0.0
    check_time: float = 0.0
    path_length: float = 0.0
    hand_distance: float = math.inf


@dataclass(frozen=True)
class PlanResult:
    """The answer of :meth:`MotionPlanner.plan_path`.

    ok: a path was found and passed the dense check; path: its waypoints (k x 7 [rad], q_start
    first, q_goal last, straight joint-space legs between them; (0, 7) when not ok); reason: for
    the operator (why not, or how); method: "straight" (the line as today), "sampled" (the
    planner's path) or "none"; planning_time: wall time of the call [s] (for benchmarks and
    deadlines, never for decisions); check: the final dense FeasibilityResult (or the one that
    failed); stats: PlannerStats.
    """

    ok: bool
    path: np.ndarray
    reason: str
    method: str
    planning_time: float
    check: FeasibilityResult | None = None
    stats: PlannerStats = field(default_factory=PlannerStats)


@dataclass(frozen=True)
class CartesianPlanResult:
    """The answer of :meth:`MotionPlanner.plan_cartesian`.

    ok: a way to one of the goals passed the dense check; pose: the goal it reaches (None if not
    ok); segment: the straight end-effector segment when one passed (a SampledSegment to follow),
    else None; plan: the joint-space PlanResult when no straight line passed (its path still to be
    time-parametrised), else None; reason: for the operator; planning_time [s].
    """

    ok: bool
    pose: pin.SE3 | None
    segment: SampledSegment | None
    plan: PlanResult | None
    reason: str
    planning_time: float


def hand_clearance_from_ssm(config: Mapping[str, Any], margin: float) -> float:
    """S_p(0) + hysteresis + margin [m]: SSM's distance at rest, its restart hysteresis (safety.ssm)
    and the planner's margin (module docstring)."""
    ssm = SSMParams.from_config(config)
    return ssm.protective_distance(0.0, 0.0) + ssm.hysteresis + float(margin)


class MotionPlanner:
    """Plans collision-free joint paths on the safety layer's scene (see the module docstring).

    Args:
        kinematics: the planning job's KinematicsSolver (its IK margin as the controller's plan_kin).
        config: the package configuration (robot.limits, safety.scene, safety.feasibility, safety.ssm).
        robot_profile, human_profile: the profiles' dimensions [m].
        params: the ``motion_planning`` settings (config/motion_planning.yaml by default).
        checker: the FeasibilityChecker the result is re-checked with (a new one by default).
    """

    def __init__(
        self,
        kinematics: KinematicsSolver,
        config: Config,
        robot_profile: ProfileGeometry,
        human_profile: ProfileGeometry,
        params: MotionPlanningParams | None = None,
        checker: FeasibilityChecker | None = None,
    ) -> None:
        config = as_config(config)
        self.kinematics = kinematics
        self.config = config
        self.params = params if params is not None else config.motion_planning
        self.checker = checker or FeasibilityChecker(kinematics, config, robot_profile, human_profile)
        self.limits = JointLimits.from_config(config)
        self.resolution = self.checker.params.resolution
        margin = self.checker.params.joint_margin
        ssm = SSMParams.from_config(config)
        self.default_hand_clearance = hand_clearance_from_ssm(config, self.params.hand.margin)
        # The search's scene: the checker's groups plus the person's hand as SSM sees it.
        self.scene = SafetyScene(kinematics, config, robot_profile, human_profile, hand_radius=ssm.hand_radius)
        self.search = OmplSearch(self.limits.q_min + margin, self.limits.q_max - margin, self.scene.in_collision,
                                 self.params.sampling, self.params.simplify)
        t = config.trajectory
        self.dt = float(config.controller.dt)
        self.scales = (float(t.velocity_scale), float(t.acceleration_scale), float(t.jerk_scale))
        self.cartesian = CartesianLimits.from_config(config)
        self.path_settings = config.trajectory.cartesian_path

    # ------------------------------------------------------------------ scene

    def _set_scene(self, scene: PlanningScene, groups: Iterable[str]) -> None:
        """Place the scene and check ``groups`` (the hand's only when it is there)."""
        s = self.scene
        s.set_scene(scene.held_profile, scene.human_profile_pose, scene.robot_profile_pose, scene.finger_opening,
                    scene.hand_position)
        clearance = self.default_hand_clearance if scene.hand_clearance is None else float(scene.hand_clearance)
        if not (math.isfinite(clearance) and clearance >= 0.0):
            raise PlanningError(f"hand_clearance: {scene.hand_clearance!r} is not a distance [m]")
        if s.clearance[HAND] != clearance:
            s.set_clearance(HAND, clearance)
            s.set_clearance(HELD_HAND, clearance)
        s.set_groups(groups)

    def _groups(self, scene: PlanningScene, obstacles: bool) -> set[str]:
        unknown = set(scene.allow) - set(OBSTACLE_GROUPS)
        if unknown:
            raise PlanningError(f"allow: unknown pair groups {sorted(unknown)}; known: {OBSTACLE_GROUPS}")
        groups = set(OBSTACLE_GROUPS) - set(scene.allow) if obstacles else set()
        return groups | (set(HAND_GROUPS) if scene.hand_position is not None else set())

    def hand_distance(self, q: np.ndarray, scene: PlanningScene) -> float:
        """The smallest distance of the robot and the held profile to the hand's sphere at q [m] (inf: no hand)."""
        if scene.hand_position is None:
            return math.inf
        self._set_scene(scene, HAND_GROUPS)
        return float(np.min(self.scene.distance_arrays(q)[0]))

    def clearance(self, q: np.ndarray, scene: PlanningScene, leave_out: Iterable[str] = ()) -> float:
        """The smallest margin over the scene's obstacle pairs at q [m] (but the groups ``leave_out``):
        signed distance less the pair group's required clearance (negative: in collision); inf
        when nothing is checked."""
        self._set_scene(scene, self._groups(replace(scene, hand_position=None), obstacles=True) - set(leave_out))
        d, _p1, _p2, _j, pairs = self.scene.distance_arrays(np.asarray(q, dtype=float))
        if not len(d):
            return math.inf
        required = np.array([self.scene.clearance[self.scene.contact(k, 0.0).group] for k in pairs])
        return float(np.min(d - required))

    def hand_relaxed(self, scene: PlanningScene, start: np.ndarray, goal: np.ndarray) -> PlanningScene:
        """The scene with the hand clearance no larger than the start's and the goal's own distance
        to the hand, less 0.2 mm (numerics): a motion that starts (or must end) nearer than the clearance may
        still not come nearer than that (SSM slows it, or holds it while under S_p(0))."""
        if scene.hand_position is None:
            return scene
        wanted = self.default_hand_clearance if scene.hand_clearance is None else float(scene.hand_clearance)
        ends = min(self.hand_distance(start, scene), self.hand_distance(goal, scene)) - 2e-4
        return scene if ends >= wanted else replace(scene, hand_clearance=max(ends, 0.0))

    def escape_hand(self, q_start: Any, scene: PlanningScene, margin: float = 0.005, step: float = 0.02,
                    max_steps: int = 100) -> np.ndarray | None:
        """A joint path (k x 7 [rad]) from q_start up the gradient of the distance to the hand, to where
        that distance is at least the scene's hand clearance plus ``margin`` [m] (from there a way
        planned with the full clearance is one SSM never stops); None without a hand, when the
        distance stops growing (a joint limit in the way) or after ``max_steps`` steps of ``step``
        [rad]. Each step raises the distance; the path is not yet checked against anything else."""
        if scene.hand_position is None:
            return None
        q = self._validated(q_start, "q_start").copy()
        wanted = (self.default_hand_clearance if scene.hand_clearance is None else float(scene.hand_clearance)) + margin
        margin_q = self.checker.params.joint_margin
        lo, hi = self.limits.q_min + margin_q, self.limits.q_max - margin_q
        path, d, eps = [q.copy()], self.hand_distance(q, scene), 1e-4
        for _ in range(max_steps):
            if d >= wanted:
                return np.array(path)
            g = np.array([(self.hand_distance(q + eps * e, scene) - d) / eps for e in np.eye(7)])
            g[((q >= hi) & (g > 0.0)) | ((q <= lo) & (g < 0.0))] = 0.0
            norm = float(np.linalg.norm(g))
            if norm < 1e-6:
                return None
            h = step
            while True:
                q_new = np.clip(q + h * g / norm, lo, hi)
                d_new = self.hand_distance(q_new, scene)
                if d_new > d:
                    break
                h *= 0.5
                if h < 1e-3:
                    return None
            q, d = q_new, d_new
            path.append(q.copy())
        return np.array(path) if d >= wanted else None

    def hand_check(self, path: np.ndarray, scene: PlanningScene, nearest: bool = True) -> tuple[FeasibilityResult, float]:
        """The hand's distance along ``path`` (k x 7 [rad], resampled at safety.feasibility.resolution):
        (a FeasibilityResult, "ok" or "collision" naming the part too near the hand, and the
        smallest distance to the hand's sphere at the path's waypoints [m], inf without a hand).

        Each configuration is a yes/no collision test at the clearance (coal's security margin);
        distances only at the waypoints (``nearest``: a planner's few, not a trajectory's samples)
        and where it fails, for the message."""
        if scene.hand_position is None:
            return FeasibilityResult(True, "ok", "no hand to keep away from"), math.inf
        self._set_scene(scene, HAND_GROUPS)
        closest = min(float(np.min(self.scene.distance_arrays(q)[0])) for q in path) if nearest else math.inf
        configs = resample_path(path, self.resolution)
        for k, q in enumerate(configs):
            if not self.scene.in_collision(q):
                continue
            d, *_rest, pairs = self.scene.distance_arrays(q)
            i = int(np.argmin(d))
            where = k / max(len(configs) - 1, 1)
            c = self.scene.contact(pairs[i], d[i])
            return FeasibilityResult(
                False, "collision",
                f"{c.robot_part} would pass {1000.0 * d[i]:.0f} mm from the person's hand, under the "
                f"{1000.0 * self.scene.clearance[HAND]:.0f} mm speed and separation monitoring needs, at "
                f"{100.0 * where:.0f} % of the path", where, c, (c,), k + 1), min(closest, float(d[i]))
        return FeasibilityResult(True, "ok", "clear of the person's hand", checked=len(configs)), closest

    def check_path(self, path: np.ndarray, scene: PlanningScene, nearest: bool = True) -> tuple[FeasibilityResult, float]:
        """The dense check of a path (waypoints, or a trajectory's samples with ``nearest`` False):
        the hand (the cheaper test), then FeasibilityChecker.check (the controller's); (the first
        that fails or the checker's "ok", the hand distance [m] as hand_check gives it)."""
        hand, nearest_d = self.hand_check(path, scene, nearest)
        if not hand.ok:
            return hand, nearest_d
        return self.checker.check(path, path[-1], **scene.check_arguments()), nearest_d

    # ------------------------------------------------------------------ planning

    def _validated(self, q: Any, name: str) -> np.ndarray:
        try:
            v = self.kinematics.check_q(q, name)
        except ValueError as e:
            raise PlanningError(str(e)) from None
        lim = self.limits
        if np.any(v < lim.q_min) or np.any(v > lim.q_max):
            bad = [i + 1 for i in range(7) if not lim.q_min[i] <= v[i] <= lim.q_max[i]]
            raise PlanningError(f"{name}: joints {bad} outside the position limits of Table 4.1")
        return v

    def plan_path(self, q_start: Any, q_goal: Any, scene: PlanningScene, deadline: float | None = None) -> PlanResult:
        """A path from q_start to q_goal [rad] through ``scene`` within ``deadline`` [s of wall
        time from the call; sampling.deadline by default] (see the module docstring).

        PlanningError for malformed input (and SafetyError from the scene's poses); every planning
        outcome, failures included, is a PlanResult.
        """
        t0 = time.perf_counter()
        budget = self.params.sampling.deadline if deadline is None else float(deadline)
        if not (math.isfinite(budget) and budget > 0.0):
            raise PlanningError(f"deadline: {deadline!r} is not a positive time [s]")
        start, goal = self._validated(q_start, "q_start"), self._validated(q_goal, "q_goal")
        self._groups(scene, obstacles=True)   # an unknown allowed group is bad input, before any check
        empty = np.zeros((0, 7))

        def done(ok: bool, path: np.ndarray, reason: str, method: str, check: FeasibilityResult | None,
                 stats: PlannerStats) -> PlanResult:
            return PlanResult(ok, path if ok else empty, reason, method, time.perf_counter() - t0, check, stats)

        scene = self.hand_relaxed(scene, start, goal)
        goal_check = self.checker.check_goal(goal, **scene.check_arguments())
        if goal_check.ok:
            goal_check, _ = self.hand_check(goal.reshape(1, 7), scene)
        if not goal_check.ok:
            return done(False, empty, f"the goal itself fails the {goal_check.check} check: {goal_check.reason}", NONE,
                        goal_check, PlannerStats())
        t_check = time.perf_counter()
        line = np.vstack((start, goal))
        straight, hand_d = self.check_path(line, scene)
        if straight.ok:
            return done(True, line, "the straight joint-space line is clear", STRAIGHT, straight,
                        PlannerStats(waypoints=2, check_time=time.perf_counter() - t_check,
                                     path_length=_length(line), hand_distance=hand_d))
        return self._search(start, goal, scene, straight, t0, budget, done, time.perf_counter() - t_check)

    def _search(self, start: np.ndarray, goal: np.ndarray, scene: PlanningScene, straight: FeasibilityResult,
                t0: float, budget: float, done: Any, check_time: float) -> PlanResult:
        """Steps 3 and 4 of the module docstring, after the straight line failed ``straight``."""
        self._set_scene(scene, self._groups(scene, obstacles=True))
        if self.scene.in_collision(start):
            contacts = self.scene.collisions(start)
            what = contacts[0].describe() if contacts else "the start is too near the person's hand"
            return done(False, np.zeros((0, 7)), f"the straight line fails ({straight.reason}) and the start itself is "
                        f"in collision ({what}): no way out to plan", NONE, straight,
                        PlannerStats(check_time=check_time))
        stats = PlannerStats(planner=self.params.sampling.planner, check_time=check_time)
        step = self.params.sampling.check_step
        last = straight
        for attempt in range(1, self.params.sampling.attempts + 1):
            left = budget - (time.perf_counter() - t0)
            if left <= 0.0:
                break
            self._set_scene(scene, self._groups(scene, obstacles=True))
            found = self.search.solve(start, goal, left, step)
            stats = replace(stats, attempts=attempt, states_checked=stats.states_checked + found.states_checked,
                            raw_waypoints=found.raw_waypoints, search_time=stats.search_time + found.search_time,
                            simplify_time=stats.simplify_time + found.simplify_time)
            if found.path is None:
                return done(False, np.zeros((0, 7)), f"the straight line fails ({straight.reason}) and "
                            f"{self.params.sampling.planner} found no way around in {found.search_time * 1000:.0f} ms "
                            f"and {found.states_checked} state checks ({found.status})", NONE, straight, stats)
            t_check = time.perf_counter()
            last, hand_d = self.check_path(found.path, scene)
            stats = replace(stats, check_time=stats.check_time + time.perf_counter() - t_check)
            if last.ok:
                return done(True, found.path, f"around the obstacle ({straight.reason} on the straight line): "
                            f"{len(found.path)} waypoints", SAMPLED, last,
                            replace(stats, waypoints=len(found.path), path_length=_length(found.path),
                                    hand_distance=hand_d))
            step *= 0.5
        return done(False, np.zeros((0, 7)), f"the straight line fails ({straight.reason}) and no path passed the "
                    f"dense check within the {1000 * budget:.0f} ms deadline (last: {last.reason})", NONE, last, stats)

    # ------------------------------------------------------------------ straight end-effector lines

    def straight_segment(self, q_start: np.ndarray, goal: pin.SE3, max_speed: float | None = None) -> SampledSegment:
        """The straight panda_ee segment from q_start (at rest) to ``goal``, as
        JointTrajectory.cartesian_segment makes it (trajectory.sample_cartesian under the
        configured limits; ``max_speed`` [m/s] caps its linear speed); TrajectoryError if none."""
        v, a, j = self.scales
        lim = self.limits
        cart = self.cartesian if max_speed is None else replace(self.cartesian, max_speed=float(max_speed))
        return sample_cartesian(self.kinematics, q_start, goal, self.kinematics.ee_frame, cart, lim, lim.dq_max * v,
                                lim.ddq_max * a, lim.dddq_max * j, self.dt, self.path_settings)

    def plan_cartesian(self, q_start: Any, goals: pin.SE3 | list[pin.SE3], scene: PlanningScene,
                       max_speed: float | None = None, deadline: float | None = None) -> CartesianPlanResult:
        """PRE-GRASP, LIFT, REORIENTATION, RETREAT: straight by design. The first of ``goals`` (one
        pose, or a list best first) whose straight segment passes the dense check; when none does,
        a joint-space plan (:meth:`plan_path`) to the first goal with an IK solution that plans,
        within ``deadline`` [s] (sampling.deadline by default) for the whole call."""
        t0 = time.perf_counter()
        budget = self.params.sampling.deadline if deadline is None else float(deadline)
        start = self._validated(q_start, "q_start")
        listed = goals if isinstance(goals, list) else [goals]
        if not listed:
            raise PlanningError("goals: no goal pose given")
        reasons: list[str] = []
        for pose in listed:
            try:
                seg = self.straight_segment(start, pose, max_speed)
            except TrajectoryError as e:
                reasons.append(f"no straight segment ({e})")
                continue
            check, _ = self.check_path(np.asarray(seg.q), scene, nearest=False)
            if check.ok:
                return CartesianPlanResult(True, pose, seg, None, "the straight segment is clear",
                                           time.perf_counter() - t0)
            reasons.append(f"the straight segment fails: {check.reason}")
        for pose in listed:
            left = budget - (time.perf_counter() - t0)
            if left <= 0.0:
                break
            q_goal = self.kinematics.inverse_kinematics(pose, start, posture=False)
            if q_goal is None:
                reasons.append("no IK solution for a joint-space way")
                continue
            plan = self.plan_path(start, q_goal, scene, deadline=left)
            if plan.ok:
                return CartesianPlanResult(True, pose, None, plan, f"{reasons[0]}; a joint-space way instead: {plan.reason}",
                                           time.perf_counter() - t0)
            reasons.append(plan.reason)
        return CartesianPlanResult(False, None, None, None, "; ".join(dict.fromkeys(reasons)), time.perf_counter() - t0)

    # ------------------------------------------------------------------ trajectories

    def trajectory(self, path: np.ndarray, scene: PlanningScene, max_tool_speed: float | None = None) -> SampledSegment:
        """time_parametrize of a planned path under the ``trajectory`` section's scales, blended
        where ``timing`` allows and the blended samples pass :meth:`check_path` in ``scene``;
        ``max_tool_speed`` [m/s]: trajectory.tool_speed_near_person for ALIGNMENT and RETREAT."""
        v, a, j = self.scales
        timing = self.params.timing
        return time_parametrize(path, self.limits, self.dt, v, a, j, self.kinematics, max_tool_speed,
                                timing.blend_velocity_fraction if timing.blend else 0.0,
                                lambda Q: self.check_path(Q, scene, nearest=False)[0].ok)


def _length(path: np.ndarray) -> float:
    """Sum of the legs' Euclidean joint distances [rad]."""
    return float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1))) if len(path) > 1 else 0.0


__all__ = ["CartesianPlanResult", "MotionPlanner", "PlanResult", "PlannerStats", "PlanningError", "PlanningScene",
           "hand_clearance_from_ssm", "STRAIGHT", "SAMPLED", "NONE"]
