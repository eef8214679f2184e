"""SoloMotions: the states in which the robot moves on its own or lets go (thesis 5.2, Algorithms
1-6): APPROACH, PRE_GRASP, GRASP, LIFT, REORIENTATION, RELEASE and RETREAT; the check of a running
path against the person's profile as it moves; the back-off after a contact.

Each motion state plans once (a job of controller.motion), starts the segment the job found, and
goes on when the segment has ended; a goal is kept across a hold, so a resumed state goes on toward
it. Targets are built from the planned pose at the end of the previous segment, not the measured
one, so tracking errors do not add up into the targets.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable

import pinocchio as pin

from ..fsm import State, next_state
from ..safety.feasibility import FeasibilityResult
from .alerts import HOLD_FEASIBILITY
from .motion import (ApproachPlan, ApproachRequest, BackOffPlan, BackOffRequest, EscapeRequest, PathCheckRequest, SegmentPlan,
                     SegmentRequest)
from .payload import NO_LOAD
from .signals import ALERT_INFO

if TYPE_CHECKING:
    from .coordinator import Controller

#: The solo states whose running path is checked again when the person's profile moves.
WATCHED_STATES = (State.APPROACH, State.PRE_GRASP, State.LIFT, State.REORIENTATION, State.RETREAT)


class SoloMotions:
    """The per-state handlers of the solo states."""

    def __init__(self, controller: "Controller") -> None:
        self.c = controller
        self._opened_for: float | None = None
        self._handlers: dict[State, Callable[[], None]] = {
            State.APPROACH: self._approach, State.PRE_GRASP: self._pre_grasp, State.GRASP: self._grasp,
            State.LIFT: self._lift, State.REORIENTATION: self._reorientation, State.RELEASE: self._release,
            State.RETREAT: self._retreat,
        }
        self._planners: dict[State, Callable[[], None]] = {
            State.APPROACH: self._plan_approach, State.PRE_GRASP: self._plan_pre_grasp, State.LIFT: self._plan_lift,
            State.REORIENTATION: self._plan_reorientation, State.RETREAT: self._plan_retreat,
        }

    def step(self, state: State) -> None:
        self._handlers[state]()

    def replan(self, state: State) -> bool:
        """Plan ``state``'s motion again (a feasibility hold's recheck); False if it has none."""
        planner = self._planners.get(state)
        if planner is None:
            return False
        planner()
        return True

    # ------------------------------------------------------------------ states

    def _approach(self) -> None:
        c = self.c
        if not c.segment_planned:
            if self._opened_for != c.state_since:   # once per entry, however long the plan waits
                c.gripper.send("open", "home_reached", c.now)
                self._opened_for = c.state_since
            self._plan_approach()
            return
        finished = c.segment_finished()
        if not c.gripper_waiting(blocking=finished) and finished:   # polled on the way: retries, timeout
            c.enter(State.PRE_GRASP)

    def _pre_grasp(self) -> None:
        self._planned_then(self._plan_pre_grasp, State.GRASP)

    def _grasp(self) -> None:
        # Listing A.3: command the grasp, wait for grasp_reached; then the profile must be in the
        # gripper where the grasp put it (motion capture, the arm at rest); then the robot is told
        # the profile's nominal load (libfranka's setLoad) and the lift waits until it has it.
        c = self.c
        if not c.segment_planned:
            c.gripper.send("grasp", "grasp_reached", c.now)
            c.segment_planned = True
        elif not c.gripper_waiting() and c.state is State.GRASP:
            assert c.spec is not None
            if not c.holding_profile:
                if c.measure_grasp("the gripper closed, but the profile is not between the fingers"):
                    c.holding_profile = True
                    assert c.ee_T_profile is not None
                    c.payload.set(c.payload.held_load(c.ee_T_profile), c.now)
            elif not self._load_waiting() and c.state is State.GRASP:
                c.enter(next_state(c.spec, State.GRASP))

    def _load_waiting(self) -> bool:
        """True while a load change is outstanding (ERROR once it failed; the alert says so after
        announce_wait_after)."""
        c = self.c
        w = c.payload.wait(c.now)
        if w.error is not None:
            c.error(w.error)
        elif w.waiting and c.now - c.state_since > c.announce_after and "Waiting for the robot" not in c.alert:
            c.set_alert("Waiting for the robot to take the held load (set_load).", ALERT_INFO)
        return w.waiting

    def _lift(self) -> None:
        assert self.c.spec is not None
        self._planned_then(self._plan_lift, next_state(self.c.spec, State.LIFT))

    def _reorientation(self) -> None:
        self._planned_then(self._plan_reorientation, State.ALIGNMENT)

    def _release(self) -> None:
        c = self.c
        if not c.segment_planned:
            c.holding_profile = False
            c.gripper.send("open", "home_reached", c.now)
            c.segment_planned = True
        elif not c.gripper_waiting() and c.state is State.RELEASE:
            # The profile is the person's (screwed to theirs): the robot carries no load any more.
            c.payload.set(NO_LOAD, c.now)
            if not self._load_waiting() and c.state is State.RELEASE:
                c.enter(State.RETREAT)

    def _retreat(self) -> None:
        self._planned_then(self._plan_retreat, State.DONE)

    def _planned_then(self, plan: Callable[[], None], after: State) -> None:
        if not self.c.segment_planned:
            plan()
        elif self.c.segment_finished():
            self.c.enter(after)

    # ------------------------------------------------------------------ planning

    def _plan_approach(self) -> None:
        # Algorithm 3: q_start, the grasp QP (Algorithm 2), INITPICKOBJECT (Algorithm 1).
        c = self.c
        assert c.spec is not None
        profile = c.fresh_pose("robot_profile")
        if profile is None:
            c.wait_for_mocap("robot-held profile")
            return
        req = ApproachRequest(profile, c.executor.position_grasp(c.spec), c.traj.q_d.copy(), c.scene(State.APPROACH))

        def done(plan: ApproachPlan) -> None:
            if not c.plan_ok(plan.check, "approach motion"):
                return
            assert plan.q is not None
            c.grasp = plan.grasp
            c.start_segment("approach", plan.pose, plan.q if plan.segment is None else plan.segment, None)

        c.submit("planning the approach", "pose", "approach", req, done)
        c.segment_planned = True

    def _plan_pre_grasp(self) -> None:
        # Algorithm 4: down 0.20 m keeping the orientation.
        ee = self.c.planned_ee()
        self._plan_segment("pre-grasp", State.PRE_GRASP, lambda: self.c.executor.pre_grasp_pose(ee), cartesian=True)

    def _plan_lift(self) -> None:
        # Algorithm 5: up 0.15 m (more before a REORIENTATION).
        ee, spec = self.c.planned_ee(), self.c.spec
        self._plan_segment("lift", State.LIFT, lambda: self.c.executor.lift_pose(ee, spec), cartesian=True)

    def _plan_reorientation(self) -> None:
        # Algorithm 6 (INITVERTICALOBJECT).
        c = self.c
        assert c.spec is not None
        profile = c.fresh_pose("robot_profile")
        if profile is None:
            c.wait_for_mocap("robot-held profile")
            return
        ee, spec = c.planned_ee(), c.spec
        # Straight (position on a line, orientation by slerp): a joint-space swing of the 330 mm
        # profile to vertical dips its end into the table.
        self._plan_segment("reorientation", State.REORIENTATION, lambda: c.executor.vertical_pose(profile, ee, spec),
                           posture=True, cartesian=True, joint_fallback=True)

    def _plan_retreat(self) -> None:
        # Back out along the approach axis, clear of the assembled profiles.
        ee = self.c.planned_ee()
        self._plan_segment("retreat", State.RETREAT, lambda: self.c.executor.retreat_poses(ee), near_person=True,
                           cartesian=True)

    def _plan_segment(self, what: str, state: State, pose_fn: Callable[[], pin.SE3 | list[pin.SE3]],
                      posture: bool = False, near_person: bool = False, cartesian: bool = False,
                      joint_fallback: bool = False) -> None:
        """Plan ``state``'s motion to the pose(s) ``pose_fn`` builds (geometry only, on the cycle;
        kept as the state's goal for a resume), check it, and start it if it passes, else hold."""
        c = self.c
        cartesian = cartesian and c.method.straight_segments   # the thesis method: a joint segment to the IK goal
        if state not in c.goals:
            c.goals[state] = pose_fn()
        goal = c.goals[state]
        speed = min(c.traj.cartesian.max_speed, c.motion.tool_speed) if near_person and cartesian else None
        req = SegmentRequest(what, state, goal if isinstance(goal, pin.SE3) else tuple(goal), c.traj.q_d.copy(),
                             c.scene(state), posture, near_person, cartesian, joint_fallback, speed)

        def done(plan: SegmentPlan) -> None:
            if not c.plan_ok(plan.check, f"{what} motion"):
                return
            assert plan.motion is not None
            c.start_segment(what, plan.goal, plan.motion, plan.scale)

        kind = "straight" if cartesian else "pose"
        c.submit(f"planning the {'straight ' if cartesian else ''}{what} {'segment' if cartesian else 'pose'}", kind,
                 "segment", req, done)
        c.segment_planned = True

    # ------------------------------------------------------------------ while moving, and after a contact

    def watch_path(self) -> None:
        """During a solo or retreat motion: when the person's profile has moved, check the rest of
        the path against where it is now (off the cycle, at most every recheck_period)."""
        c = self.c
        if c.state not in WATCHED_STATES or c.jobs.busy or c.traj.done or not c.segment_planned:
            return
        if not c.holds.recheck_due(c.now, c.mocap.latest):
            return
        state, path = c.state, c.traj.path(c.sup.path_samples)
        scene = c.scene(state)

        def done(check: FeasibilityResult) -> None:
            if not check.ok and c.state is state:
                c.hold_for(HOLD_FEASIBILITY, f"the rest of the {state.value} motion failed the {check.check} "
                                             f"check: {check.reason}")

        c.submit("checking the rest of the path", "path_check", "path_check", PathCheckRequest(path, scene), done)

    def plan_escape(self) -> None:
        """SSM held the motion by the person's hand (watchers): a way away from it (motion.escape),
        then the held state's motion planned again from there (the hold's recheck)."""
        c = self.c
        c.holds.escape_pending = False
        held = c.holds.held_from
        assert held is not None
        req = EscapeRequest(c.traj.q_d.copy(), c.scene(held))

        def done(plan: BackOffPlan) -> None:
            c.holds.force_recheck = True
            if plan.segment is None or c.state is not State.SAFE_HOLD:
                c.events.append((c.now, f"no way away from the hand: {plan.check.reason}"))
                return
            c.start_segment("way away from the hand", c.kin.forward_kinematics(plan.segment.q[-1]), plan.segment, None)
            c.events.append((c.now, "moving away from the person's hand"))

        c.submit("moving away from the person's hand", "back_off", "escape", req, done)

    def plan_back_off(self, held: State) -> None:
        """Once stopped after a contact: a straight segment back_off_distance away from it
        (pfl.back_off_pose, along -approach), checked like any motion; none when it is not feasible."""
        c = self.c
        assert c.holds.back_off is not None
        c.holds.backed_off = True
        seed = c.traj.q_d.copy()
        goal = c.force.back_off_pose(c.kin.forward_kinematics(seed), c.holds.back_off)
        req = BackOffRequest(goal, seed, c.scene(held))

        def done(plan: BackOffPlan) -> None:
            if plan.segment is None or not plan.check.ok or c.state is not State.SAFE_HOLD:
                c.events.append((c.now, f"no back-off: {plan.check.reason}"))
                return
            c.start_segment("back-off", goal, plan.segment, None)

        c.submit("planning the back-off", "back_off", "back_off", req, done)


