# hri_assembly_task configuration: every gain, limit, margin and rate, each with its source.
# The core reads this file directly (hri_assembly_task.config); the launch files load it onto the
# ROS parameter server under /hri_assembly_task.

robot:
  urdf: robots/panda_robotiq.urdf
  base_frame: panda_link0
  ee_frame: panda_ee            # the thesis' fingertip frame, 0.20 m along +z of panda_link8 (5.1.2)
  arm_joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
  finger_joints: [robotiq_left_finger_joint, robotiq_right_finger_joint]
  # Thesis Table 4.1 (= libfranka's limits for the Panda).
  limits:
    q_min:    [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]   # [rad]
    q_max:    [ 2.8973,  1.7628,  2.8973, -0.0698,  2.8973,  3.7525,  2.8973]   # [rad]
    dq_max:   [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]                    # [rad/s]
    ddq_max:  [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]                          # [rad/s^2]
    dddq_max: [7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0]         # [rad/s^3]
    tau_max:  [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]                         # [Nm]
    dtau_max: [1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0]           # [Nm/s], libfranka's rate limiter
  # Franka's "ready" posture (franka_ros / libfranka examples).
  ready_pose: [0.0, -0.7853981633974483, 0.0, -2.356194490192345, 0.0, 1.5707963267948966, 0.7853981633974483]

kinematics:
  # Damped least-squares IK, thesis B.3 and Listing B.2, with our additions (null-space posture
  # term, restarts). Tolerances are tighter than the 1e-4 m / 1e-3 rad the API promises.
  ik:
    max_iterations: 150
    tolerance_position: 1.0e-5      # [m]
    tolerance_rotation: 1.0e-4      # [rad]
    damping: 1.0e-6                 # lambda^2 of (J J^T + lambda^2 I) [-], raised with the error (Levenberg-Marquardt)
    error_damping: 1.0e-3           # weight of |e|^2 added to the damping [-]
    step: 1.0                       # integration step of the joint velocity [-]
    max_step: 0.5                   # largest joint change per iteration [rad]
    cod_gain: 1.0                   # alpha of the COD mode (Listing B.2) [-]
    null_space_gain: 0.1            # posture term: away from joint limits [-]
    fine_threshold: 1.0e-3          # below this error (|e_p| [m] + |e_r| [rad]) the posture term is off [-]
    manipulability_threshold: 0.03  # below this, the posture phase also raises manipulability [-]
    manipulability_gain: 0.5        # [-]
    posture_iterations: 15          # iterations of the posture phase after convergence [-]
    restarts: 12                    # extra attempts from random postures when the seed fails [-]
    restart_seed: 0                 # RNG seed of those postures, so IK is deterministic
    limit_margin: 0.0               # keep this far inside the position limits [rad]

# The two aluminium "Profile 5 20x20" extrusions (thesis 5.1.1) [m].
profiles:
  robot: {length: 0.33, width: 0.02, height: 0.02}
  human: {length: 0.35, width: 0.02, height: 0.02}

controller:
  dt: 0.001                       # the robot's control period [s] (1 kHz, libfranka)
  mode: impedance                 # impedance (thesis Eq. 3.4) or position (the robot's own joint position controller)
  planning_delay_ticks: 2         # a planning job's result takes effect this many samples after it was asked [-]
  mocap_max_age: 0.5              # a motion-capture pose older than this is not used to start a motion [s]
  gripper_timeout: 6.0            # longest wait for gripper_node's feedback [s]
  retreat_distance: 0.10          # after release, back out along the approach axis [m]
  alignment:                      # ALIGNMENT -> ASSEMBLY once the end-effector is this close to the alignment pose
    position_tolerance: 0.002     # [m]
    rotation_tolerance: 0.0175    # [rad] (1 deg)
    contact_force: 5.0            # ... or once contact with the person's profile pushes this hard [N]
  retarget_deadband:              # a filtered target that moved less than this is not replanned
    position: 1.0e-4              # [m]
    rotation: 5.0e-4              # [rad]
  ros:
    mocap_frame: world            # the motion-capture world frame (mocap_optitrack's convention)
    mocap_bodies: [robot_profile, human_profile, human_hand]
    lockstep_sync_timeout: 0.5    # longest wait for the simulator's motion-capture frames of a sample [s of wall time]
    data_rate: 1000.0             # Data telemetry rate [Hz] (the thesis logged at the control rate)

# gripper_node (thesis 5.1.2, Eq. 5.2): go_to(width, 100 mm/s, 100 N).
gripper:
  open_width_mm: 85.0             # fully open (2F-85 stroke, Table 4.3)
  close_width_mm: 0.0
  speed_mm_s: 100.0
  force_n: 100.0
  profile_width_mm: 20.0          # the grasp is judged against this width
  squeeze_mm: 5.0                 # the grasp aims this far inside the profile so the fingers stall on it at the force limit
  tolerance_mm: 1.0               # "the current opening matches the goal within 1 mm" (5.1.2)
  grasp_tolerance_mm: 2.0         # a stall within this of the profile width is a grasp of the profile
  timeout_s: 5.0
gripper_node:
  rate: 100.0                     # feedback polling [Hz]
