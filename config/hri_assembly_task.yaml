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

gui:
  # The operator panel, scripts/GUI.py (thesis 3.1, Figure 3.2). Topic names as in
  # docs/interfaces.md; each can be overridden by the node's private parameter of the same name.
  task_command_topic: /hri_assembly_task/task_command
  task_status_topic: /hri_assembly_task/task_status
  gripper_command_topic: /gripper_node/command
  gripper_feedback_topic: /gripper_node/feedback
  # The controller publishes its status at 10 Hz or more (docs/interfaces.md): 1 s without one is
  # ten missed messages, and the panel then shows "controller not running" (wall clock).
  status_timeout_s: 1.0         # [s]
  poll_period_s: 0.05           # [s] how often the Tk loop takes in ROS messages and rechecks the timeout
  max_alert_lines: 500          # [-] lines the "Human alerts" log keeps

scene_markers:
  # The profiles and the state text in RViz, scripts/scene_markers (thesis 5.1.1, Figure 5.2).
  # Topic names as in docs/interfaces.md; each entry can be overridden by the node's private
  # parameter of the same name. Published: <markers_topic>/tracked, /ground_truth and /state.
  robot_profile_topic: /mocap_node/robot_profile/pose
  human_profile_topic: /mocap_node/human_profile/pose
  ground_truth_topic: /franka_sim/ground_truth
  task_status_topic: /hri_assembly_task/task_status
  markers_topic: /hri_assembly_task/scene_markers
  profiles:
    robot_profile: {length: 0.33}     # [m] thesis 5.1.1
    human_profile: {length: 0.35}     # [m] thesis 5.1.1
  profile_width: 0.02                 # [m] "Profile 5 20x20", thesis 5.1.1
  marker_base_size: [0.03, 0.05, 0.05]  # [m] along x, y, z of the profile: the marker plate at its -x end (drawn, not measured)
  rate_hz: 20.0                       # [Hz] marker publication (wall clock); mocap itself comes at 250 Hz
  # Mocap publishes at 250 Hz and skips occluded frames (about 1 in 8 in a field setup, reference.md):
  # 0.5 s without a pose is a body lost, not a missed frame.
  stale_after_s: 0.5                  # [s] then the body is drawn grey
  remove_after_s: 5.0                 # [s] then it is removed
  status_timeout_s: 1.0               # [s] as gui.status_timeout_s
  text_position: [0.0, 0.0, 0.95]     # [m] in panda_link0, above the robot
  text_height: 0.045                  # [m] of a capital letter
  text_width: 48                      # [-] characters per line of the alert
