"""MotionPlanning: the planning jobs of the task's motions, as plain data in and out.

Each job takes a request (a frozen dataclass holding everything it needs, taken on the
supervision cycle: the job must not read the Controller's changing state) and returns a result
(a frozen dataclass with the motion, the goal it reaches and the feasibility verdict). They run on
the planning worker (controller.jobs), with their own KinematicsSolver (plan_kin).

- :meth:`segment`: a goal pose reached by IK and a joint-space segment, or by a straight
  end-effector segment (PRE-GRASP, LIFT, REORIENTATION, RETREAT), the first of several goals that
  passes, with a joint-space fallback where the state has one;
- :meth:`approach`: APPROACH's pick pose (thesis Algorithms 1-3);
- :meth:`alignment`: ALIGNMENT's first target (Algorithm 7, Eq. 5.3) at the stand-off, through a
  via point further back when the straight way collides;
- :meth:`retarget`: a new alignment target from a new frame of the person's profile;
- :meth:`back_off`: the straight way back after a contact;
- :meth:`path_check`: the rest of a running path against where the profiles are now;
- :meth:`person_request`: what the person should change of their profile's pose so that
  ALIGNMENT's goal and a way there pass (issue #13 item 4, motion_planning.person_request).

APPROACH, LIFT, REORIENTATION, ALIGNMENT (to its stand-off) and RETREAT first take their way as
above; when it fails the check, or passes the person's hand nearer than SSM's protective distance,
controller.planned_ways finds a collision-free one (issue #13), inside the same job.

The Controller names them to its JobRunner as planning.JobCall(method, request), so they can run
in a worker process with a MotionPlanning of its own (:meth:`MotionPlanning.from_config`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Sequence

import numpy as np
import pinocchio as pin

from ..config import Config, JointLimits
from ..fsm import State
from ..kinematics import KinematicsSolver
from ..method import Method
from ..motion_planning.person_request import PersonChange, PersonRequest, person_axes, search
from ..motion_planning.planner import MotionPlanner, PlanningScene
from ..safety.feasibility import JOINT_LIMITS, FeasibilityChecker, FeasibilityResult
from ..subtasks import AlignCandidate, GraspInfo, SubtaskExecutor
from ..task import TaskSpec, profiles_from_config
from ..trajectory import JointTrajectory, SampledSegment, TrajectoryError, tool_speed_scale
from .planned_ways import PlannedGoal, PlannedWays

#: The motions that may take a planned way when theirs fails (issue #13 item 1).
PLANNED_STATES = frozenset({State.APPROACH, State.LIFT, State.REORIENTATION, State.ALIGNMENT, State.RETREAT})


@dataclass(frozen=True)
class CheckScene:
    """What a feasibility check sees: the held profile (its pose in panda_ee, or None), both
    profiles' last accepted poses, the contacts the motion may make (safety.collision_scene's pair
    groups), the person's hand [m] where speed and separation monitoring watches it (else None)."""

    held_profile: pin.SE3 | None
    human_profile_pose: pin.SE3 | None
    robot_profile_pose: pin.SE3 | None
    allow: tuple[str, ...] = ()
    hand: np.ndarray | None = None


@dataclass(frozen=True)
class SegmentRequest:
    """A goal (or goals, the first reachable one taken) for ``state``'s motion from ``seed``."""

    what: str
    state: State
    goal: pin.SE3 | tuple[pin.SE3, ...]
    seed: np.ndarray
    scene: CheckScene
    posture: bool = False
    near_person: bool = False
    cartesian: bool = False
    joint_fallback: bool = False
    max_speed: float | None = None      # [m/s] straight segments near the person


@dataclass(frozen=True)
class SegmentPlan:
    """The planned motion: a straight SampledSegment, joint goal q, or None; the pose it reaches."""

    goal: pin.SE3
    motion: SampledSegment | np.ndarray | None
    scale: float | None
    check: FeasibilityResult


@dataclass(frozen=True)
class ApproachRequest:
    profile: pin.SE3
    x_g: float
    q_start: np.ndarray
    scene: CheckScene


@dataclass(frozen=True)
class ApproachPlan:
    """q: the goal's joints; segment: the planned way there when the joint line was not taken."""

    q: np.ndarray | None
    pose: pin.SE3
    grasp: GraspInfo
    check: FeasibilityResult
    segment: SampledSegment | None = None


@dataclass(frozen=True)
class AlignmentRequest:
    human: pin.SE3
    seed: np.ndarray
    spec: TaskSpec
    grasp: GraspInfo
    ee_T_profile: pin.SE3 | None
    depth: float                     # [m] the stand-off along the person's face normal
    scene: CheckScene
    offset: np.ndarray               # [m] the operator's adjustment in panda_link0 (controller.operator)


@dataclass(frozen=True)
class ViaPoint:
    """A point further back along z_h the motion passes first."""

    pose: pin.SE3
    q: np.ndarray
    scale: float | None


@dataclass(frozen=True)
class AlignmentPlan:
    """segment: the planned way to the stand-off when the joint line (or a via point) was not
    taken; depth: that goal's stand-off [m] (None: the request's)."""

    q: np.ndarray | None
    candidate: AlignCandidate
    target: pin.SE3 | None
    scale: float | None
    check: FeasibilityResult
    via: ViaPoint | None = None
    segment: SampledSegment | None = None
    depth: float | None = None


@dataclass(frozen=True)
class RetargetRequest:
    human: pin.SE3
    seed: np.ndarray                 # the active target's joints (the IK's seed)
    q_from: np.ndarray               # the desired joints now (for the tool speed)
    spec: TaskSpec
    grasp: GraspInfo
    approach: str
    ee_T_profile: pin.SE3 | None
    depth: float
    scene: CheckScene
    offset: np.ndarray               # [m] as AlignmentRequest.offset


@dataclass(frozen=True)
class RetargetPlan:
    q: np.ndarray | None
    target: pin.SE3
    scale: float | None
    check: FeasibilityResult


@dataclass(frozen=True)
class PathCheckRequest:
    """The rest of a running path (n x 7 [rad]) against the scene as it is now."""

    path: np.ndarray
    scene: CheckScene


@dataclass(frozen=True)
class BackOffRequest:
    goal: pin.SE3
    seed: np.ndarray
    scene: CheckScene


@dataclass(frozen=True)
class BackOffPlan:
    segment: SampledSegment | None
    check: FeasibilityResult


@dataclass(frozen=True)
class EscapeRequest:
    """Away from the person's hand from ``seed`` (SSM held the motion there; scene.hand set)."""

    seed: np.ndarray
    scene: CheckScene


@dataclass(frozen=True)
class PersonQuery:
    """ALIGNMENT's request that failed, and the presentation the task asks for (in words)."""

    alignment: AlignmentRequest
    instruction: str


def shifted(cand: AlignCandidate, human: pin.SE3, depth: float, offset: np.ndarray) -> pin.SE3:
    """The alignment pose moved ``depth`` [m] back along the person's face normal z_h, and by the
    operator's ``offset`` [m, panda_link0] within the face's plane (hri_assembly_task.adjust)."""
    z_h = human.rotation[:, 2]
    in_plane = offset - float(np.dot(offset, z_h)) * z_h
    return pin.SE3(cand.ee_pose.rotation, cand.ee_pose.translation + depth * z_h + in_plane)


class MotionPlanning:
    """The jobs (module docstring).

    Args:
        executor: the SubtaskExecutor on the planning solver.
        checker: the FeasibilityChecker on the planning solver.
        traj: the Controller's JointTrajectory (only its limits are used, for straight segments).
        tool_speed_near_person: ISO 10218-1's reduced speed [m/s].
        path_samples: points of a joint segment's path handed to the check [-].
        via_distances: ALIGNMENT's via points, this much further back along z_h [m].
        ways: the collision-free ways (controller.planned_ways) on the same solver and checker.
        planned_ways: take them when a motion's own way fails (hri_assembly_task.method; the thesis method: no).
    """

    def __init__(self, executor: SubtaskExecutor, checker: FeasibilityChecker, traj: JointTrajectory,
                 tool_speed_near_person: float, path_samples: int, via_distances: Sequence[float],
                 ways: PlannedWays, human_length: float, planned_ways: bool = True) -> None:
        self.executor = executor
        self.human_length = float(human_length)
        self.planned_ways = planned_ways
        self.ways = ways
        self.checker = checker
        self.kin: KinematicsSolver = executor.kinematics
        self.traj = traj
        self.tool_speed = float(tool_speed_near_person)
        self.path_samples = int(path_samples)
        self.via_distances = tuple(float(d) for d in via_distances)

    @classmethod
    def from_config(cls, config: Config) -> "MotionPlanning":
        """The jobs on a solver of their own, built from the configuration (the Controller's, and a
        planning worker process's, alike). Its IK keeps the feasibility check's joint margin, so
        goals it finds pass that check (and a pose that can only be reached nearer a limit is
        infeasible, not a reflex waiting)."""
        margin = float(config.safety.feasibility.joint_margin)
        plan_cfg = config.updated({"kinematics.ik.limit_margin": max(float(config.kinematics.ik.limit_margin), margin)})
        kin = KinematicsSolver(config=plan_cfg)
        robot_geom, human_geom = profiles_from_config(config)
        limits = JointLimits.from_config(config)
        executor = SubtaskExecutor(kin, config, robot_geom, human_geom)
        checker = FeasibilityChecker(kin, config, robot_geom, human_geom)
        ways = PlannedWays(MotionPlanner(kin, config, robot_geom, human_geom, checker=checker), executor)
        return cls(executor, checker, JointTrajectory.from_config(config, limits, float(config.controller.dt)),
                   float(config.trajectory.tool_speed_near_person),
                   int(config.safety.supervision.path_samples),
                   config.controller.alignment.via_distances, ways, human_geom.length,
                   Method.from_config(config).planned_ways)

    # ------------------------------------------------------------------ helpers

    def check(self, path: np.ndarray | None, q_goal: np.ndarray | None, scene: CheckScene, what: str) -> FeasibilityResult:
        """The feasibility check of a motion; a missing IK solution is named after ``what``."""
        if q_goal is None:
            return FeasibilityResult(False, "ik", f"no inverse kinematics solution for the {what} pose")
        return self.checker.check(path, q_goal, held_profile=scene.held_profile,
                                  human_profile_pose=scene.human_profile_pose,
                                  robot_profile_pose=scene.robot_profile_pose, allow=scene.allow)

    def line(self, q_from: np.ndarray, q_to: np.ndarray) -> np.ndarray:
        """The joint-space line of a Ruckig segment from rest (phase-synchronised), as a path to check."""
        return np.linspace(q_from, q_to, self.path_samples)

    def tool_scale(self, q_from: np.ndarray, q_to: np.ndarray) -> float:
        return tool_speed_scale(self.kin, q_from, q_to, self.tool_speed, self.traj.limits.dq_max)

    # ------------------------------------------------------------------ jobs

    def planning_scene(self, scene: CheckScene) -> PlanningScene:
        """The planner's scene of a check's (the hand where SSM watches it)."""
        return self.ways.scene(scene.held_profile, scene.human_profile_pose, scene.robot_profile_pose, scene.hand,
                               scene.allow)

    def segment(self, r: SegmentRequest) -> SegmentPlan:
        if r.cartesian:
            return self._or_planned(r, self._straight(r))
        pose = r.goal if isinstance(r.goal, pin.SE3) else r.goal[0]
        q = self.executor.solve(pose, r.seed, posture=r.posture)
        scale = self.tool_scale(r.seed, q) if r.near_person and q is not None else None
        plan = SegmentPlan(pose, q, scale, self.check(None if q is None else self.line(r.seed, q), q, r.scene, r.what))
        return self._or_planned(r, plan)

    def _or_planned(self, r: SegmentRequest, plan: SegmentPlan) -> SegmentPlan:
        """``plan`` when it passes and keeps SSM's distance from the hand (or ``r.state`` plans no
        way); else the planned way to its goal, or the planner's named failure."""
        if r.state not in PLANNED_STATES or not self.planned_ways:
            return plan
        scene = self.planning_scene(r.scene)
        motion = plan.motion
        q_goal = motion.q[-1] if isinstance(motion, SampledSegment) else motion
        straight = plan.check
        if straight.ok:
            assert q_goal is not None
            path = np.asarray(motion.q) if isinstance(motion, SampledSegment) else self.line(r.seed, q_goal)
            straight = self.ways.hand_check(path, scene)
            if straight.ok:
                return plan
        # A straight way that ends beside a joint limit (the redundancy followed from the start: a
        # folded elbow, make experiments SET=random SEED=1's rnd_s1_054 in RETREAT) says nothing of the
        # pose: another IK solution, its posture toward the joints' middle, may be well inside. And
        # where the state has goals in order of preference (RETREAT's back, back and up, up), a way to
        # a later one will do.
        limited = straight.check == JOINT_LIMITS
        speed = self.tool_speed if r.near_person else None
        way = self.ways.pose_way(r.what, r.seed, plan.goal, scene, straight, r.posture or limited, speed,
                                 None if limited else q_goal)
        goal = plan.goal
        others = () if isinstance(r.goal, pin.SE3) else tuple(
            g for g in r.goal if not np.allclose(g.homogeneous, plan.goal.homogeneous, atol=1e-9))
        for other in others if way.segment is None else ():
            alt = self.ways.pose_way(r.what, r.seed, other, scene, straight, True, speed)
            if alt.segment is not None:
                way, goal = alt, other
                break
        return SegmentPlan(goal, way.segment, None, way.check)

    def _straight(self, r: SegmentRequest) -> SegmentPlan:
        """A straight segment to the first goal that passes; else the first failure, or with
        joint_fallback a joint-space segment to the first goal."""
        goals = (r.goal,) if isinstance(r.goal, pin.SE3) else tuple(r.goal)
        error: TrajectoryError | None = None
        failed: tuple[SampledSegment, FeasibilityResult] | None = None
        for pose in goals:
            try:
                seg = self.traj.cartesian_segment(self.kin, pose, r.seed, max_speed=r.max_speed)
            except TrajectoryError as e:
                error = e
                continue
            check = self.check(seg.q, seg.q[-1], r.scene, r.what)
            if check.ok:
                return SegmentPlan(seg.goal, seg, None, check)
            failed = failed or (seg, check)
        if r.joint_fallback:
            # No straight line within the joint limits: a joint-space segment to the first pose.
            q = self.executor.solve(goals[0], r.seed, posture=r.posture)
            check = self.check(None if q is None else self.line(r.seed, q), q, r.scene, r.what)
            return SegmentPlan(goals[0], q, None, check if check.ok or failed is None else failed[1])
        if failed is not None:
            return SegmentPlan(failed[0].goal, failed[0], None, failed[1])
        assert error is not None
        return SegmentPlan(goals[0], None, None, FeasibilityResult(False, "ik", f"no straight {r.what} segment: {error}"))

    def approach(self, r: ApproachRequest) -> ApproachPlan:
        """Algorithm 3: the grasp (Algorithm 2) and INITPICKOBJECT (Algorithm 1)."""
        q, pose, grasp = self.executor.init_pick_object(r.profile, r.x_g, r.q_start)
        check = self.check(None if q is None else self.line(r.q_start, q), q, r.scene,
                           "approach above the robot's profile")
        if q is None or not self.planned_ways:
            return ApproachPlan(q, pose, grasp, check)
        scene = self.planning_scene(r.scene)
        if check.ok:
            check = self.ways.hand_check(self.line(r.q_start, q), scene)
            if check.ok:
                return ApproachPlan(q, pose, grasp, check)
        way = self.ways.joint_way("approach", r.q_start, q, scene, check, None)
        return ApproachPlan(q, pose, grasp, way.check, way.segment)

    def alignment(self, r: AlignmentRequest, ranked: bool = True) -> AlignmentPlan:
        """Algorithm 7 (INITALIGNOBJECT) with Eq. 5.3: the nearest approach first, then the others
        (HumH_RobV has two), each straight to the stand-off or, when that collides (the held
        profile would cross the person's), through the stand-off moved further back along z_h;
        the first whose legs all pass is taken, else (``ranked``) the ranked goals and a planned
        way, else the first verdict."""
        what = "alignment with the person's profile"
        ex = self.executor
        q0, best = ex.init_align_object(r.human, r.grasp, r.spec, r.seed, posture=True, ee_T_profile=r.ee_T_profile)
        first: AlignmentPlan | None = None
        for approach in [best.approach] + [a for a in ex.approaches(r.spec) if a != best.approach]:
            q, cand = (q0, best) if approach == best.approach else ex.init_align_object(
                r.human, r.grasp, r.spec, r.seed, approach=approach, posture=True, ee_T_profile=r.ee_T_profile)
            target = None
            if q is not None:
                target = shifted(cand, r.human, r.depth, r.offset)
                q = ex.solve(target, q, posture=False)
            scale = self.tool_scale(r.seed, q) if q is not None else None
            check = self.check(None if q is None else self.line(r.seed, q), q, r.scene, what)
            plan = AlignmentPlan(q, cand, target, scale, check)
            first = first or plan
            if check.ok:
                return plan
            if check.check != "collision" or q is None or not self.planned_ways:
                continue
            via = self._via(r, cand, q, target, what)
            if via is not None:
                return via
        assert first is not None
        return self._ranked(r, first) if ranked and self.planned_ways else first

    def _ranked(self, r: AlignmentRequest, first: AlignmentPlan) -> AlignmentPlan:
        """When no way as above passes: the ranked goals (stand-off and further back, both
        approaches) and a planned way to the best one with a way (controller.planned_ways). Not
        when the nominal goal has no IK solution (the person's profile out of reach): the ranking's
        IK from several seeds then costs seconds and finds none, and a lockstep cycle waits for it."""
        if first.check.check == "ik":
            return first
        standoffs = (r.depth,) + tuple(r.depth + d for d in self.via_distances)
        found = self.ways.alignment(r.human, r.grasp, r.spec, r.seed, self.planning_scene(r.scene), standoffs,
                                    r.ee_T_profile, first.check, self.tool_speed)
        if not isinstance(found, PlannedGoal):
            return replace(first, check=found)
        g = found.goal
        cands = self.executor.align_candidates(r.human, self.kin.forward_kinematics(r.seed), r.grasp, r.spec)
        cand = next(c for c in cands if c.approach == g.approach)
        return AlignmentPlan(g.q, cand, g.pose, None, found.way.check, segment=found.way.segment, depth=g.standoff)

    def _via(self, r: AlignmentRequest, cand: AlignCandidate, q: np.ndarray, target: pin.SE3 | None,
             what: str) -> AlignmentPlan | None:
        for d in self.via_distances:
            pose = shifted(cand, r.human, r.depth + d, r.offset)
            q_via = self.executor.solve(pose, r.seed, posture=False)
            if q_via is None:
                continue
            leg = self.check(self.line(r.seed, q_via), q_via, r.scene, what)
            leg = self.check(self.line(q_via, q), q, r.scene, what) if leg.ok else leg
            if leg.ok:
                return AlignmentPlan(q, cand, target, self.tool_scale(q_via, q), leg,
                                     ViaPoint(pose, q_via, self.tool_scale(r.seed, q_via)))
        return None

    def retarget(self, r: RetargetRequest) -> RetargetPlan:
        """The alignment target from a new frame, on the pinned approach, its goal checked."""
        cands = self.executor.align_candidates(r.human, self.kin.forward_kinematics(r.seed), r.grasp, r.spec)
        cand = next(c for c in cands if c.approach == r.approach)
        if r.ee_T_profile is not None:
            cand = replace(cand, ee_pose=cand.robot_profile_pose * r.ee_T_profile.inverse())
        target = shifted(cand, r.human, r.depth, r.offset)
        q = self.executor.solve(target, r.seed, posture=False)
        scale = self.tool_scale(r.q_from, q) if q is not None else None
        return RetargetPlan(q, target, scale, self.check(None, q, r.scene, "alignment target"))

    def back_off(self, r: BackOffRequest) -> BackOffPlan:
        """The straight way back; the stop may sit in the contact itself, so only the second half
        of the way out must be clear."""
        try:
            seg = self.traj.cartesian_segment(self.kin, r.goal, r.seed)
        except TrajectoryError as e:
            return BackOffPlan(None, FeasibilityResult(False, "ik", str(e)))
        return BackOffPlan(seg, self.check(seg.q[len(seg.q) // 2:], seg.q[-1], r.scene, "back-off"))

    def escape(self, r: EscapeRequest) -> BackOffPlan:
        """A way away from the hand (MotionPlanner.escape_hand) to where a way planned with SSM's full
        clearance can start, timed and checked as a planned way, the hand's clearance relaxed to the
        start's distance (the way never comes nearer); no segment when there is none or it fails."""
        planner = self.ways.planner
        scene = self.planning_scene(r.scene)
        path = planner.escape_hand(r.seed, scene)
        if path is None:
            return BackOffPlan(None, FeasibilityResult(False, "collision", "no way away from the person's hand"))
        relaxed = planner.hand_relaxed(scene, path[0], path[0])
        check = planner.check_path(path, relaxed, nearest=False)[0]
        if not check.ok:
            return BackOffPlan(None, check)
        try:
            seg = planner.trajectory(path, relaxed, self.tool_speed)
        except TrajectoryError as e:
            return BackOffPlan(None, FeasibilityResult(False, "ik", f"the way away from the hand could not be timed: {e}"))
        return BackOffPlan(seg, check)

    def path_check(self, r: PathCheckRequest) -> FeasibilityResult:
        return self.check(r.path, r.path[-1], r.scene, "rest of the path")

    def person_request(self, r: PersonQuery) -> PersonRequest:
        """The least change of the person's profile (motion_planning.person_request.search) after
        which the arm where it holds is clear of the profile all along the person's move, and
        ALIGNMENT's straight or via way passes and the contact is reachable, also with the profile
        reach_margin further away
        (the planned ways are not searched for each candidate: what the straight way passes, the
        planner surely does)."""
        a = r.alignment
        params = self.ways.planner.params.person_request
        away = -person_axes(a.human)[0] * params.reach_margin

        def moved(change: PersonChange) -> AlignmentRequest:
            human = change.apply(a.human)
            hand = None if a.scene.hand is None else change.apply_point(a.scene.hand, a.human)
            return replace(a, human=human, scene=replace(a.scene, human_profile_pose=human, hand=hand))

        def passes(change: PersonChange) -> bool:
            n = params.sweep_samples
            if not all(self.check(None, a.seed, moved(change.part(k / n)).scene, "the person's move").ok
                       for k in range(1, n + 1)):
                return False
            return all(self._reaches_contact(moved(c)) for c in (change, change.then(away)))

        return search(a.human, a.spec, self.human_length, passes, params, r.instruction)

    def _reaches_contact(self, r: AlignmentRequest) -> bool:
        """ALIGNMENT's straight or via way to the stand-off passes, and the contact (zero gap, where
        the guarded insertion goes) has an IK solution from there: a request that only reaches the
        stand-off leaves the insertion's retargets at the edge of the workspace."""
        plan = self.alignment(r, ranked=False)
        if not plan.check.ok or plan.q is None:
            return False
        return self.executor.solve(shifted(plan.candidate, r.human, 0.0, r.offset), plan.q, posture=False) is not None
