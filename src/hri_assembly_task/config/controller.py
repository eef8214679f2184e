"""Schema of config/controller.yaml: what the controller, its planner, the safety layer and
gripper_node use (sections kinematics, grasp, subtasks, trajectory, tracking, control, controller,
gripper, gripper_node, safety). Units in the comments; the values and their sources in the YAML."""

from __future__ import annotations

from typing import Annotated, Literal, get_args

from pydantic import Field, model_validator

from .base import Fraction, Name, NonNegative, Positive, StrictModel, Vec3, float_list, floats, strings

Count = Annotated[int, Field(ge=0)]
PositiveCount = Annotated[int, Field(ge=1)]


# ---------------------------------------------------------------------- kinematics, grasp, subtasks

class IKConfig(StrictModel):
    """``kinematics.ik``: damped least-squares IK (thesis B.3, Listing B.2) and our additions."""

    max_iterations: PositiveCount
    tolerance_position: Positive           # [m]
    tolerance_rotation: Positive           # [rad]
    damping: NonNegative                   # lambda^2 [-]
    error_damping: NonNegative             # [-]
    step: Positive                         # [-]
    max_step: Positive                     # [rad]
    cod_gain: NonNegative                  # [-]
    null_space_gain: NonNegative           # [-]
    fine_threshold: NonNegative            # [m + rad]
    manipulability_threshold: NonNegative  # [-]
    manipulability_gain: NonNegative       # [-]
    posture_iterations: Count
    restarts: Count
    restart_seed: Count
    limit_margin: NonNegative              # [rad]


class AnalyticIKConfig(StrictModel):
    """``kinematics.analytic_ik``: frankik's analytic seeds of the IK (hri_assembly_task.analytic_ik)."""

    enabled: bool
    seed_iterations: PositiveCount         # [-]
    flange_frame: str
    q7_samples: Annotated[int, Field(ge=2)]         # [-]
    q7_fine_samples: Annotated[int, Field(ge=2)]    # [-]
    ranked_candidates: PositiveCount       # [-]
    q7_refinements: Count                  # [-]
    posture_q7_step: Positive              # [rad]
    posture_q7_steps: PositiveCount        # [-]
    self_check_tolerance: Positive         # [rad]


class KinematicsConfig(StrictModel):
    ik: IKConfig
    analytic_ik: AnalyticIKConfig


class GraspConfig(StrictModel):
    """``grasp``: the grasp coordinate along the robot-held profile (thesis 3.2, Eq. 3.1-3.3)."""

    c_s: NonNegative                       # [m] margin at the sensor end, Eq. 3.1a
    c_a: NonNegative                       # [m] margin at the assembly end, Eq. 3.1b
    delta: NonNegative                     # [m] Eq. 3.2
    qp_eps: Positive                       # [-] PIQP's tolerances


class SubtasksConfig(StrictModel):
    """``subtasks``: target poses of the task's states (thesis 5.2)."""

    approach_offset: NonNegative           # [m]
    grasp_height: NonNegative              # [m]
    pre_grasp_depth: NonNegative           # [m]
    lift_height: NonNegative               # [m]
    lift_height_vertical: NonNegative      # [m]
    retreat_distance: NonNegative          # [m]
    max_profile_tilt_deg: Annotated[float, Field(ge=0.0, le=90.0)]   # [deg]


# ---------------------------------------------------------------------- trajectory, tracking, control

class CartesianConfig(StrictModel):
    """``trajectory.cartesian``: straight end-effector segments."""

    max_speed: Positive                    # [m/s]
    max_acceleration: Positive             # [m/s^2]
    max_jerk: Positive                     # [m/s^3]
    max_angular_speed: Positive            # [rad/s]
    max_angular_acceleration: Positive     # [rad/s^2]
    max_angular_jerk: Positive             # [rad/s^3]
    path_tolerance: Positive               # [m]
    path_tolerance_angle: Positive         # [rad]
    max_retries: Count
    retry_margin: Annotated[float, Field(gt=0.0, lt=1.0)]   # [-]


class SpeedScalingConfig(StrictModel):
    """``trajectory.speed_scaling``: slowing a running segment along its path (issue #7)."""

    acceleration_fraction: Fraction        # [-] of ddq_max
    jerk_fraction: Fraction                # [-] of dddq_max


class CartesianPathConfig(StrictModel):
    """``trajectory.cartesian_path``: the joint path of straight segments (hri_assembly_task.cartesian_path)."""

    knot_spacing: Positive                 # [m]
    knot_angle: Positive                   # [rad]
    newton_iterations: PositiveCount       # [-]
    knot_tolerance: Positive               # [m]
    knot_tolerance_angle: Positive         # [rad]
    interpolation_tolerance: Positive      # [m]
    interpolation_tolerance_angle: Positive  # [rad]
    refinements: Count                     # [-]


class TrajectoryConfig(StrictModel):
    """``trajectory``: Ruckig segments as fractions of Table 4.1 (thesis 4.4.2, 5.1.4)."""

    velocity_scale: Fraction               # [-] of dq_max
    acceleration_scale: Fraction           # [-] of ddq_max
    jerk_scale: Fraction                   # [-] of dddq_max
    tool_speed_near_person: Positive       # [m/s], ISO 10218-1 reduced speed
    cartesian: CartesianConfig
    cartesian_path: CartesianPathConfig
    speed_scaling: SpeedScalingConfig


class TrackingConfig(StrictModel):
    """``tracking``: the filter on the tracked human-held profile (tracking.PoseFilter)."""

    cutoff_hz: Positive                    # [Hz]
    damping_ratio: Fraction                # [-]
    deadband_position: NonNegative         # [m]
    deadband_angle_deg: NonNegative        # [deg]
    hold_speed: NonNegative                # [m/s]
    hold_angular_speed_deg: NonNegative    # [deg/s]
    catch_up_time: Positive                # [s]


class ImpedanceConfig(StrictModel):
    """``control.impedance``: joint impedance gains, thesis Eq. 3.4 (franka_ros' example)."""

    stiffness: floats(7, ge=0.0)           # [Nm/rad]
    damping: floats(7, ge=0.0)             # [Nm s/rad]
    inertia_feedforward: bool


class PositionControlConfig(StrictModel):
    """``control.position``: the joint position command."""

    limit_scale: Fraction                  # [-]
    brake_scale: Fraction                  # [-]
    settle_time: Positive                  # [s]


class ControlConfig(StrictModel):
    impedance: ImpedanceConfig
    position: PositionControlConfig


# ---------------------------------------------------------------------- controller

class AlignmentConfig(StrictModel):
    """``controller.alignment``: the stand-off, then the guarded move into contact."""

    standoff: Positive                     # [m]
    standoff_tolerance: Positive           # [m]
    via_distances: float_list(gt=0.0)      # [m]
    wait_still: bool
    insertion_max_speed: Positive          # [m/s]
    preload: NonNegative                   # [m]
    contact_force: Positive                # [N]
    contact_debounce: NonNegative          # [s]
    adjust_max_offset: Annotated[float, Field(gt=0.0, le=0.05)]   # [m] per panda_link0 axis (issue #16)


class GraspCheckConfig(StrictModel):
    max_offset: Positive                   # [m]
    max_angle_deg: Positive                # [deg]


class RetargetDeadbandConfig(StrictModel):
    position: NonNegative                  # [m]
    rotation: NonNegative                  # [rad]


class ControllerRosConfig(StrictModel):
    """``controller.ros``: controller_node's side of the ROS interface."""

    mocap_frame: Name
    mocap_bodies: strings(1)               # the same bodies as cell.yaml's mocap.bodies (checked)
    lockstep_sync_timeout: Positive        # [s of wall time]
    calibration_timeout: Positive          # [s of wall time]
    gripper_connect_wait: NonNegative      # [s of wall time]


#: The planning jobs' kinds (controller/jobs.py): every table of them names each.
JobKind = Literal["pose", "straight", "alignment", "retarget", "path_check", "back_off", "person_request"]
JOB_KINDS: tuple[str, ...] = get_args(JobKind)
JobTable = Annotated[dict[JobKind, float], Field(min_length=len(JOB_KINDS), max_length=len(JOB_KINDS))]


class PlanningTimeConfig(StrictModel):
    """``controller.planning_time``: when a planning job's result takes effect (controller/jobs.py)."""

    mode: Literal["measured", "model", "instant"]
    seed: Count
    model_ms: dict[JobKind, Annotated[list[Positive], Field(min_length=2, max_length=2)]]   # [ms] p50, p95

    @model_validator(mode="after")
    def _all_kinds(self) -> "PlanningTimeConfig":
        if len(self.model_ms) != len(JOB_KINDS):
            raise ValueError(f"model_ms needs every job kind: {', '.join(JOB_KINDS)}")
        for kind, (p50, p95) in self.model_ms.items():
            if p95 < p50:
                raise ValueError(f"model_ms.{kind}: p95 {p95} is below p50 {p50}")
        return self


class ControllerSection(StrictModel):
    """``controller``: the control period, the mode and the state machine's timing."""

    dt: Positive                           # [s]
    mode: Literal["impedance", "position"]
    planner: Literal["process", "thread", "inline"]
    planning_time: PlanningTimeConfig
    job_deadlines: JobTable                # [s]
    mocap_max_age: Positive                # [s]
    mocap_wait: Positive                   # [s]
    announce_wait_after: Positive          # [s]
    still_timeout: Positive                # [s]
    gripper_timeout: Positive              # [s]
    load_timeout: Positive                 # [s] /franka_control/set_load
    gripper_handshake_timeout: Positive    # [s]
    gripper_handshake_attempts: PositiveCount
    alignment: AlignmentConfig
    grasp_check: GraspCheckConfig
    retarget_deadband: RetargetDeadbandConfig
    ros: ControllerRosConfig


class StreamConfig(StrictModel):
    """``stream``: the two rates (hri_assembly_task.setpoint): the supervision rate, the preview,
    what a new setpoint may differ by where it takes over, the largest gains it may ask for."""

    supervision_rate: Positive             # [Hz], a divisor of the robot's rate (checked by StreamParams)
    preview: Positive                      # [s]
    jump_position: Positive                # [rad]
    jump_velocity: Positive                # [rad/s]
    realtime_commit_cycles: Annotated[int, Field(ge=1, le=4)]   # [cycles] (controller/stream.py)
    max_stiffness: floats(7)               # [Nm/rad]
    max_damping: floats(7)                 # [Nm s/rad]


# ---------------------------------------------------------------------- gripper

class GripperConfig(StrictModel):
    """``gripper``: gripper_node's go_to (thesis 5.1.2, Eq. 5.2); the 2F-85's ranges (Table 4.3)."""

    open_width_mm: Annotated[float, Field(ge=0.0, le=85.0)]    # [mm]
    close_width_mm: Annotated[float, Field(ge=0.0, le=85.0)]   # [mm]
    speed_mm_s: Positive                   # [mm/s]
    force_n: Positive                      # [N]
    squeeze_mm: NonNegative                # [mm]
    tolerance_mm: Positive                 # [mm]
    grasp_tolerance_mm: Positive           # [mm]
    timeout_s: Positive                    # [s]
    object_lost_s: Positive                # [s]


class GripperNodeConfig(StrictModel):
    rate: Positive                         # [Hz]


# ---------------------------------------------------------------------- safety

class ClearanceConfig(StrictModel):
    """``safety.scene.clearance``: required signed distance per pair group [m] (negative: a
    tolerated penetration); one key per group of safety.collision_scene.GROUPS."""

    table: float
    robot_profile: float
    fingers_robot_profile: float
    human_profile: float
    held_profile_table: float
    held_profile_human_profile: float
    held_profile_arm: float
    hand: float
    held_profile_hand: float


class SafetySceneConfig(StrictModel):
    """``safety.scene``: the collision scene (safety/collision_scene.py), in panda_link0."""

    table_size: floats(3, gt=0.0)          # [m]
    table_center: Vec3                     # [m]
    open_width: NonNegative                # [m]
    clearance: ClearanceConfig


class FeasibilityConfig(StrictModel):
    joint_margin: NonNegative              # [rad]
    resolution: Positive                   # [rad]


class SSMConfig(StrictModel):
    """``safety.ssm``: speed and separation monitoring, ISO/TS 15066 5.5.4."""

    human_speed: NonNegative               # v_h [m/s]
    reaction_time: NonNegative             # T_r [s]
    stop_latency: NonNegative              # t_0 [s]
    stop_acceleration_scale: Fraction      # [-] of ddq_max
    intrusion_distance: NonNegative        # C [m]
    human_uncertainty: NonNegative         # Z_d [m]
    robot_uncertainty: NonNegative         # Z_r [m]
    hand_radius: NonNegative               # [m]
    hysteresis: NonNegative                # [m]
    scale_rise_rate: NonNegative           # [1/s]
    stop_when_hand_unknown: bool
    retreat_scale: Annotated[float, Field(ge=0.0, le=1.0)]   # [-] within S_p(0), a motion that gets no nearer the hand (0: stop)
    retreat_speed_tolerance: NonNegative   # [m/s] at scale 1: "no nearer"


class PFLConfig(StrictModel):
    """``safety.pfl``: power and force limiting, ISO/TS 15066 5.5.5."""

    force_threshold: Positive              # [N]
    release_force: Positive                # [N], below force_threshold (checked)
    filter_time_constant: NonNegative      # [s]
    debounce_time: NonNegative             # [s]
    release_time: NonNegative              # [s]
    back_off_distance: NonNegative         # [m]
    wrench_is_force_on_robot: bool
    contact_speed: Positive                # [m/s], within ISO/TS 15066's bound (checked)
    approach_deceleration: Positive        # [m/s^2]
    hand_stiffness: Positive               # k [N/m], ISO/TS 15066 Table A.2
    hand_mass: Positive                    # m_H [kg], ISO/TS 15066 Table A.3
    robot_effective_mass: Positive         # m_R [kg], ISO/TS 15066 A.3.3

    @model_validator(mode="after")
    def _iso_bound(self) -> "PFLConfig":
        if not self.release_force < self.force_threshold:
            raise ValueError(f"release_force {self.release_force} N must lie below force_threshold "
                             f"({self.force_threshold} N)")
        from ..safety.pfl import contact_speed_limit   # the layer's own formula (ISO/TS 15066 A.4)

        bound = contact_speed_limit(self.force_threshold, self.hand_stiffness, self.hand_mass,
                                    self.robot_effective_mass)
        if self.contact_speed > bound:
            raise ValueError(f"contact_speed {self.contact_speed} m/s exceeds ISO/TS 15066's bound "
                             f"{bound:.3f} m/s for {self.force_threshold:g} N")
        return self


class SupervisionConfig(StrictModel):
    """``safety.supervision``: how the Controller uses the safety layer."""

    recheck_period: Positive               # [s]
    recheck_position: Positive             # [m]
    recheck_angle_deg: Positive            # [deg]
    path_samples: Annotated[int, Field(ge=2)]
    ssm_period: Positive                   # [s]
    ssm_replan_after: Positive             # [s]
    ssm_crawl_scale: Annotated[float, Field(ge=0.0, lt=1.0)]   # [-]
    contact_force_max_age: Positive        # [s]
    held_profile_debounce_frames: PositiveCount
    pull_force: Positive                   # [N]
    pull_window: Positive                  # [s]
    recovery_timeout: Positive             # [s]


class SafetyMocapConfig(StrictModel):
    """``safety.mocap``: motion-capture faults (safety/mocap_monitor.py)."""

    timeout: Positive                      # [s]
    max_speed: Positive                    # [m/s]
    max_angular_speed_deg: Positive        # [deg/s]
    position_noise: Positive               # [m]
    angle_noise_deg: Positive              # [deg]
    rejoin_distance: Positive              # [m]
    rejoin_angle_deg: Positive             # [deg]
    quaternion_tolerance: Positive         # [-]


class SafetyConfig(StrictModel):
    """``safety``: the safety layer (issue #7)."""

    scene: SafetySceneConfig
    feasibility: FeasibilityConfig
    ssm: SSMConfig
    pfl: PFLConfig
    supervision: SupervisionConfig
    mocap: SafetyMocapConfig


class ControllerFile(StrictModel):
    """config/controller.yaml."""

    kinematics: KinematicsConfig
    grasp: GraspConfig
    subtasks: SubtasksConfig
    trajectory: TrajectoryConfig
    tracking: TrackingConfig
    control: ControlConfig
    controller: ControllerSection
    gripper: GripperConfig
    gripper_node: GripperNodeConfig
    safety: SafetyConfig
    stream: StreamConfig
