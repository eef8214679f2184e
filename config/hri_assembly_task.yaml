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
  # Reflected rotor inertia per joint [kg m^2]: the value MuJoCo Menagerie's Panda uses (an
  # assumption; Franka does not publish it). KinematicsSolver adds it to M(q) and franka_sim to the
  # MuJoCo joints, so both models have the same mass matrix.
  armature: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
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

# franka_sim: the MuJoCo stand-in for the Panda (franka_ros), the Robotiq 2F-85 and the person
# (src/hri_assembly_task/sim, scripts/franka_sim_node, docs/interfaces.md). Contact and solver
# values were chosen by measurement: see README "franka_sim" and test/unit/test_sim_*.py.
franka_sim:
  lockstep: true                 # step k integrates only once the command answering sample k arrived
  real_time_factor: 1.0          # real-time mode: sim time per wall time; 0 = as fast as possible [-]
  seed: 1                        # RNG seed when the scenario gives none [-]
  physics:
    timestep: 0.001              # [s], libfranka's 1 kHz
    integrator: implicitfast     # implicit in the velocity-dependent forces: stable with joint damping
    solver: newton
    iterations: 50               # [-]
    ls_iterations: 20            # [-]
    tolerance: 1.0e-10           # [-]
    cone: elliptic               # elliptic friction cones with impratio > 1 keep a grasp from creeping
    impratio: 100.0              # [-], friction rows 100x stiffer than normal ones: see README "franka_sim"
    noslip_iterations: 0         # [-]: 5 would cut the rotational creep further, at +7 % step cost
  # Contacts of the profiles and the table [s, -]: MuJoCo solref at its stiffest stable time
  # constant (2 steps), not the default 0.02 s: a resting profile sinks 0.01 mm, not 0.6 mm, and a
  # held one is displaced by 0.2 mm, not 0.7 mm, when it turns vertical (measured, README).
  contact_solref: [0.002, 1.0]
  # Viscous joint friction [Nms/rad], an assumption of the order of the slope of the Panda's
  # identified friction (Gaz et al., RA-L 2019) near zero velocity.
  joint_damping: [0.5, 0.5, 0.5, 0.5, 0.2, 0.2, 0.2]
  watchdog:
    timeout_s: 0.02              # real time: no command for this long (sim time) -> hold and fault [s]
    lockstep_wall_timeout_s: 2.0 # lockstep: no answer to a sample for this long (wall time) -> hold, fault, free-run [s]
  lockstep_republish_s: 0.1      # lockstep: while waiting, the current sample is sent again this often (wall) [s]
  max_lag_s: 0.05                # real time: further behind the wall clock than this, the pacing restarts [s]
  load_compensation: true        # add g(q) of the held profile once the gripper holds it (franka's setLoad)
  # The robot's own joint position controller (franka's PositionJointInterface): a joint impedance
  # at libfranka's default joint impedance (Robot::setJointImpedance, 3000..2000 Nm/rad), damped
  # near critically for the link inertia plus armature.
  position_controller:
    stiffness: [3000.0, 3000.0, 3000.0, 2500.0, 2500.0, 2000.0, 2000.0]   # [Nm/rad]
    damping: [120.0, 120.0, 100.0, 90.0, 35.0, 30.0, 25.0]                 # [Nms/rad]
  # Brakes / stiff hold (idle, reflex, watchdog): joint equality constraints at the held position.
  brake_solref: [0.005, 1.0]     # [s, -]: MuJoCo solref (time constant, damping ratio)
  reflexes:
    joint_velocity: true         # measured |dq| > dq_max of Table 4.1 -> joint_velocity_violation
    joint_position: true         # q outside Table 4.1 -> joint_position_limits_violation
    position_tolerance: 0.002    # how far past a position limit before the reflex [rad]
  table:
    size: [1.4, 1.6, 0.04]       # [m], x y z; its top is z = 0 of panda_link0
    center_xy: [0.35, 0.0]       # [m]
    friction: 0.4                # aluminium on a laminated table top [-], an assumption
  profiles:
    # Aluminium "Profile 5 20x20" (thesis 5.1.1): 330 mm robot-held, 350 mm human-held.
    robot_length: 0.33           # [m]
    human_length: 0.35           # [m]
    section: 0.02                # [m], square section
    linear_mass: 0.45            # [kg/m], Profile 5 20x20 is about 0.4-0.5 kg/m (reference.md)
    # The motion-capture marker base at the negative-x end (an assumption: reference.md): a block
    # of the profile's height, wider than the section, beyond the end of the extrusion.
    marker_base_mass: 0.05       # [kg]
    marker_base_size: [0.02, 0.04, 0.02]   # [m], x y z
    friction: 0.6                # aluminium on aluminium [-]
  gripper:
    # Robotiq 2F-85, thesis Table 4.3 and 5.1.2: stroke 0-85 mm, 20-150 mm/s, 20-235 N.
    width_range_mm: [0.0, 85.0]
    speed_range_mm_s: [20.0, 150.0]
    force_range_n: [20.0, 235.0]
    start_width_mm: 85.0         # open after activation
    servo_kp: 4000.0             # position servo on the opening [N/m] (MuJoCo, implicit)
    servo_kv: 60.0               # [Ns/m]
    pad_friction: 1.0            # rubber pads on aluminium [-]
    pad_solref: [0.002, 1.0]     # [s, -]: as contact_solref (MuJoCo mixes the two geoms' values)
    pad_solimp: [0.95, 0.99, 0.001, 0.5, 2.0]
    pad_compliance_mm: 0.5       # the pads' rubber layer: contact acts this far outside the rigid pad [mm]
    stall_speed_mm_s: 2.0        # the fingers count as stopped below this [mm/s]
    stall_time_s: 0.02           # ... for this long [s]
    goal_tolerance_mm: 0.5       # a go_to has arrived within this of its goal [mm]
    status_rate_hz: 100.0        # /franka_sim/gripper/status [Hz], sim time
  person:
    # Where the hand grips the human-held profile, in the profile's frame [m] (toward the marker end).
    grip_offset: [-0.10, 0.0, 0.0]
    # The hand's compliance: a MuJoCo weld between the hand (a mocap body) and the profile,
    # measured at about 2900 N/m at the profile (a 20 N push moves it 7 mm): an arm holding a part
    # still, yielding to the robot's profile (test_sim_person.py).
    weld_solref: [0.012, 1.0]    # [s, -]
    weld_solimp: [0.3, 0.5, 0.001, 0.5, 2.0]
    # MuJoCo's weld torquescale [m]: with 1 the grip hardly resists turning (0.13 Nm/rad); 8 gives
    # about 12 Nm/rad, a wrist holding a part (measured, test_sim_person.py).
    weld_torquescale: 8.0
    # Physiological tremor (reference.md: 6-12 Hz, 50-200 um RMS): a sum of sinusoids per axis of
    # the hand's motion. Behind the hand's compliance the profile moves about 0.6 times as much:
    # 0.1 mm RMS per axis (measured, test_sim_person.py).
    tremor_band_hz: [8.0, 12.0]
    tremor_rms_m: 1.6e-4         # per axis, of the hand [m]
    tremor_components: 4         # [-]
    # Slow drift below 2 Hz, bounded by construction: |d| <= amplitude and |dd/dt| <=
    # 2 pi f_max amplitude (here 1.9 mm/s), slow enough for a tracking robot's joints to stay
    # under the 0.005 rad/s the thesis' duration metric uses.
    drift_band_hz: [0.02, 0.15]
    drift_amplitude_m: 0.002     # per axis [m]
    drift_amplitude_deg: 0.5     # about each axis [deg]
    drift_components: 3          # [-]
    # Carrying the profile to a new pose (/franka_sim/human/target, human_rest -> presentation):
    # minimum-jerk at these mean speeds.
    mean_speed_m_s: 0.2          # [m/s]
    mean_angular_speed_rad_s: 0.8  # [rad/s]
    min_move_time_s: 0.5         # [s]
    # With a scenario's human_rest, the person presents the profile when the controller's
    # TaskInfo.state is one of these.
    present_on_states: [LIFT, REORIENTATION, ALIGNMENT, ASSEMBLY]
  ground_truth_rate_hz: 100.0    # /franka_sim/ground_truth [Hz], sim time
  report_period_s: 10.0          # log the real-time factor and step cost this often (wall) [s]

# Motion capture (OptiTrack, thesis 5.1.3) as franka_sim emulates it, and the calibration chain
# world -> panda_base_OptiTrack -> panda_link0 that the launch files publish as static tf.
mocap:
  bodies: [robot_profile, human_profile, human_hand]
  rate_hz: 250.0                 # [Hz], the thesis' 18 s250e cameras
  latency_s: 0.005               # capture to publication [s] (reference.md: about 5 ms)
  noise_position_m: 5.0e-5       # per axis, standard deviation [m]
  noise_rotation_deg: 0.03       # per axis, standard deviation [deg]
  # Random occlusion: a body starts being hidden with this probability per frame, for a
  # geometric number of frames of this mean (reference.md: up to 1 frame in 8 in a poor set-up).
  occlusion_probability: 0.002   # [-]
  occlusion_mean_frames: 2.0     # [-]
  calibration:
    # The OptiTrack world (Motive's, y up: the base's z is the world's y) to the markers on the robot base.
    world_to_base: {position: [1.25, 0.78, -0.6], quaternion: [0.7071067811865476, -0.7071067811865476, 0.0, 0.0]}
    # The markers on the robot base to panda_link0 (the fingertip-on-marker calibration).
    base_to_link0: {position: [0.012, -0.004, -0.021], quaternion: [0.9999619230641713, 0.0, 0.0, 0.008726535498373935]}
