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

evaluation:
  # The thesis' metrics (6.3, Table 6.1) and ours; see hri_assembly_task.metrics for the definitions.
  duration:
    still_velocity: 0.005          # [rad/s] all joints below this = still (thesis 6.3)
    moving_average_samples: 7      # [samples] trailing moving average of dq before the test (thesis 6.3), at the 1 kHz control rate
    control_period: 0.001          # [s] the rate the thesis logged at (6.1); telemetry much slower than this gets a note
    onset_velocity: 0.005          # [rad/s] "first non-zero motion": any joint's averaged |dq| reaches this; the
                                   #   measured velocity is never exactly zero (sensor noise, tremor), so the same
                                   #   threshold as "still" separates motion from noise
  # The evaluated window ends when the run first enters one of these states: the operator has said
  # the screws are in and the robot lets go (thesis 6.3: the duration "corresponds to the robot-held
  # profile reaching the human-held profile"); a run that never gets there is evaluated to its end.
  window_end_states: [RELEASE, RETREAT, DONE]
  success_state: DONE              # a run succeeds when it ends here ...
  required_states: [ASSEMBLY]      # ... having passed through these ...
  failure_states: [ERROR]          # ... and never entered these
  # The profile is a square 20 x 20 mm extrusion with four identical grooved faces (thesis 5.1.1):
  # rotations of the robot-held profile by k * 90 deg about its own x axis give the same assembly.
  profile_symmetry_order: 4
  # The parts (thesis 5.1.1): "Profile 5 20x20" extrusions [m].
  profiles:
    robot: {length: 0.33, width: 0.02, height: 0.02}
    human: {length: 0.35, width: 0.02, height: 0.02}
  topics:                          # the signals of thesis 6.1 (docs/interfaces.md)
    data: /hri_assembly_task/data
    status: /hri_assembly_task/task_status
    ground_truth: /franka_sim/ground_truth
    f_ext: /franka_state_controller/F_ext
  run:                             # scripts/run_experiments
    launch_package: hri_assembly_task
    launch_file: hri_assembly_task.launch
    timeout_s: 1200.0              # [s] wall clock per experiment before it is stopped
    shutdown_grace_s: 20.0         # [s] after SIGINT, before SIGTERM (and as long again before SIGKILL)
  # Thesis Table 6.1 (hardware, L-shape, the robot holds the horizontal profile), for comparison.
  thesis_table_6_1:
    columns: [duration_s, ee_rmse_m, joint_rmse_rad, tau_rms_nm]
    rows:
      exp1: [30.440, 0.0083, 0.0062, 10.50]
      exp2: [36.719, 0.0066, 0.0056, 10.68]
      exp3: [34.640, 0.0103, 0.0071, 11.64]
      exp4: [31.126, 0.0101, 0.0074, 12.32]
      exp5: [30.168, 0.0094, 0.0062, 10.59]
      exp6: [31.874, 0.0076, 0.0077, 10.62]
      exp7: [32.428, 0.0068, 0.0060, 11.12]
    mean_sd: [[32.485, 2.393], [0.0084, 0.0015], [0.0066, 0.0008], [11.07, 0.68]]
