"""ThesisAlignment: ALIGNMENT and ASSEMBLY as the thesis did them (5.2, Algorithms 7-8, Eq. 5.3,
Listing A.6), for the thesis method (hri_assembly_task.method); AlignmentPhase is ours.

- The target is Eq. 5.3's assembled pose itself (zero gap), from the latest motion-capture frame of
  the person's profile as it came (no filter, no wait for a still profile, no stand-off, no guarded
  insertion, no measured grasp: the target puts the nominal grasp's profile there, as the thesis'
  initAlignObject does with x_g; the feasibility check sees the profile as measured in the gripper).
- Every ``method.thesis.retarget_period`` (1 s) the IK is solved again for the target from the newest
  frame (seeded with the measured joints, as Listing A.6's ``set_q(arm_q)``) and a new segment of
  the fixed alignment duration (6 s) starts from the current desired state (q_d, dq_d, ddq_d), whether
  the profile moved or not.
- Listing A.6 ends ALIGNMENT when its segment runs to its end, which a segment replaced every second
  never does: the robot "reaches the final relative pose" as its velocities decay (6.3). ASSEMBLY
  begins once every desired joint velocity is below ``method.thesis.settled_velocity`` (6.3's still
  threshold), at least one retarget period after the first segment started. The retargets go on in
  ASSEMBLY: the thesis' robot stays in its alignment state, closing what is left of the gap ever
  more slowly, while the operator screws, until the operator's Assembly done.

Each target is still checked by the feasibility check (the safety layer stays on) except for the
held profile against the person's (collision_scene.HELD_HUMAN): that contact is the thesis'
target, and its joint-space way to it sweeps the held profile a few mm into the person's near the
end (exp1-exp7), which its robot met with compliance (6.3: F_x up to 15 N in ALIGNMENT), not with a
check; the thesis checks no profile against profile. A contact over PFL's threshold still holds and
backs off. A target or a way to it that the check refuses is
ERROR, as Listing A.6 has it for a target it cannot plan: the thesis has no other way to look for,
and nothing to wait for (ours holds and checks again as the person moves).
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Any, Mapping

import numpy as np
import pinocchio as pin

from ..adjust import AdjustRefused, AdjustResult
from ..fsm import State
from ..safety.collision_scene import HELD_HUMAN
from ..safety.feasibility import FeasibilityResult
from ..trajectory import TrajectoryError
from .alerts import HOLD_FEASIBILITY
from .alignment_phase import AlignmentPhase, Insertion
from .motion import AlignmentPlan, AlignmentRequest, CheckScene, RetargetPlan, RetargetRequest
from .signals import ALERT_WARN

if TYPE_CHECKING:
    from .coordinator import Controller


class ThesisAlignment(AlignmentPhase):
    """ALIGNMENT and ASSEMBLY of the thesis method (module docstring)."""

    def __init__(self, controller: "Controller", config: Mapping[str, Any]) -> None:
        super().__init__(controller, config)
        method = controller.method
        self.period = float(method.retarget_period)
        self.settled_velocity = float(method.settled_velocity)
        self._started: float | None = None        # [s] when the first segment started
        self._last_retarget = 0.0                 # [s] when the last retarget was asked for

    def scene(self, human: pin.SE3) -> CheckScene:
        """The Controller's ALIGNMENT scene with the held profile free to touch the person's (module docstring)."""
        sc = self.c.scene(State.ALIGNMENT, human)
        return replace(sc, allow=(*sc.allow, HELD_HUMAN))

    def ready_to_plan(self) -> bool:
        """The thesis plans at once, whether the person holds the profile still or not."""
        return True

    def adjust(self, step: tuple[float, ...]) -> AdjustResult:
        """The thesis has no operator adjustment: refused, saying so."""
        raise AdjustRefused("the thesis method has no adjustment of the alignment target")

    def step(self, state: State) -> None:
        """ALIGNMENT: plan, then retarget every period, on to ASSEMBLY once the motion has settled;
        ASSEMBLY: retarget every period."""
        c = self.c
        assert c.spec is not None and c.grasp is not None and c.sample is not None
        human = c.fresh_pose("human_profile")
        if human is None:
            if not c.segment_planned:
                c.set_alert("Present your profile: the robot does not see it.", ALERT_WARN)
            return
        if not c.segment_planned:
            self.plan()
            return
        if self._started is None:
            return
        if state is State.ALIGNMENT and c.now - self._started >= self.period and (
                c.traj.done or float(np.max(np.abs(c.traj.dq_d))) < self.settled_velocity):
            self.insertion = Insertion.CONTACT
            c.enter(State.ASSEMBLY)
            c.segment_planned = True
            return
        if not c.jobs.busy and c.now - self._last_retarget >= self.period - 1e-9:
            self._retarget_to(human)

    def plan(self) -> None:
        """Algorithm 7 (INITALIGNOBJECT) to Eq. 5.3's pose at zero gap: the approach whose IK solution
        is nearest the current joints among those that pass the check (controller.motion.alignment
        without its via points and planned ways)."""
        c = self.c
        assert c.spec is not None and c.grasp is not None
        human = c.fresh_pose("human_profile")
        if human is None:
            return
        self.depth, self.insertion, self._started = 0.0, Insertion.PLANNING, None
        req = AlignmentRequest(human, c.traj.q_d.copy(), c.spec, c.grasp, None, 0.0, self.scene(human), np.zeros(3))

        def done(p: AlignmentPlan) -> None:
            if not self._planned(p.check, "alignment motion"):
                return
            assert p.q is not None and p.target is not None
            c.approach = p.candidate.approach
            c.start_segment("alignment", p.target, p.q, p.scale)
            self.insertion = Insertion.APPROACH
            self._started = self._last_retarget = c.now

        c.submit("planning the alignment", "alignment", "alignment", req, done)
        c.segment_planned = True

    def _planned(self, check: FeasibilityResult, what: str) -> bool:
        """The job's verdict: ERROR when the check refused it (module docstring); in SAFE_HOLD (a
        recheck after another cause) as the Controller's plan_ok."""
        if not check.ok and self.c.state in (State.ALIGNMENT, State.ASSEMBLY):
            self.c.error(f"the thesis method's {what} failed the {check.check} check: {check.reason}")
            return False
        return self.c.plan_ok(check, what)

    def _retarget_to(self, human: pin.SE3) -> None:
        """Listing A.6's retarget: IK for the newest frame's target, a new fixed-duration segment from
        the current desired state."""
        c = self.c
        assert c.spec is not None and c.grasp is not None and c.approach is not None and c.sample is not None
        self._last_retarget = c.now
        version = c.mocap.human_version
        req = RetargetRequest(human, c.sample.q.copy(), c.traj.q_d.copy(), c.spec, c.grasp, c.approach, None, 0.0,
                              self.scene(human), np.zeros(3))

        def done(p: RetargetPlan) -> None:
            if not self._planned(p.check, "retarget to the person's profile"):
                return
            assert p.q is not None
            try:
                c.traj.retarget(p.q, velocity_scale=p.scale, min_duration=c.method.duration(State.ALIGNMENT))
            except TrajectoryError as e:
                c.hold_for(HOLD_FEASIBILITY, f"the retarget to the person's profile was refused: {e}")
                return
            c.target_pose = p.target
            c.segment_events += 1
            c.retargeted_frame = version

        c.submit("retargeting", "retarget", "retarget", req, done)
