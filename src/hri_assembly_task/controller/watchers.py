"""Watchers: the Controller's monitors, each turning an input into what the task does about it.

- the robot side: a reflex or franka's hold in a running task is an ERROR; a dry setpoint stream
  (the robot side stopped on its own: the Controller was late) a hold that clears once the robot
  plays the setpoints again; where the robot moved on its own (start, error recovery, its own
  stop), the desired state starts from what it played;
- motion capture: a body the state needs, lost, is a hold; a rejected frame is shown; the held
  profile leaving its grasp is an ERROR (mocap_input.MocapInput finds it);
- forces: PFL tripped is a hold and a back-off, cleared resumes (force.ForceSupervision);
- speed and separation in the solo states (separation.SeparationSupervision);
- a gripper failure is an ERROR that says during what.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..fsm import ACTIVE_STATES, SSM_STATES, State
from ..setpoint import StreamState
from .alerts import HOLD_CONTACT, HOLD_FEASIBILITY, HOLD_MOCAP, HOLD_STREAM, state_alert
from .motion import PLANNED_STATES
from .mocap_input import HeldProfileCheck
from .signals import ALERT_INFO, ALERT_WARN, ROBOT_MODE_REFLEX, ROBOT_STOPPED, RobotSample

if TYPE_CHECKING:
    from .coordinator import Controller

#: The tracked bodies a state cannot go on without (the held profile is watched from LIFT on).
NEEDED_BODIES: dict[State, tuple[str, ...]] = {
    State.LIFT: ("robot_profile",),
    State.REORIENTATION: ("robot_profile",),
    State.ALIGNMENT: ("robot_profile", "human_profile"),
    State.ASSEMBLY: ("robot_profile", "human_profile"),
}
_DRY = (int(StreamState.STOPPING), int(StreamState.HELD))


class Watchers:
    """The monitors of the robot side, motion capture, forces, separation and the gripper."""

    def __init__(self, controller: "Controller") -> None:
        self.c = controller
        self._robot_was_stopped = False
        self._last_ssm = -np.inf
        self._ssm_stopped_since: float | None = None   # [s] SSM has held the running motion stopped since

    def follow_robot_side(self, s: RobotSample) -> None:
        """Where the robot side moved on its own, the desired state starts from what it played:
        at the first sample, after an error recovery (where the brakes held the arm), and while
        its stream ran dry (its own stop: continuing from it, the next setpoint is taken up again)."""
        c = self.c
        stopped = s.robot_mode in ROBOT_STOPPED
        q_d = s.q if s.q_d is None else s.q_d
        if c.sample is None or (self._robot_was_stopped and not stopped):
            c.traj.reset(q_d)
        elif s.stream_state in _DRY and not stopped and s.q_d is not None:
            c.traj.reset(s.q_d, s.dq_d, s.ddq_d)
            c.traj.stop()
            c.jobs.cancel()
        self._robot_was_stopped = stopped

    def watch_robot(self, s: RobotSample) -> None:
        """The robot's own stops: a reflex or franka's hold in a running task is an ERROR; a dry
        setpoint stream (the robot side stopped on its own: this controller was late) a hold; after
        an error recovery the desired state starts from where the brakes held the arm."""
        c = self.c
        stopped = s.robot_mode in ROBOT_STOPPED
        running = c.state in ACTIVE_STATES or c.state is State.SAFE_HOLD
        if stopped and running:
            kind = "reflex" if s.robot_mode == ROBOT_MODE_REFLEX else "hold"
            c.error(f"the robot stopped with a {kind}: {s.errors or 'unknown error'}")
        elif s.stream_state in _DRY and running:
            c.hold_for(HOLD_STREAM, s.stream_message or "the robot side stopped: the setpoint stream ran dry")
        elif s.stream_state == int(StreamState.TRACKING) and HOLD_STREAM in c.holds.causes:
            c.release(HOLD_STREAM)
        c.operator.watch_recovery(s, stopped)

    def held_check(self) -> HeldProfileCheck | None:
        c = self.c
        if not c.holding_profile or c.ee_T_profile is None or c.sample is None:
            return None
        return HeldProfileCheck(c.ee_T_profile, c.ee_now(), c.now, c.force.last_pull)

    def after_frame(self, r: Any) -> None:
        c = self.c
        if r.event is not None:
            c.events.append((c.now, f"mocap {r.event.kind}: {r.event.message}"))
        if r.rejected is not None and c.state is not State.SAFE_HOLD:
            c.set_alert(f"{r.rejected}: not followed.", ALERT_WARN)
        if r.slip_error is not None:
            c.error(r.slip_error)

    def watch_mocap(self) -> None:
        c = self.c
        for event in c.mocap.monitor.poll(c.now):
            c.events.append((c.now, f"mocap {event.kind}: {event.message}"))
        if c.state not in ACTIVE_STATES:
            return
        for body in NEEDED_BODIES.get(c.state, ()):
            if not c.mocap.seen(body, c.now):
                c.hold_for(HOLD_MOCAP, c.mocap.lost_text(body, c.now))
                return

    def watch_force(self, s: RobotSample) -> None:
        """Power and force limiting: over the threshold, hold and back off; the force gone, resume."""
        c = self.c
        ev = c.force.update(s.F_ext, s.stamp)
        if ev.kind == "tripped" and (c.state in ACTIVE_STATES or c.state is State.SAFE_HOLD):
            if c.holds.back_off is None:
                insertion = c.alignment.insertion_direction() if c.state in (State.ALIGNMENT, State.ASSEMBLY) \
                    else None
                c.holds.back_off = c.force.approach_direction(c.traj.q_d, c.traj.dq_d, insertion)
                c.holds.backed_off = False
            c.hold_for(HOLD_CONTACT, ev.reason)
        elif ev.kind == "cleared":
            c.release(HOLD_CONTACT)

    def speed_and_separation(self, s: RobotSample) -> None:
        """SSM in the robot's solo states: the running motion's speed scale from the separation to
        the person's hand (at the motion-capture rate); full speed elsewhere."""
        c = self.c
        sep = c.separation
        if c.state not in SSM_STATES or not c.method.ssm:   # the thesis method has none
            sep.off()
            c.traj.set_speed_scale(1.0)
            self._ssm_stopped_since = None
            return
        if c.now - self._last_ssm < c.sup.ssm_period - 1e-9:
            return
        self._last_ssm = c.now
        hand = c.mocap.latest.get("human_hand") if c.mocap.seen("human_hand", c.now) else None
        held = c.ee_T_profile if c.holding_profile else None
        change = sep.update(None if hand is None else hand[1].translation, s.q, c.traj.nominal_dq, s.stamp, held)
        c.traj.set_speed_scale(sep.scale)
        self._replan_around_hand(None if hand is None else hand[1].translation, held)
        if change is None:
            return
        if change.regime == "stopped":
            c.set_alert(f"Speed and separation monitoring: {change.reason}. It goes on once the hand is "
                           "further away.", ALERT_WARN)
        elif change.previous == "stopped":
            c.set_alert(f"Speed and separation monitoring: going on ({change.reason}). "
                           + state_alert(c.state, c.spec), ALERT_INFO)
        c.events.append((c.now, f"ssm {change.regime}: {change.reason}"))

    def _replan_around_hand(self, hand: np.ndarray | None, held: Any) -> None:
        """A hand that stays on the way of a solo motion would hold it stopped for ever (or crawling
        ever slower toward it: SSM's scale falls with the room left): once SSM has stopped it, or
        slowed it to ``ssm_crawl_scale`` or less, for ``ssm_replan_after`` (the hand seen, a motion
        under way that plans ways), hold
        and first move away from the hand (solo.plan_escape) to where a way planned with SSM's full
        clearance can start, then plan the motion again from there (SAFE_HOLD's recheck: solo.replan),
        around the hand."""
        c = self.c
        sep = c.separation
        # Nearer the hand than any planned way goes (a way passing it at the planner's clearance is
        # slow there for a while, and then gets away: not stuck).
        stopped = (sep.regime == "stopped" or (sep.regime == "slowed" and sep.scale <= c.sup.ssm_crawl_scale)) \
            and sep.distance < sep.near_distance and hand is not None and c.segment_planned and not c.traj.done
        if not stopped:
            self._ssm_stopped_since = None
            return
        if self._ssm_stopped_since is None:
            self._ssm_stopped_since = c.now
        waited = c.now - self._ssm_stopped_since
        if waited < c.sup.ssm_replan_after or c.state not in PLANNED_STATES or not c.method.planned_ways \
                or c.jobs.busy:
            return
        # A goal that is itself near the hand is reached slowly, but reached: no way around it helps.
        assert hand is not None
        if sep.regime != "stopped" and sep.monitor.separation(hand, c.traj.target, held) < sep.near_distance:
            return
        self._ssm_stopped_since = None
        state = c.state
        c.hold_for(HOLD_FEASIBILITY, f"speed and separation monitoring has {sep.regime} the {state.value} motion "
                                     f"to {100 * sep.scale:.0f} % or less for {waited:.1f} s ({sep.closest or 'the arm'} "
                                     "near the person's hand): planning a way around the hand")
        c.holds.escape_pending = True
        c.events.append((c.now, f"ssm: replanning {state.value} around the hand after {waited:.1f} s stopped"))

    def gripper_failure(self, during: str | None) -> None:
        c = self.c
        if not (c.state in ACTIVE_STATES or c.state is State.SAFE_HOLD):
            return
        if during == "grasp":
            c.error("the grasp failed: gripper_node reported gripper_failure (the fingers closed on "
                       "nothing, or the gripper faulted)")
        elif c.holding_profile:
            c.error("gripper_node reported gripper_failure while holding the profile (it faulted, or "
                       "the profile left the fingers)")
        else:
            c.error("gripper_node reported gripper_failure (the gripper faulted)")
