"""Controller: the coordinator of the task (the thesis' Controller class, Appendix A), no ROS.

Once per supervision cycle (250 Hz by default) the ROS node hands it the robot's sample; it applies
the operator's commands, watches the robot, motion capture and the forces, takes the planning jobs'
results, steps the state machine of 5.2 (hri_assembly_task.fsm) through the phase that owns the
state, scales the running segment for speed and separation, and answers with the setpoint stream's
next message: the committed samples of this cycle and a preview beyond (hri_assembly_task.setpoint).
The robot side runs the joint impedance law (Eq. 3.4, 3.5) on it at 1 kHz.

Its parts, each in its own module (docs/architecture.md has the map):
- ``solo.SoloMotions``: APPROACH, PRE_GRASP, GRASP, LIFT, REORIENTATION, RELEASE, RETREAT;
- ``alignment_phase.AlignmentPhase``: ALIGNMENT (stand-off, guarded insertion) and ASSEMBLY; with the
  thesis method (``method``: hri_assembly_task.method, the strategy the parts ask) ``thesis_alignment.ThesisAlignment``;
- ``motion.MotionPlanning`` and ``jobs.JobRunner``: the planning jobs, with honest planning time;
- ``holds.HoldSupervisor``: SAFE_HOLD's causes and rechecks; ``operator.OperatorCommands``: Start,
  Stop, Resume, Reset, Assembly done;
- ``mocap_input.MocapInput``, ``force.ForceSupervision``, ``separation.SeparationSupervision``,
  ``gripper_link.GripperLink``, ``payload.PayloadLink`` (the held load, set_load): the inputs and monitors;
- ``stream.SetpointStreamer``: the setpoint stream.

Safe hold and errors (thesis 3.4 promises the hold; its code had only ERROR): SAFE_HOLD holds the
robot still (a jerk-limited stop) for one or more causes (alerts.HOLD_*: operator, feasibility,
motion_capture, contact, robot_stream, planning), each with its reason in the alert, and goes back
to the state it stopped in once every cause has cleared. ERROR, left only by the operator's Reset,
is for what cannot clear by itself: a reflex or hold of the robot, a gripper failure, a grasp that
closed on nothing, the held profile pulled out of the gripper, a trajectory that cannot be
initialised, a planning job that raised.
"""

from __future__ import annotations

import logging
from collections import deque
from typing import Any, Callable, Mapping, Sequence

import numpy as np
import pinocchio as pin

from ..config import JointLimits
from ..fsm import ACTIVE_STATES, COLLABORATIVE_STATES, SSM_STATES, State, progress
from ..kinematics import KinematicsSolver
from ..method import Method, configured
from ..planning import InlinePlanner, JobCall, ProcessPlanner, ThreadPlanner
from ..safety.collision_scene import FINGERS_ROBOT_PROFILE
from ..safety.feasibility import FeasibilityResult
from ..setpoint import SetpointMode, StreamParams
from ..subtasks import GraspInfo, resting_on_table
from ..task import TaskSpec, profiles_from_config
from ..trajectory import JointTrajectory, SampledSegment, TrajectoryError
from .alerts import HOLD_FEASIBILITY, HOLD_PLANNING, state_alert
from .alignment_phase import AlignmentPhase
from .thesis_alignment import ThesisAlignment
from .force import ForceSupervision
from .gripper_link import GripperLink, GripperLinkParams
from .hold_phase import HoldPhase
from .holds import HoldSupervisor, SupervisionParams
from .jobs import JobOutcome, JobRunner, PlanningTimeParams
from .mocap_input import MocapInput
from .motion import CheckScene, MotionPlanning
from .operator import OperatorCommands
from .payload import PayloadLink
from .planned_ways import OUT_OF_TIME
from .separation import SeparationSupervision
from .signals import (ALERT_ERROR, ALERT_INFO, ALERT_WARN, MODE_NONE, MODE_PFL, MODE_SRMS, MODE_SSM,
                      ROBOT_STOPPED, CycleOutput, RobotSample, Status)
from .solo import SoloMotions
from .watchers import Watchers
from .stream import SetpointStreamer

log = logging.getLogger("hri_assembly_task.controller")

#: Pair groups of the collision scene a state's motion may touch on purpose (the fingers straddle
#: the robot's profile when they go down around it; opened after RELEASE they clear it by 32 mm a side, and
#: RETREAT's way out, planned or straight, must keep them off it: a way that dragged them across the
#: released profile pushed it 2 cm, 105 N, in rob_hL_lean20_toward).
ALLOWED_CONTACTS: dict[State, tuple[str, ...]] = {
    State.PRE_GRASP: (FINGERS_ROBOT_PROFILE,),
}
#: States whose motions keep away from the person's hand (CheckScene.hand).
HAND_CHECKED_STATES = SSM_STATES | {State.RETREAT}
#: States in which the gripper holds the robot's profile (the held profile is then part of the checks).
HOLDING_STATES = frozenset({State.LIFT, State.REORIENTATION, State.ALIGNMENT, State.ASSEMBLY})


def make_planner(planner: Any, config: Mapping[str, Any], motion: MotionPlanning) -> Any:
    """The planner a name stands for (or the object itself), bound to ``motion``."""
    if isinstance(planner, str) or planner is None:
        kinds = {"inline": InlinePlanner, "thread": ThreadPlanner}
        name = planner or "inline"
        if name == "process":
            return ProcessPlanner(config)
        if name not in kinds:
            raise ValueError(f"planner: {name!r} is not inline, thread or process")
        planner = kinds[name]()
    planner.bind(motion)
    return planner


def safety_mode(state: State) -> int:
    """TaskInfo's safety mode in ``state``: PFL while collaborating, SRMS in a hold, SSM in the solo states."""
    if state in COLLABORATIVE_STATES:
        return MODE_PFL
    if state is State.SAFE_HOLD:
        return MODE_SRMS
    return MODE_SSM if state in SSM_STATES else MODE_NONE


class Controller:
    """The assembly task's controller, stepped once per supervision cycle.

    Args:
        config: the package configuration (load_config()).
        kinematics: a KinematicsSolver (made from the config if None).
        planner: where planning jobs run: "inline" (default), "thread", "process" (planning.*Planner),
            or a planner object.
        deterministic: lockstep: wait for a job at its due cycle (real time: use it once it is ready).
        mode: the law the robot side runs on the setpoints (impedance, Eq. 3.4; or position).
    """

    def __init__(self, config: Mapping[str, Any], kinematics: KinematicsSolver | None = None, planner: Any = None,
                 deterministic: bool = True, mode: str = "impedance") -> None:
        config = configured(config)   # the method's overlay (hri_assembly_task.method): the thesis' plain IK
        self.cfg = config
        self.method = Method.from_config(config)
        c = config.controller
        self.dt = float(c.dt)
        self.stream_params = StreamParams.from_config(config)
        self.period = self.stream_params.period
        self.limits = JointLimits.from_config(config)
        self.kin = kinematics or KinematicsSolver(config=config)
        self.mocap_max_age = float(c.mocap_max_age)
        self.mocap_wait = float(c.mocap_wait)
        self.announce_after = float(c.announce_wait_after)
        self.sup = SupervisionParams.from_config(config)
        self._build_parts(config, planner, deterministic, mode)
        self.state = State.IDLE
        self.previous_state = State.IDLE
        self.spec: TaskSpec | None = None
        self.cycle = -1
        self.now = 0.0
        self.sample: RobotSample | None = None
        self.grasp: GraspInfo | None = None
        self.approach: str | None = None
        self.ee_T_profile: pin.SE3 | None = None
        self.target_pose: pin.SE3 | None = None
        self.alert, self.alert_level = state_alert(State.IDLE, None), ALERT_INFO
        self.segment_planned = False
        self.state_since = 0.0
        self.goals: dict[State, Any] = {}       # a state's goal, kept across a hold so it resumes toward it
        self.holding_profile = False
        self.calibration_error: str | None = None
        self.recovery_requests: deque[str] = deque()   # error recoveries asked of the robot; the node calls them
        self.events: deque[tuple[float, str]] = deque(maxlen=1000)   # (time [s], what happened)
        self.segment_events = 0
        self.retargeted_frame = 0                # the frame the active alignment target was made from

    def _build_parts(self, config: Mapping[str, Any], planner: Any, deterministic: bool, mode: str) -> None:
        # The planning jobs get a solver (Pinocchio model and data) of their own: they run off the cycle.
        self.motion = MotionPlanning.from_config(config)
        self.plan_kin, self.executor, self.checker = self.motion.kin, self.motion.executor, self.motion.checker
        self.robot_geom, self.human_geom = profiles_from_config(config)
        self.traj = JointTrajectory.from_config(config, self.limits, self.dt)
        self.jobs = JobRunner(make_planner(planner, config, self.motion), self.period,
                              PlanningTimeParams.from_config(config), deterministic)
        self.holds = HoldSupervisor(self.sup)
        self.hold_phase = HoldPhase(self)
        self.mocap = MocapInput(config)
        self.force = ForceSupervision(config, self.kin)
        self.separation = SeparationSupervision(self.kin, config, self.robot_geom, self.human_geom)
        self.gripper = GripperLink(GripperLinkParams.from_config(config))
        self.payload = PayloadLink(config, self.kin)
        self.streamer = SetpointStreamer(self.traj, self.stream_params, SetpointMode[mode.upper()],
                                         1 if deterministic else int(config.stream.realtime_commit_cycles))
        self.solo = SoloMotions(self)
        self.alignment = (ThesisAlignment if self.method.thesis else AlignmentPhase)(self, config)
        self.operator = OperatorCommands(self)
        self.watch = Watchers(self)

    # ================================================================== inputs

    def command(self, command: str, spec: TaskSpec | None = None) -> None:
        """Queue an operator command (TaskInfo.command); applied at the next cycle."""
        self.operator.queue(command, spec)

    def adjust_alignment(self, step_m: Sequence[float]) -> None:
        """Queue a step [m, panda_link0] of the alignment target's offset (TaskInfo CMD_ADJUST; operator.py)."""
        self.operator.queue_adjust(step_m)

    def on_gripper_handshake(self, command: str) -> None:
        """gripper_node acknowledged ``command`` (/gripper_node/handshake)."""
        self.gripper.on_handshake(command)

    def on_gripper_feedback(self, feedback: str) -> None:
        """gripper_node's feedback (home_reached, close_reached, grasp_reached, gripper_failure)."""
        self.gripper.on_feedback(feedback)

    @property
    def gripper_outbox(self) -> Any:
        """The commands for gripper_node, in order (the node publishes and empties it)."""
        return self.gripper.outbox

    def on_mocap(self, body: str, pose: pin.SE3, stamp: float) -> None:
        """A motion-capture frame of ``body`` in panda_link0, captured at ``stamp`` [s]."""
        self.watch.after_frame(self.mocap.pose(body, pose, stamp, self.watch.held_check()))

    def on_mocap_frame(self, body: str, position: Sequence[float], quaternion: Sequence[float], stamp: float,
                       base_T_mocap: pin.SE3) -> None:
        """A raw frame as the message has it (position [m], quaternion x, y, z, w in the
        motion-capture frame), brought into panda_link0 by ``base_T_mocap`` (the calibration,
        thesis 5.1.3) once valid; NaN and non-unit quaternions are rejected with their message."""
        self.watch.after_frame(self.mocap.frame(body, position, quaternion, stamp, base_T_mocap,
                                                self.watch.held_check()))

    def on_contact_force(self, force: float, stamp: float) -> None:
        """The contact force between the two profiles [N] (franka_sim's ground truth, simulation only)."""
        self.force.on_contact_force(force, stamp)

    def set_calibration_error(self, reason: str | None) -> None:
        """The motion-capture calibration (world -> panda_link0) is missing (``reason``) or there
        (None): without it nothing starts, and the operator is told why."""
        if reason == self.calibration_error:
            return
        self.calibration_error = reason
        if reason is not None:
            self.set_alert(f"Motion capture cannot be used: {reason}. Start is refused until it is published.",
                           ALERT_ERROR)
        elif self.state is State.IDLE:
            self.set_alert(state_alert(State.IDLE, None), ALERT_INFO)

    @property
    def human_frames(self) -> int:
        """Frames of the person's profile taken so far."""
        return self.mocap.human_version

    # ================================================================== outputs

    def status(self) -> Status:
        step, steps = progress(self.spec, self.holds.held_from if self.state is State.SAFE_HOLD else self.state)
        mode = safety_mode(self.state)
        alert = self.alert
        job = self.jobs.job
        if job is not None and self.jobs.running_for() > self.announce_after:
            # Said within a second of waiting, also while a lockstep cycle waits for the job.
            alert = f"{alert} (Waiting for planning: {job.what}, {self.jobs.running_for():.1f} s so far.)"
        return Status(self.state, self.previous_state, step, steps, alert, self.alert_level, mode, self.spec,
                      tuple(self.holds.causes.items()), self.traj.speed_scale, tuple(self.alignment.offset))

    # ================================================================== the cycle

    def update(self, sample: RobotSample) -> CycleOutput:
        """One supervision cycle for the robot's sample; the setpoint stream's next message."""
        self.cycle = int(round(sample.stamp / self.period))
        self.now = float(sample.stamp)
        if self.sample is None and sample.robot_mode in ROBOT_STOPPED:
            self.set_alert(f"The robot is stopped ({sample.errors or 'no reason given'}): it is recovered "
                           "when you press Start. Nothing moves before.", ALERT_WARN)
        self.watch.follow_robot_side(sample)
        self.sample = sample
        self.streamer.commit()
        self.watch.watch_robot(sample)
        self.operator.apply()
        self.watch.watch_mocap()
        self.watch.watch_force(sample)
        self._poll_job()
        self._step_state()
        self.watch.speed_and_separation(sample)
        return self.streamer.finish(sample.stamp, self.kin)

    def _step_state(self) -> None:
        for cmd in self.gripper.take_failures():
            self.watch.gripper_failure(cmd)
        if self.state in ACTIVE_STATES:
            phase = self.alignment if self.state in (State.ALIGNMENT, State.ASSEMBLY) else self.solo
            phase.step(self.state)
            if self.state in ACTIVE_STATES:
                self.solo.watch_path()
        elif self.state is State.SAFE_HOLD:
            self.hold_phase.step()

    # ================================================================== transitions

    def enter(self, state: State, resume: bool = False) -> None:
        self.previous_state, self.state = self.state, state
        self.state_since = self.now
        self.segment_planned = False
        self.jobs.cancel()
        if not resume:
            self.goals.pop(state, None)
        self.events.append((self.now, state.value))
        alert = state_alert(state, self.spec)
        if alert:
            self.set_alert(("Resumed: " if resume else "") + alert, ALERT_INFO)

    def error(self, reason: str) -> None:
        """ERROR (thesis 5.2): stop, say why, wait for the operator's reset."""
        where = self.holds.held_from if self.state is State.SAFE_HOLD and self.holds.held_from else self.state
        self.stand_still()
        self.holds.clear()
        self.holding_profile = False
        self.gripper.cancel()
        self.enter(State.ERROR)
        self.set_alert(f"ERROR in {where.value}: {reason}. Check the scene, then press Reset.", ALERT_ERROR)

    def stand_still(self) -> None:
        """Stand still where the desired motion is now (a jerk-limited stop)."""
        self.traj.stop()
        self.jobs.cancel()

    def set_alert(self, text: str, level: int) -> None:
        self.alert, self.alert_level = text, level

    # ================================================================== safe hold

    def hold_for(self, cause: str, reason: str) -> None:
        """Hold still for ``cause`` (alerts.HOLD_*), saying why; more causes may add up (hold_phase.py)."""
        self.hold_phase.hold_for(cause, reason)

    def release(self, cause: str) -> None:
        """``cause`` has cleared: resume the state the hold came from once no cause is left and the arm stands."""
        self.hold_phase.release(cause)

    @property
    def idle(self) -> bool:
        """No job running and the desired motion at rest."""
        return not self.jobs.busy and self.traj.done

    def plan_ok(self, check: FeasibilityResult, what: str) -> bool:
        """A planning job's verdict: hold when it failed; in SAFE_HOLD (a recheck) a pass resumes
        the state, and the caller then starts the motion it planned."""
        if not check.ok:
            cause = HOLD_PLANNING if check.check == OUT_OF_TIME else HOLD_FEASIBILITY   # out of time: again anyway
            self.hold_for(cause, f"the {what} failed the {check.check} check: {check.reason}")
            return False
        if self.state is State.SAFE_HOLD:
            self.release(HOLD_FEASIBILITY)
            if self.state is State.SAFE_HOLD:
                return False   # another cause still holds: planned again when it resumes
            self.segment_planned = True
        return True

    def gripper_waiting(self, blocking: bool = True) -> bool:
        """True while a gripper command is outstanding (ERROR once waiting has failed). When the
        state waits for nothing else (``blocking``), after announce_wait_after the alert says so."""
        w = self.gripper.wait(self.now)
        if w.error is not None:
            self.error(w.error)
        elif blocking and w.waiting and w.waited > self.announce_after and "Waiting for the gripper" not in self.alert:
            self.set_alert(w.text, ALERT_INFO)
        return w.waiting

    # ================================================================== jobs

    def submit(self, what: str, kind: str, method: str, request: Any, on_done: Callable[[Any], None]) -> None:
        """Run MotionPlanning.<method>(request) as a planning job (jobs.JOB_KINDS ``kind``); ``on_done``
        takes its result."""
        self.jobs.submit(what, kind, JobCall(method, request), on_done, self.cycle)

    def _poll_job(self) -> None:
        outcome: JobOutcome | None = self.jobs.poll(self.cycle)
        if outcome is None:
            return
        job = outcome.job
        held = self.holds.held_from
        where = f"{held.value} (held)" if self.state is State.SAFE_HOLD and held is not None else self.state.value
        if outcome.failure == "raised":
            log.error("planning job '%s' in %s raised:\n%s", job.what, where, outcome.trace)
            self.error(f"{job.what} failed: {outcome.message}")
        elif outcome.failure == "overran":
            log.warning("planning job '%s' in %s overran: %s", job.what, where, outcome.message)
            self.hold_for(HOLD_PLANNING, f"{job.what} in {where} was abandoned: {outcome.message}")
            self.holds.last_check = self.now
        else:
            job.on_done(outcome.result)

    # ================================================================== shared by the phases

    def scene(self, state: State, human: pin.SE3 | None = None) -> CheckScene:
        """What a check of ``state``'s motion sees, taken now on the cycle: the held profile, both
        profiles' last accepted poses, the contacts the state may make, the hand where SSM watches it."""
        latest = self.mocap.latest
        if human is None and "human_profile" in latest:
            human = latest["human_profile"][1]
        robot = latest["robot_profile"][1] if "robot_profile" in latest else None
        held = self.ee_T_profile if state in HOLDING_STATES else None
        # A later check is due when what this one saw has moved: the person's profile, and the
        # robot's while it lies free (held, it moves with the gripper and is part of the robot).
        watched = ("human_profile",) if held is not None else ("human_profile", "robot_profile")
        # The hand where SSM watches it, and in RETREAT, which backs out beside the hand holding the
        # assembly (PFL there, no SSM: the way out must still not run into it).
        hand = latest["human_hand"][1].translation.copy() \
            if self.method.ssm and state in HAND_CHECKED_STATES and self.mocap.seen("human_hand", self.now) else None
        # In SAFE_HOLD, a way planned around the hand is planned again when the hand has moved (a failed
        # one may pass then); a running path's recheck (solo.watch_path) is against the profiles only.
        watched += ("human_hand",) if hand is not None and self.state is State.SAFE_HOLD else ()
        self.holds.checked(self.now, {b: latest[b][1] for b in watched if b in latest})
        return CheckScene(held, human, robot, ALLOWED_CONTACTS.get(state, ()), hand)

    def start_segment(self, what: str, pose: pin.SE3, motion: np.ndarray | SampledSegment,
                      velocity_scale: float | None) -> None:
        """Start a joint segment to ``motion`` (or follow a straight sampled one) reaching ``pose``,
        lasting the method's fixed duration of this state's segment if it has one; ERROR if refused."""
        try:
            if isinstance(motion, SampledSegment):
                self.traj.follow(motion)
            else:
                self.traj.plan(motion, velocity_scale=velocity_scale, min_duration=self.method.duration(self.state))
        except TrajectoryError as e:
            self.error(f"the {what} trajectory could not be initialised: {e}")
            return
        self.target_pose = pose
        self.segment_events += 1

    def segment_finished(self) -> bool:
        return self.segment_planned and self.idle

    def planned_ee(self) -> pin.SE3:
        """The end-effector pose at the end of the active segment (the intended pose, not the measured)."""
        return self.kin.forward_kinematics(self.traj.target)

    def ee_now(self) -> pin.SE3:
        """The measured end-effector pose (O_T_EE, else FK of the measured joints)."""
        assert self.sample is not None
        s = self.sample
        return s.O_T_EE if s.O_T_EE is not None else self.kin.forward_kinematics(s.q)

    def fresh_pose(self, body: str) -> pin.SE3 | None:
        return self.mocap.fresh(body, self.now, self.mocap_max_age)

    def wait_for_mocap(self, what: str) -> None:
        """A state that needs a body motion capture does not see: wait a little, then ERROR."""
        if self.now - self.state_since > self.mocap_wait:
            self.error(f"the {what} is not seen by motion capture")
        else:
            self.set_alert(f"Waiting for motion capture of the {what}.", ALERT_WARN)

    def measure_grasp(self, what: str) -> bool:
        """The held profile's pose in the end-effector frame, from motion capture with the arm at
        rest; False (and ERROR, saying ``what``) when it is not seen or far from the planned grasp."""
        assert self.grasp is not None
        profile = self.fresh_pose("robot_profile")
        if profile is None:
            self.error("the robot-held profile is not seen by motion capture")
            return False
        if self.state is State.GRASP:
            # Still lying on the table: its height and tilt are the table's, not what motion capture
            # through the calibration says (subtasks.resting_on_table).
            profile = resting_on_table(profile, self.robot_geom.height)
        measured, off = self.mocap.grasp_in_gripper(self.ee_now(), profile, self.grasp.ee_T_profile)
        if measured is None:
            self.error(f"{what}: {off}")
            return False
        self.ee_T_profile = measured
        return True

    def begin(self, spec: TaskSpec) -> None:
        """A new task from APPROACH."""
        self.spec = spec
        self.grasp, self.approach, self.target_pose, self.ee_T_profile = None, None, None, None
        self.goals.clear()
        self.holds.clear()
        self.holding_profile = False
        self.force.reset()
        self.separation.reset()
        self.alignment.reset_adjust()
        self.enter(State.APPROACH)
