"""Controller: the task logic of the thesis' Controller class (Appendix A, Listings A.1-A.6), no ROS.

The ROS node (hri_assembly_task.ros.controller_node) feeds it the robot's 1 kHz samples, the
motion-capture frames in panda_link0, the operator's commands and gripper_node's feedback, and sends
what it returns: the joint torque command, the gripper commands and the status for the GUI. Every
sample it steps the state machine of 5.2 (hri_assembly_task.fsm), advances the active Ruckig segment
and computes the joint impedance torque (Eq. 3.4, 3.5).

Beyond the thesis:
- the target in ALIGNMENT and ASSEMBLY follows every motion-capture frame (the thesis retargeted
  at 1 Hz and names the lag as its first limit), filtered so hand tremor is not followed;
- the tool speed is capped near the person (ISO 10218-1 reduced speed);
- planning (IK, target construction) runs off the control tick as jobs (hri_assembly_task.planning);
- after ASSEMBLY the operator's "assembly done" opens the gripper and the robot backs away;
- Stop / Resume hold the robot (SAFE_HOLD) and continue from the state it stopped in.
"""

from __future__ import annotations

import concurrent.futures as cf
from collections import deque
from dataclasses import dataclass, field, replace
from typing import Any, Callable, Mapping

import numpy as np
import pinocchio as pin

from .config import JointLimits
from .control import JointImpedanceController
from .fsm import ACTIVE_STATES, COLLABORATIVE_STATES, State, next_state, progress
from .kinematics import KinematicsSolver
from .planning import InlinePlanner
from .safety.pfl import GuardedApproach, PFLParams
from .subtasks import GraspInfo, SubtaskExecutor
from .task import TaskSpec, TaskSpecError, presentation_instruction, profiles_from_config
from .tracking import PoseFilter
from .trajectory import JointTrajectory, SampledSegment, TrajectoryError, tool_speed_scale

ALERT_NONE, ALERT_INFO, ALERT_WARN, ALERT_ERROR = 0, 1, 2, 3
MODE_NONE = "none"
MODE_SSM = "speed_and_separation_monitoring"
MODE_PFL = "power_and_force_limiting"
MODE_SRMS = "safety_rated_monitored_stop"


@dataclass
class RobotSample:
    """One 1 kHz sample of the robot's state (FrankaState)."""

    stamp: float                 # [s]
    q: np.ndarray                # [rad]
    dq: np.ndarray               # [rad/s]
    tau_J: np.ndarray            # measured torque [Nm]
    O_T_EE: pin.SE3 | None = None
    F_ext: np.ndarray = field(default_factory=lambda: np.zeros(6))  # [N, Nm] in panda_link0
    robot_mode: int = 1          # FrankaState.ROBOT_MODE_*
    errors: str = ""


@dataclass
class ControlOutput:
    """What the controller commands for one sample, and the desired state behind it."""

    tau: np.ndarray              # gravity-free torque [Nm]
    q_d: np.ndarray
    dq_d: np.ndarray
    ddq_d: np.ndarray
    ee_pose_d: pin.SE3


@dataclass(frozen=True)
class Status:
    """The controller's status for the GUI (TaskInfo)."""

    state: State
    previous_state: State
    step: int
    steps: int
    alert: str
    alert_level: int
    collaborative_mode: str
    spec: TaskSpec | None


ROBOT_MODE_REFLEX = 2
TRACKED_BODIES = ("robot_profile", "human_profile", "human_hand")


@dataclass
class _Job:
    future: cf.Future
    due: int
    on_done: Callable[[Any], None]
    what: str


class Controller:
    """The assembly task's controller, stepped once per robot sample.

    Args:
        config: the package configuration (load_config()).
        kinematics: a KinematicsSolver (made from the config if None).
        planner: where planning jobs run (InlinePlanner, or ThreadPlanner off the tick).
        deterministic: wait at a job's due tick for its result (lockstep), instead of using it
            when it is ready (real time).
    """

    def __init__(
        self,
        config: Mapping[str, Any],
        kinematics: KinematicsSolver | None = None,
        planner: Any = None,
        deterministic: bool = True,
    ) -> None:
        self.cfg = config
        c = config["controller"]
        self.dt = float(c["dt"])
        self.limits = JointLimits.from_config(config)
        self.kin = kinematics or KinematicsSolver(config=config)
        # Planning jobs run on another thread: they get a solver (Pinocchio model and data) of their own.
        self.plan_kin = KinematicsSolver(self.kin.urdf_path, config=config, ee_frame=self.kin.ee_frame)
        self.robot_geom, self.human_geom = profiles_from_config(config)
        self.executor = SubtaskExecutor(self.plan_kin, config, self.robot_geom, self.human_geom)
        self.traj = JointTrajectory.from_config(config, self.limits, self.dt)
        self.tool_speed_near_person = float(config["trajectory"]["tool_speed_near_person"])
        self.impedance = JointImpedanceController.from_config(config, self.limits, self.dt)
        self.human_filter = PoseFilter.from_config(config)
        self.planner = planner or InlinePlanner()
        self.deterministic = deterministic
        self.delay_ticks = int(c["planning_delay_ticks"])
        self.mocap_max_age = float(c["mocap_max_age"])
        self.mocap_wait = float(c["mocap_wait"])
        self.gripper_timeout = float(c["gripper_timeout"])
        self.handshake_timeout = float(c["gripper_handshake_timeout"])
        self.handshake_attempts = int(c["gripper_handshake_attempts"])
        a = c["alignment"]
        self.standoff = float(a["standoff"])
        self.standoff_tolerance = float(a["standoff_tolerance"])
        self.guarded = GuardedApproach(PFLParams.from_config(config), float(a["insertion_max_speed"]))
        self.preload = float(a["preload"])
        self.contact_force = float(a["contact_force"])
        self.contact_debounce = float(a["contact_debounce"])
        self.grasp_max_offset = float(c["grasp_check"]["max_offset"])
        self.grasp_max_angle = float(np.radians(c["grasp_check"]["max_angle_deg"]))
        self.retarget_pos = float(c["retarget_deadband"]["position"])
        self.retarget_rot = float(c["retarget_deadband"]["rotation"])

        self.state = State.IDLE
        self.previous_state = State.IDLE
        self.spec: TaskSpec | None = None
        self.tick = -1
        self.sample: RobotSample | None = None
        self.grasp: GraspInfo | None = None
        self.approach: str | None = None
        self.ee_T_profile: pin.SE3 | None = None
        self.target_pose: pin.SE3 | None = None
        self.alert = "Select the task and press Start."
        self.alert_level = ALERT_INFO
        self.mocap: dict[str, tuple[float, pin.SE3]] = {}
        self.human_filtered: tuple[float, pin.SE3] | None = None
        self._human_version = 0
        self._retargeted_version = 0
        self.human_frames = 0                # frames of the person's profile taken so far
        self.retargeted_frame = 0            # the frame the active alignment target was made from
        self._last_retarget_pose: pin.SE3 | None = None
        self._depth = 0.0
        self._retargeted_depth = 0.0
        self._insertion = "planning"   # ALIGNMENT: planning -> approach -> insert -> contact
        self._push_ticks = 0
        self._job: _Job | None = None
        self._segment_planned = False
        self._state_tick = 0
        self._hold_from: State | None = None
        self._gripper_expect: str | None = None
        self._gripper_sent_tick = 0
        self._commands: deque[tuple[str, TaskSpec | None]] = deque()
        self._feedback: deque[str] = deque()
        self._handshakes: deque[str] = deque()
        self._gripper_command: str | None = None
        self._gripper_acked = False
        self._gripper_attempts = 0
        self.gripper_outbox: deque[str] = deque()
        self.events: deque[tuple[int, str]] = deque(maxlen=1000)
        self.segment_events = 0

    # ================================================================== inputs

    def command(self, command: str, spec: TaskSpec | None = None) -> None:
        """Queue an operator command (TaskInfo.command); applied at the next sample."""
        self._commands.append((command, spec))

    def on_gripper_handshake(self, command: str) -> None:
        """gripper_node acknowledged ``command`` (/gripper_node/handshake)."""
        self._handshakes.append(command)

    def on_gripper_feedback(self, feedback: str) -> None:
        """Queue gripper_node's feedback (home_reached, close_reached, grasp_reached, gripper_failure)."""
        self._feedback.append(feedback)

    def on_mocap(self, body: str, pose: pin.SE3, stamp: float) -> None:
        """A motion-capture frame of ``body`` in panda_link0, captured at ``stamp`` [s]."""
        self.mocap[body] = (stamp, pose)
        if body == "human_profile":
            self.human_filtered = (stamp, self.human_filter.update(pose, stamp))
            self._human_version += 1
            self.human_frames = self._human_version

    # ================================================================== outputs

    def status(self) -> Status:
        step, steps = progress(self.spec, self._hold_from if self.state is State.SAFE_HOLD else self.state)
        if self.state in COLLABORATIVE_STATES:
            mode = MODE_PFL
        elif self.state is State.SAFE_HOLD:
            mode = MODE_SRMS
        elif self.state in ACTIVE_STATES:
            mode = MODE_SSM
        else:
            mode = MODE_NONE
        return Status(self.state, self.previous_state, step, steps, self.alert, self.alert_level, mode, self.spec)

    # ================================================================== the 1 kHz step

    def update(self, sample: RobotSample) -> ControlOutput:
        """Step the task for one robot sample and return the torque command."""
        self.tick = int(round(sample.stamp / self.dt))
        if self.sample is None:
            self.traj.reset(sample.q)
            self.impedance.reset()
        self.sample = sample
        if sample.robot_mode == ROBOT_MODE_REFLEX and self.state in ACTIVE_STATES:
            self._error(f"the robot stopped with a reflex: {sample.errors or 'unknown error'}")
        self._apply_commands()
        self._poll_job()
        self._step_state()
        q_d, dq_d, ddq_d = self.traj.step()
        coriolis = self.kin.coriolis(sample.q, sample.dq)
        M = self.kin.mass_matrix(sample.q) if self.impedance.inertia_feedforward else None
        tau = self.impedance.compute(sample.q, sample.dq, q_d, dq_d, ddq_d, coriolis, M)
        return ControlOutput(tau, q_d.copy(), dq_d.copy(), ddq_d.copy(), self.kin.forward_kinematics(q_d))

    # ================================================================== transitions

    def _enter(self, state: State) -> None:
        self.previous_state, self.state = self.state, state
        self._state_tick = self.tick
        self._segment_planned = False
        self._job = None
        self.events.append((self.tick, state.value))
        alert = self._state_alert(state)
        if alert:
            self._set_alert(alert, ALERT_INFO)

    def _error(self, reason: str) -> None:
        """ERROR (thesis 5.2): stop, say why, wait for the operator's reset."""
        self._hold()
        self._enter(State.ERROR)
        self._set_alert(f"ERROR in {self.previous_state.value}: {reason}. Check the scene, then press Reset.", ALERT_ERROR)

    def _hold(self) -> None:
        """Stand still where the desired motion is now (a jerk-limited stop)."""
        self.traj.stop()
        self._job = None

    def _set_alert(self, text: str, level: int) -> None:
        self.alert, self.alert_level = text, level

    def _state_alert(self, state: State) -> str:
        spec = self.spec
        if state is State.APPROACH and spec is not None:
            return "The robot goes to pick its profile. " + presentation_instruction(spec)
        return {
            State.PRE_GRASP: "Lowering the open gripper around the profile.",
            State.GRASP: "Grasping the profile.",
            State.LIFT: "Lifting the profile: get ready to present yours.",
            State.REORIENTATION: "Turning the profile vertical.",
            State.ALIGNMENT: "Hold your profile still: the robot brings its profile into contact.",
            State.ASSEMBLY: "Profiles in contact: screw them together, then press 'Assembly done'.",
            State.RELEASE: "Opening the gripper.",
            State.RETREAT: "The robot backs away.",
            State.DONE: "Assembly complete.",
            State.IDLE: "Select the task and press Start.",
        }.get(state, "")

    # ================================================================== commands

    def _apply_commands(self) -> None:
        while self._commands:
            cmd, spec = self._commands.popleft()
            if cmd == "start":
                self._start(spec)
            elif cmd == "stop":
                if self.state in ACTIVE_STATES:
                    self._hold_from = self.state
                    self._hold()
                    self._enter(State.SAFE_HOLD)
                    self._set_alert(f"Stopped by the operator in {self._hold_from.value}: safe hold. Press Resume to continue.", ALERT_WARN)
                else:
                    self._set_alert(f"Stop ignored: nothing is running ({self.state.value}).", ALERT_WARN)
            elif cmd == "resume":
                if self.state is State.SAFE_HOLD and self._hold_from is not None:
                    state, self._hold_from = self._hold_from, None
                    self._enter(state)
                else:
                    self._set_alert(f"Resume ignored: the robot is not in a safe hold ({self.state.value}).", ALERT_WARN)
            elif cmd == "reset":
                if self.state in (State.ERROR, State.SAFE_HOLD, State.DONE):
                    self._hold()
                    self._hold_from = None
                    self._gripper_expect = None
                    self._enter(State.IDLE)
                else:
                    self._set_alert(f"Reset ignored in {self.state.value}: reset leaves ERROR, SAFE_HOLD or DONE.", ALERT_WARN)
            elif cmd == "assembly_done":
                if self.state is State.ASSEMBLY:
                    self._enter(State.RELEASE)
                else:
                    self._set_alert(f"'Assembly done' ignored: the robot is in {self.state.value}, not ASSEMBLY.", ALERT_WARN)
            else:
                self._set_alert(f"Unknown command {cmd!r} ignored.", ALERT_WARN)

    def _start(self, spec: TaskSpec | None) -> None:
        if self.state not in (State.IDLE, State.DONE):
            self._set_alert(f"Start ignored: the robot is in {self.state.value}.", ALERT_WARN)
            return
        try:
            self.spec = (spec or TaskSpec()).validated()
        except TaskSpecError as e:
            self._set_alert(f"Start refused: {e}", ALERT_ERROR)
            return
        self.grasp, self.approach, self.target_pose, self.ee_T_profile = None, None, None, None
        self._enter(State.APPROACH)

    # ================================================================== jobs

    def _submit(self, what: str, fn: Callable[[], Any], on_done: Callable[[Any], None]) -> None:
        self._job = _Job(self.planner.submit(fn), self.tick + self.delay_ticks, on_done, what)

    def _poll_job(self) -> None:
        job = self._job
        if job is None or self.tick < job.due:
            return
        if not job.future.done() and not self.deterministic:
            return
        self._job = None
        try:
            result = job.future.result()
        except Exception as e:  # a failed job is a failed initialisation: ERROR, as the thesis
            self._error(f"{job.what} failed: {e}")
            return
        job.on_done(result)

    # ================================================================== states

    def _step_state(self) -> None:
        handler = {
            State.APPROACH: self._approach,
            State.PRE_GRASP: self._pre_grasp,
            State.GRASP: self._grasp,
            State.LIFT: self._lift,
            State.REORIENTATION: self._reorientation,
            State.ALIGNMENT: self._tracking,
            State.ASSEMBLY: self._tracking,
            State.RELEASE: self._release,
            State.RETREAT: self._retreat,
        }.get(self.state)
        while self._handshakes:
            if self._handshakes.popleft() == self._gripper_command:
                self._gripper_acked = True
        feedback = list(self._feedback)
        self._feedback.clear()
        for fb in feedback:
            self._handle_feedback(fb)
        if handler is not None and self.state in ACTIVE_STATES:
            handler()

    def _handle_feedback(self, fb: str) -> None:
        if fb == "gripper_failure" and self.state in ACTIVE_STATES:
            self._error("the gripper reported gripper_failure")
            return
        if self._gripper_expect is not None and fb == self._gripper_expect:
            self._gripper_expect = None

    def _send_gripper(self, command: str, expect: str) -> None:
        self.gripper_outbox.append(command)
        self._gripper_command, self._gripper_expect = command, expect
        self._gripper_acked, self._gripper_attempts = False, 1
        self._gripper_sent_tick = self.tick

    def _gripper_waiting(self) -> bool:
        """True while a gripper command is outstanding; ERROR once it takes too long.

        A command gripper_node did not acknowledge on /gripper_node/handshake (lost, e.g. sent
        before the connection stood) is sent again, a few times.
        """
        if self._gripper_expect is None:
            return False
        waited = (self.tick - self._gripper_sent_tick) * self.dt
        if not self._gripper_acked and waited > self.handshake_timeout * self._gripper_attempts:
            if self._gripper_attempts >= self.handshake_attempts:
                self._error(f"gripper_node did not acknowledge '{self._gripper_command}' "
                            f"({self._gripper_attempts} attempts): is it running?")
                return True
            assert self._gripper_command is not None
            self.gripper_outbox.append(self._gripper_command)
            self._gripper_attempts += 1
        elif waited > self.gripper_timeout:
            self._error(f"no {self._gripper_expect} from gripper_node within {self.gripper_timeout:g} s")
        return True

    def _fresh_pose(self, body: str) -> pin.SE3 | None:
        entry = self.mocap.get(body)
        if entry is None or self.sample is None or self.sample.stamp - entry[0] > self.mocap_max_age:
            return None
        return entry[1]

    def _plan_segment(self, what: str, pose_fn: Callable[[], pin.SE3 | list[pin.SE3]], posture: bool,
                      near_person: bool = False, cartesian: bool = False, joint_fallback: bool = False) -> None:
        """Submit IK for the pose ``pose_fn`` builds; on success start an offline segment to it,
        at the reduced tool speed when ``near_person``.

        ``cartesian``: a straight end-effector segment to the pose instead (PRE-GRASP, LIFT,
        REORIENTATION, RETREAT), its joints by differential IK from the desired joints, which are
        at rest here (the previous segment has finished); ``posture`` does not apply to it; with a
        list of poses, the first that can be reached in a straight line; with ``joint_fallback``, a
        joint-space segment to the first pose when none can.
        """
        seed = self.traj.q_d.copy()

        if cartesian:
            speed = min(self.traj.cartesian.max_speed, self.tool_speed_near_person) if near_person else None

            def cartesian_job() -> tuple[pin.SE3, SampledSegment | np.ndarray | None]:
                poses = pose_fn()
                poses = poses if isinstance(poses, list) else [poses]
                error: TrajectoryError | None = None
                for pose in poses:
                    try:
                        return pose, self.traj.cartesian_segment(self.plan_kin, pose, seed, max_speed=speed)
                    except TrajectoryError as e:
                        error = e
                if joint_fallback:
                    # No straight line within the joint limits: a joint-space segment to the first pose.
                    return poses[0], self.executor.solve(poses[0], seed, posture=posture)
                assert error is not None
                raise error

            def cartesian_done(result: tuple[pin.SE3, SampledSegment | np.ndarray | None]) -> None:
                pose, segment = result
                if segment is None:
                    self._error(f"no inverse kinematics solution for the {what} pose")
                    return
                self._start_segment(what, pose, segment, None)

            self._submit(f"planning the straight {what} segment", cartesian_job, cartesian_done)
            self._segment_planned = True
            return

        def job() -> tuple[pin.SE3, np.ndarray | None, float | None]:
            pose = pose_fn()
            q = self.executor.solve(pose, seed, posture=posture)
            scale = self._tool_scale(seed, q) if near_person and q is not None else None
            return pose, q, scale

        def done(result: tuple[pin.SE3, np.ndarray | None, float | None]) -> None:
            pose, q, scale = result
            if q is None:
                self._error(f"no inverse kinematics solution for the {what} pose")
                return
            self._start_segment(what, pose, q, scale)

        self._submit(f"planning the {what} pose", job, done)
        self._segment_planned = True

    def _start_segment(self, what: str, pose: pin.SE3, q: np.ndarray | SampledSegment,
                       velocity_scale: float | None) -> None:
        """Start a joint segment to ``q`` (or follow a straight sampled segment) reaching ``pose``; ERROR if refused."""
        try:
            if isinstance(q, SampledSegment):
                self.traj.follow(q)
            else:
                self.traj.plan(q, velocity_scale=velocity_scale)
        except TrajectoryError as e:
            self._error(f"the {what} trajectory could not be initialised: {e}")
            return
        self.target_pose = pose
        self.segment_events += 1

    def _segment_finished(self) -> bool:
        return self._segment_planned and self._job is None and self.traj.done

    def _approach(self) -> None:
        # Algorithm 3: q_start, the grasp QP (Algorithm 2), INITPICKOBJECT (Algorithm 1).
        if not self._segment_planned:
            assert self.spec is not None and self.sample is not None
            profile = self._fresh_pose("robot_profile")
            if profile is None:
                self._wait_for_mocap("robot-held profile")
                return
            x_g = self.executor.position_grasp(self.spec)
            q_start = self.sample.q.copy()

            def job() -> tuple[np.ndarray | None, pin.SE3, GraspInfo]:
                return self.executor.init_pick_object(profile, x_g, q_start)

            def done(result: tuple[np.ndarray | None, pin.SE3, GraspInfo]) -> None:
                q, pose, grasp = result
                if q is None:
                    self._error("no inverse kinematics solution for the approach pose above the robot's profile")
                    return
                self.grasp = grasp
                self._start_segment("approach", pose, q, None)

            self._send_gripper("open", "home_reached")
            self._submit("planning the approach", job, done)
            self._segment_planned = True
            return
        if self._segment_finished() and not self._gripper_waiting():
            self._enter(State.PRE_GRASP)

    def _wait_for_mocap(self, what: str) -> None:
        """A state that needs a body motion capture does not see: wait a little, then ERROR."""
        if (self.tick - self._state_tick) * self.dt > self.mocap_wait:
            self._error(f"the {what} is not seen by motion capture")
        else:
            self._set_alert(f"Waiting for motion capture of the {what}.", ALERT_WARN)

    def _planned_ee(self) -> pin.SE3:
        """The end-effector pose at the end of the active segment (the intended pose, not the measured)."""
        return self.kin.forward_kinematics(self.traj.target)

    def _pre_grasp(self) -> None:
        # Algorithm 4: down 0.20 m keeping the orientation. From the planned pose rather than the
        # measured one, so tracking errors do not add up into the targets.
        if not self._segment_planned:
            ee = self._planned_ee()
            self._plan_segment("pre-grasp", lambda: self.executor.pre_grasp_pose(ee), posture=False, cartesian=True)
        elif self._segment_finished():
            self._enter(State.GRASP)

    def _grasp(self) -> None:
        # Listing A.3: command the grasp, wait for grasp_reached.
        if not self._segment_planned:
            self._send_gripper("grasp", "grasp_reached")
            self._segment_planned = True
        elif not self._gripper_waiting() and self.state is State.GRASP:
            assert self.spec is not None
            self._enter(next_state(self.spec, State.GRASP))

    def _lift(self) -> None:
        # Algorithm 5: up 0.15 m (more before a REORIENTATION).
        if not self._segment_planned:
            ee, spec = self._planned_ee(), self.spec
            self._plan_segment("lift", lambda: self.executor.lift_pose(ee, spec), posture=False, cartesian=True)
        elif self._segment_finished():
            assert self.spec is not None
            self._enter(next_state(self.spec, State.LIFT))

    def _reorientation(self) -> None:
        # Algorithm 6 (INITVERTICALOBJECT).
        if not self._segment_planned:
            assert self.spec is not None
            profile = self._fresh_pose("robot_profile")
            if profile is None:
                self._wait_for_mocap("robot-held profile")
                return
            ee = self._planned_ee()
            spec = self.spec
            # Straight (position on a line, orientation by slerp): a joint-space swing of the
            # 330 mm profile to vertical dips its end into the table.
            self._plan_segment("reorientation", lambda: self.executor.vertical_pose(profile, ee, spec), posture=True,
                               cartesian=True, joint_fallback=True)
        elif self._segment_finished():
            self._enter(State.ALIGNMENT)

    def _tracking(self) -> None:
        """ALIGNMENT and ASSEMBLY: follow the person's profile on every motion-capture frame.

        Beyond the thesis (which aimed straight at the contact pose): ALIGNMENT first brings the
        robot's profile to a stand-off short of the person's face, along that face's normal z_h,
        then closes the gap as a guarded move, slowing to a low speed at contact, stopping where contact pushes back
        (or at a small preload past zero gap). The profiles thus meet end-on at a bounded force
        instead of the free end sweeping into the side of the person's profile.
        """
        assert self.spec is not None and self.grasp is not None and self.sample is not None
        if self.human_filtered is None or self.sample.stamp - self.human_filtered[0] > self.mocap_max_age:
            if not self._segment_planned:
                self._set_alert("Present your profile: the robot does not see it.", ALERT_WARN)
            return
        if not self._segment_planned:
            self._init_alignment()
            return
        if self.state is State.ALIGNMENT:
            self._advance_insertion()
        depth_moved = abs(self._depth - self._retargeted_depth) > self.retarget_pos
        if self._job is None and (self._human_version != self._retargeted_version or depth_moved):
            self._retarget()
        if self.state is State.ALIGNMENT and self._job is None and self._insertion == "contact" and self.traj.done:
            self._enter(State.ASSEMBLY)
            self._segment_planned = True

    def _advance_insertion(self) -> None:
        """approach (to the stand-off) -> insert (close the gap at insertion_speed) -> contact."""
        assert self.sample is not None and self.target_pose is not None and self.human_filtered is not None
        if self._insertion == "planning":
            return
        if self._insertion == "approach":
            ee = self.sample.O_T_EE if self.sample.O_T_EE is not None else self.kin.forward_kinematics(self.sample.q)
            if self.traj.done and np.linalg.norm(ee.translation - self.target_pose.translation) < self.standoff_tolerance:
                self._insertion, self._push_ticks = "insert", 0
        elif self._insertion == "insert":
            # O_F_ext_hat_K is what the robot exerts on its surroundings (franka's sign): pressing the
            # profile onto the person's face pushes along -z_h. Debounced, so a spike is not contact.
            push = -float(np.dot(self.sample.F_ext[:3], self.human_filtered[1].rotation[:, 2]))
            self._push_ticks = self._push_ticks + 1 if push > self.contact_force else 0
            if self._push_ticks * self.dt >= self.contact_debounce:
                self._insertion = "contact"
            else:
                # A guarded move (safety.pfl.GuardedApproach): fast while far, the contact speed at zero gap.
                speed = self.guarded.speed_limit(self._depth)
                self._depth = max(self._depth - speed * self.dt, -self.preload)
                if self._depth <= -self.preload:
                    self._insertion = "contact"

    def _shifted(self, cand: Any, human: pin.SE3, depth: float) -> pin.SE3:
        """The alignment pose moved ``depth`` back along the person's face normal z_h."""
        return pin.SE3(cand.ee_pose.rotation, cand.ee_pose.translation + depth * human.rotation[:, 2])

    def _init_alignment(self) -> None:
        # Algorithm 7 (INITALIGNOBJECT) with Eq. 5.3: every approach, keep the feasible one nearest
        # the current joints, and pin it so later retargets never flip the approach.
        assert self.spec is not None and self.grasp is not None and self.human_filtered is not None
        human = self.human_filtered[1]
        seed = self.traj.q_d.copy()
        spec, grasp = self.spec, self.grasp
        version = self._human_version
        if not self._measure_grasp():
            return
        ee_T_profile = self.ee_T_profile
        depth = self.standoff
        self._depth, self._insertion = depth, "planning"

        def job() -> tuple[np.ndarray | None, Any, pin.SE3 | None, float | None]:
            q, cand = self.executor.init_align_object(human, grasp, spec, seed, posture=True, ee_T_profile=ee_T_profile)
            if q is None:
                return None, cand, None, None
            target = self._shifted(cand, human, depth)
            q = self.executor.solve(target, q, posture=False)
            return q, cand, target, (self._tool_scale(seed, q) if q is not None else None)

        def done(result: tuple[np.ndarray | None, Any, pin.SE3 | None, float | None]) -> None:
            q, cand, target, scale = result
            if q is None or target is None:
                self._error("no inverse kinematics solution to align with the person's profile")
                return
            self.approach = cand.approach
            self._retargeted_version, self._retargeted_depth = version, depth
            self._last_retarget_pose = human
            self._start_segment("alignment", target, q, scale)
            self._insertion = "approach"

        self._submit("planning the alignment", job, done)
        self._segment_planned = True

    def _measure_grasp(self) -> bool:
        """The held profile's pose in the end-effector frame, from motion capture with the arm at rest.

        False (and ERROR) when it is far from the planned grasp: the profile moved in the gripper.
        """
        assert self.grasp is not None and self.sample is not None
        profile = self._fresh_pose("robot_profile")
        if profile is None:
            self._error("the robot-held profile is not seen by motion capture")
            return False
        measured = self.kin.forward_kinematics(self.sample.q).actInv(profile)
        d = self.grasp.ee_T_profile.actInv(measured)
        off, ang = float(np.linalg.norm(d.translation)), float(np.linalg.norm(pin.log3(d.rotation)))
        if off > self.grasp_max_offset or ang > self.grasp_max_angle:
            self._error(f"the profile sits {1000 * off:.0f} mm / {np.degrees(ang):.0f} deg off the planned grasp: "
                        "it moved in the gripper")
            return False
        self.ee_T_profile = measured
        return True

    def _retarget(self) -> None:
        """A new alignment target from the latest filtered frame (not a 1 Hz timer) and the current
        insertion depth."""
        assert self.human_filtered is not None and self.spec is not None and self.grasp is not None
        human = self.human_filtered[1]
        version, depth = self._human_version, self._depth
        last = self._last_retarget_pose
        if last is not None and abs(depth - self._retargeted_depth) <= self.retarget_pos:
            d = last.actInv(human)
            if np.linalg.norm(d.translation) < self.retarget_pos and np.linalg.norm(pin.log3(d.rotation)) < self.retarget_rot:
                self._retargeted_version = version
                return
        seed = self.traj.target.copy()
        q_from = self.traj.q_d.copy()
        spec, grasp, approach, ee_T_profile = self.spec, self.grasp, self.approach, self.ee_T_profile

        def job() -> tuple[np.ndarray | None, pin.SE3, float | None]:
            cands = self.executor.align_candidates(human, self.plan_kin.forward_kinematics(seed), grasp, spec)
            cand = next(c for c in cands if c.approach == approach)
            if ee_T_profile is not None:
                cand = replace(cand, ee_pose=cand.robot_profile_pose * ee_T_profile.inverse())
            target = self._shifted(cand, human, depth)
            q = self.executor.solve(target, seed, posture=False)
            return q, target, (self._tool_scale(q_from, q) if q is not None else None)

        def done(result: tuple[np.ndarray | None, pin.SE3, float | None]) -> None:
            q, target, scale = result
            self._retargeted_version, self._retargeted_depth = version, depth
            if q is None:
                # One unreachable frame is held over: the segment goes on to the last target.
                self._set_alert("The person's profile is out of reach: holding the last target.", ALERT_WARN)
                return
            try:
                self.traj.retarget(q, velocity_scale=scale)
            except TrajectoryError as e:
                self._set_alert(f"Retarget refused, holding the last target: {e}", ALERT_WARN)
                return
            self._last_retarget_pose = human
            self.target_pose = target
            self.segment_events += 1
            self.retargeted_frame = version

        self._submit("retargeting", job, done)

    def _tool_scale(self, q_from: np.ndarray, q_target: np.ndarray) -> float:
        return tool_speed_scale(self.plan_kin, q_from, q_target, self.tool_speed_near_person, self.limits.dq_max)

    def _release(self) -> None:
        if not self._segment_planned:
            self._send_gripper("open", "home_reached")
            self._segment_planned = True
        elif not self._gripper_waiting() and self.state is State.RELEASE:
            self._enter(State.RETREAT)

    def _retreat(self) -> None:
        # Back out along the approach axis, clear of the assembled profiles.
        if not self._segment_planned:
            ee = self._planned_ee()
            self._plan_segment("retreat", lambda: self.executor.retreat_poses(ee), posture=False, near_person=True,
                               cartesian=True)
        elif self._segment_finished():
            self._enter(State.DONE)
