# The controller, its planner, the safety layer and gripper_node (schema:
# hri_assembly_task.config.controller): every gain, limit, margin and rate, each with its source.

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
    limit_margin: 0.03              # keep this far inside the position limits [rad]: impedance tracking overshoots a
                                    #   desired joint at its limit, and the robot stops on the limit (ours)
  # Analytic seeds of KinematicsSolver's IK (hri_assembly_task.analytic_ik, schema AnalyticIKConfig; issue #11,
  # item 7). frankik (He & Liu 2021, "Analytical Inverse Kinematics for Franka Emika Panda - a Geometrical
  # Solver for 7-DOF Manipulators with Unconventional Design", ICCMA) solves the arm in closed form for a
  # given q7; the solver samples q7 and refines the nearest admissible solution numerically.
  analytic_ik:
    enabled: true
    seed_iterations: 20         # the numeric solve from the seed goes first, with this budget [-]: it finds the
                                #   solution continuous with the seed (the analytic grid can miss it near the
                                #   shoulder singularity q2 = 0, where q1 and q3 swing with q7); 97 % of its
                                #   successes take at most 20 (bench_kinematics' targets), its failures all 150
    flange_frame: panda_link8   # frankik's ik() takes this frame's pose (its O_T_EE without the Franka Hand;
                                #   checked at start-up by a round trip, see AnalyticIK.__init__)
    q7_samples: 32              # q7 grid over joint 7's range inside the limit margin [-]; 32 finds a solution
                                #   for 99.4 % of bench/bench_kinematics.py's random reachable targets
    q7_fine_samples: 256        # the grid tried when that one has none [-]: 99.6 % (the numeric solver with
                                #   restarts: 99.6 %)
    ranked_candidates: 12       # nearest admissible candidates checked for manipulability (posture on) [-]
    q7_refinements: 2           # parabolic steps along q7 towards the solution nearest the seed [-]
    # The posture phase on the self-motion (KinematicsSolver._posture_along_self_motion): q7 stepped each way
    # from the seed solve's solution, following its branch. On the 292 of bench_kinematics' 1000 targets where
    # the phase acts (manipulability under the threshold): median manipulability 0.0163 -> 0.0226 (the numeric
    # phase: 0.0223), the threshold reached in 26 % (26 %), 0.84 ms CPU median (2.96 ms), loaded machine.
    posture_q7_step: 0.1        # [rad]
    posture_q7_steps: 30        # [-], each way: the whole of joint 7's range from any q7
    self_check_tolerance: 1.0e-9  # frankik's solution of Pinocchio's flange pose must give back q this closely [rad]

# Grasp coordinate along the robot-held profile, thesis 3.2 (Eq. 3.1-3.3) and Algorithm 2.
grasp:
  c_s: 0.07                     # [m] margin at the sensor (marker-base) end, Eq. 3.1a
  c_a: 0.08                     # [m] margin at the assembly end, Eq. 3.1b
  delta: 0.02                   # [m] preferred grasp this far inside the margin, Eq. 3.2
  qp_eps: 1.0e-12               # [-] PIQP's absolute / relative tolerance (its default 1e-8 leaves x ~1e-7 m off)

# Target poses of the task's states, thesis 5.2.
subtasks:
  approach_offset: 0.20         # [m] APPROACH pose above the grasp point along z_world (Algorithm 1)
  grasp_height: 0.003           # [m] panda_ee (the pads' centre) this far above the profile's axis once grasped, so the
                                #   fingertips clear the table by 5.5 mm against the end-of-descent overshoot (ours; 0 in the thesis)
  pre_grasp_depth: 0.20         # [m] PRE-GRASP: down along z_world (Algorithm 4)
  lift_height: 0.15             # [m] LIFT: up along z_world (Algorithm 5)
  lift_height_vertical: 0.25    # [m] ... when the robot holds the vertical profile: clearance to turn it upright (ours)
  retreat_distance: 0.10        # [m] after ASSEMBLY, back along -z_ee once the gripper opened (issue #4; not in the thesis)
  max_profile_tilt_deg: 20.0    # [deg] the robot's profile must lie on the table, z_r within this of vertical (ours)

# Ruckig segments (thesis 4.4.2, 5.1.4): fractions of Table 4.1's limits, for every segment.
# The thesis stretched its segments to 3-7 s (Listings A.1-A.6) and took 32.5 s for the whole
# L-shape task (Table 6.1); time-optimal segments at these fractions finish it in well under 25 s.
trajectory:
  velocity_scale: 0.5           # [-] of dq_max
  acceleration_scale: 0.3       # [-] of ddq_max
  jerk_scale: 0.05              # [-] of dddq_max (375-500 rad/s^3: smooth enough for the impedance loop to follow)
  tool_speed_near_person: 0.25  # [m/s] panda_ee speed cap in ALIGNMENT / ASSEMBLY: ISO 10218-1 reduced speed
  # Straight end-effector segments (PRE-GRASP, LIFT, RETREAT; JointTrajectory.plan_cartesian). The
  # thesis gave its 0.15-0.20 m PRE-GRASP / LIFT segments 3-7 s (Listings A.2, A.4: 0.03-0.07 m/s);
  # we move onto the part at 0.1 m/s, 40 % of ISO 10218-1's 0.25 m/s reduced speed (ours), with
  # 0.2 s to reach it. Angular limits: the linear ones over a 0.2 m lever arm (the held profile's
  # reach). The joints are checked against the segment limits above (velocity/acceleration/jerk_scale).
  cartesian:
    max_speed: 0.1                # [m/s]
    max_acceleration: 0.5         # [m/s^2]
    max_jerk: 5.0                 # [m/s^3]
    max_angular_speed: 0.5        # [rad/s]
    max_angular_acceleration: 2.5 # [rad/s^2]
    max_angular_jerk: 25.0        # [rad/s^3]
    path_tolerance: 1.0e-4        # [m] a sample farther off the line means a singularity on the way (ours; the IK's 1e-4 m)
    path_tolerance_angle: 1.0e-3  # [rad] ... or farther off the slerp (ours; the IK's 1e-3 rad)
    max_retries: 4                # [-] slow-downs tried when a joint limit is exceeded
    retry_margin: 0.9             # [-] each slow-down aims 10 % under the limit that was exceeded
  # The joint path of straight end-effector segments (hri_assembly_task.cartesian_path, schema CartesianPathConfig;
  # issue #11, item 7): solved at knots along the line, interpolated by a cubic spline, checked at the
  # intervals' midpoints. Figures from test_trajectory.py / bench_core.py on this package's Panda.
  cartesian_path:
    knot_spacing: 0.01              # [m] between knots along the line (a 0.2 m segment: 20 intervals)
    knot_angle: 0.1                 # [rad] ... or about the slerp's axis, whichever needs more knots
    newton_iterations: 8            # [-] damped Newton steps per knot (from the previous knot: 2-3 needed)
    knot_tolerance: 1.0e-9          # [m] a knot is solved within this of the line ...
    knot_tolerance_angle: 1.0e-8    # [rad] ... and this of the slerp
    interpolation_tolerance: 1.0e-6     # [m] a midpoint farther off the line splits its interval (100x under
                                        #   trajectory.cartesian.path_tolerance, so that samples between checked
                                        #   points cannot reach it)
    interpolation_tolerance_angle: 1.0e-5  # [rad] ... or off the slerp (100x under path_tolerance_angle)
    refinements: 3                  # [-] rounds of splitting; what remains counts as the path's error
  # Slowing a running segment down along its path (speed and separation monitoring, issue #7;
  # JointTrajectory.set_speed_scale): while the time scale s changes, every joint's acceleration
  # p'' s^2 + p' s' stays within acceleration_fraction of Table 4.1's ddq_max (a stop along the path
  # brakes with it, like JointTrajectory.stop), and the scale's part of the jerk, |p'| s'', within
  # jerk_fraction of dddq_max (the segments' own jerk is jerk_scale = 0.05 of it).
  speed_scaling:
    acceleration_fraction: 0.95   # [-] 5 % for the bounds changing within a sample (ours)
    jerk_fraction: 0.5            # [-] (ours)

# Filter on the tracked human-held profile (tracking.PoseFilter). Tremor 6-12 Hz, 50-200 um RMS;
# OptiTrack jitter ~0.05 mm (docs/reference.md). A Butterworth (zeta = 1/sqrt(2)) at 2.2 Hz
# attenuates 8 Hz by 22 dB and delays slow motion by sqrt(2)/(2 pi f_n) = 0.10 s.
tracking:
  cutoff_hz: 2.2                # [Hz] natural frequency f_n (the -3 dB cut-off for the Butterworth)
  damping_ratio: 0.7071067811865476   # [-] 1/sqrt(2): Butterworth; 1: critically damped
  deadband_position: 0.0003     # [m] a held-still profile gives a still target (filtered tremor is ~20 um)
  deadband_angle_deg: 0.05      # [deg]
  hold_speed: 0.002             # [m/s] the target holds only once the filtered profile moves slower (filtered tremor: ~1 mm/s)
  hold_angular_speed_deg: 1.0   # [deg/s]
  catch_up_time: 0.1            # [s] a released target joins the filtered pose with this time constant (no jump)

# Joint-space control (thesis 3.5).
# The two rates (docs/interfaces.md, "Two rates"; hri_assembly_task.setpoint): the Controller
# supervises at supervision_rate and streams a preview of the desired joint trajectory; the robot
# side (franka_sim's 1 kHz loop, franka_bridge) plays it against its own measured state.
stream:
  supervision_rate: 250.0         # [Hz] the motion-capture rate (thesis: 250 fps); a divisor of 1 kHz in [100, 1000]
  preview: 0.02                   # [s] each message looks this far ahead: 5 cycles, so up to 4 late cycles change nothing (ours)
  jump_position: 0.01             # [rad] a preview that differs more from the desired state it takes over from is refused (ours)
  jump_velocity: 0.5              # [rad/s] ... likewise; a stop planned 4 ms after the state it started from differs by 0.12 rad/s (ours)
  # Real time: each message's first samples are committed this many cycles ahead, so one that arrives
  # up to (this - 1) cycles late takes over from samples no later decision changed; decisions take
  # effect that much later (lockstep: 1, the robot takes each message up one cycle on). Ours: at 1,
  # 40 % of the cycles came late on this 2-core machine and a retarget then stepped the velocity.
  realtime_commit_cycles: 2
  # Gains a message may ask for: libfranka's default internal joint impedance (Robot::setJointImpedance,
  # 3000..2000 Nm/rad) and dampings near critical for it (ours).
  max_stiffness: [3000.0, 3000.0, 3000.0, 2500.0, 2500.0, 2000.0, 2000.0]   # [Nm/rad]
  max_damping: [150.0, 150.0, 150.0, 150.0, 60.0, 60.0, 60.0]              # [Nm s/rad]

control:
  impedance:
    # Franka's joint_impedance_example_controller gains (franka_ros), thesis Eq. 3.4.
    stiffness: [600.0, 600.0, 600.0, 600.0, 250.0, 150.0, 50.0]    # [Nm/rad]
    damping: [50.0, 50.0, 50.0, 20.0, 20.0, 20.0, 10.0]            # [Nm s/rad]
    inertia_feedforward: false  # add M(q) ddq_d (beyond the thesis)
  position:
    limit_scale: 0.9            # [-] fraction of Table 4.1's dq/ddq/dddq limits the position command may use
    brake_scale: 0.5            # [-] braking deceleration toward a jumped reference, fraction of the acceleration limit
    settle_time: 0.02           # [s] time constant of the final approach to a jumped reference (ours)

controller:
  dt: 0.001                       # the robot's control period [s] (1 kHz, libfranka)
  mode: impedance                 # impedance (thesis Eq. 3.4) or position (the robot's own joint position controller)
  planner: process                # where planning jobs run (planning.py): process (a worker process: no interpreter lock
                                  #   shared with the supervision cycle), thread, or inline (in the cycle: tests)
  # Planning time (controller/jobs.py): a job's result takes effect no earlier than its cost allows.
  planning_time:
    mode: measured                # measured: after ceil(wall time / period) cycles; model: a seeded log-normal per
                                  #   job kind (model_ms); instant: one cycle whatever it cost (the old behaviour, labelled)
    seed: 0                       # [-] the model's random stream
    model_ms:                     # [ms] p50, p95 per job kind (make bench, bench/bench_stack.py; ours)
      pose: [2.0, 90.0]
      straight: [35.0, 45.0]
      alignment: [20.0, 150.0]
      retarget: [0.5, 5.0]
      path_check: [2.0, 4.0]
      back_off: [10.0, 20.0]
      person_request: [1000.0, 5000.0]
  job_deadlines:                  # [s] of a job's own wall time: later, it is abandoned and the state holds,
                                  #   saying which job overran (issue #13; ours: 20x the p95 of make bench)
    pose: 2.0
    straight: 2.0
    alignment: 3.0
    retarget: 0.5
    path_check: 1.0
    back_off: 1.0
    person_request: 8.0         # motion_planning.person_request.deadline (6 s) and the job's overhead
  mocap_max_age: 0.5              # a motion-capture pose older than this is not used to start a motion [s]
  mocap_wait: 2.0                 # a state waits this long for a body motion capture does not see, then ERROR [s]
  announce_wait_after: 0.5        # a state that waits (a planning job, the gripper, the person) says for what after this long [s] (issue #13: within 1 s)
  still_timeout: 10.0             # ALIGNMENT waits this long for the person to hold the profile still, then holds saying so [s] (ours)
  gripper_timeout: 6.0            # longest wait for gripper_node's feedback [s]
  load_timeout: 2.0               # the robot must have taken a load change (/franka_control/set_load) this soon, else ERROR [s]
                                  #   (ours; franka_bridge waits up to hardware.yaml's settle_timeout, 1 s, for the arm at rest)
  gripper_handshake_timeout: 0.5  # a command not acknowledged on /gripper_node/handshake by then is sent again [s] ...
  gripper_handshake_attempts: 3   # ... this many times in all, then ERROR
  alignment:                      # ALIGNMENT: to a stand-off, then a guarded move into contact (beyond the thesis)
    standoff: 0.08                # the robot's profile first stops this far from the person's face, along its normal, clear
                                  #   of the person's profile however the arm swings there [m] ...
    standoff_tolerance: 0.003     # ... reached when the end-effector is this close to that pose [m]
    via_distances: [0.10, 0.20]   # when the way to the stand-off fails the feasibility check (the held profile would cross the person's), through the stand-off moved this much further back along z_h, the first that passes [m] (ours)
    wait_still: true              # plan the alignment only once the person holds the profile still (tracking.PoseFilter.holding)
    insertion_max_speed: 0.05     # then closes the gap along the normal as a guarded move: at most this speed [m/s], slowing
                                  #   to safety.pfl.contact_speed at zero gap (safety.pfl.approach_deceleration)
    preload: 0.002                # ... to at most this past zero gap [m], stopping on the contact below first (0: Eq. 5.3 exactly; 2 mm: the
                                  #   poses measured at the stand-off are off along the normal by up to ~0.5 mm with the realistic profile, ours)
    contact_force: 5.0            # ... until the external force along the face normal exceeds this [N] (the guarded move's contact) ...
    contact_debounce: 0.02        # ... for this long [s]
    adjust_max_offset: 0.010      # the operator's adjustment of the alignment target (CMD_ADJUST, voice "robot higher/lower/left/right",
                                  #   issue #16) is bounded to this per panda_link0 axis [m]: half the 20 mm section of the
                                  #   profiles (thesis 5.1.1), an adjustment rather than a new target
  grasp_check:                    # the held profile as motion capture sees it must be this close to the planned grasp
    max_offset: 0.02              # [m]
    max_angle_deg: 10.0           # [deg]
  retarget_deadband:              # a filtered target that moved less than this is not replanned
    position: 1.0e-4              # [m]
    rotation: 5.0e-4              # [rad]
  ros:
    mocap_frame: world            # the motion-capture world frame (mocap_optitrack's convention)
    mocap_bodies: [robot_profile, human_profile, human_hand]
    lockstep_sync_timeout: 0.5    # longest wait for the simulator's motion-capture frames of a sample [s of wall time]
    calibration_timeout: 2.0      # no world -> panda_link0 calibration on tf this long after start: an error for the operator [s of wall time]
    gripper_connect_wait: 2.0     # lockstep: a gripper command with no connection to gripper_node yet waits this long for one [s of wall time]

# gripper_node (thesis 5.1.2, Eq. 5.2): go_to(width, 100 mm/s, 100 N).
gripper:
  open_width_mm: 85.0             # fully open (2F-85 stroke, Table 4.3)
  close_width_mm: 0.0
  speed_mm_s: 100.0
  force_n: 100.0
  # The grasp is judged against the robot-held profile's width (cell.yaml, profiles.robot.width).
  squeeze_mm: 5.0                 # the grasp aims this far inside the profile so the fingers stall on it at the force limit
  tolerance_mm: 1.0               # "the current opening matches the goal within 1 mm" (5.1.2)
  grasp_tolerance_mm: 2.0         # a stall within this of the profile width is a grasp of the profile
  timeout_s: 5.0
  object_lost_s: 0.08             # after grasp_reached, no object detected this long: the part left the fingers, gripper_failure (issue #7; the firmware re-stalls on a part within its 20 ms stall time) [s]

gripper_node:
  rate: 100.0                     # feedback polling [Hz]

# The safety layer (issue #7; hri_assembly_task.safety). ISO/TS 15066 and ISO 10218 figures as
# in docs/reference.md; everything marked "ours" is an assumption of this project, not a standard.
safety:
  scene:                          # collision scene (safety/scene.py), panda_link0, table top at z = 0
    table_size: [2.0, 2.0, 0.10]  # [m] a box under the table top, wider than the 0.855 m reach (ours)
    table_center: [0.0, 0.0, -0.05]   # [m] so its top face is z = 0 (architecture.md, Frames)
    open_width: 0.085             # [m] finger opening when not holding: the 2F-85's full stroke (Table 4.3)
    clearance:                    # [m] required signed distance per pair group; negative tolerates penetration
      table: 0.001                # the open pads end 2.5 mm above the table at the pick (URDF; ours)
      robot_profile: 0.005        # arm / gripper body vs the robot's profile lying free (ours)
      fingers_robot_profile: 0.0  # the open fingers straddle it at PRE-GRASP, 32 mm either side (URDF)
      human_profile: 0.002        # arm / gripper vs the person's profile (ours; the T's fingers pass 10 mm from it; v_L_side_left's REORIENTATION ends with link 4 3 mm from it)
      held_profile_table: -0.002  # it lies on the table at the start of LIFT: touching is no collision (ours)
      held_profile_human_profile: -0.004  # assembled with zero gap (Eq. 5.3), the guarded move pressing up to controller.alignment.preload (2 mm) past it; 2 mm of tracking error tolerated (ours)
      held_profile_arm: 0.002     # the held profile vs links 0-6 (ours; humh_robv's and v_T50_angle_right's ALIGNMENT pass links 4 and 0 at 4-5 mm)
      hand: 0.0                   # SSM distances (the protective distance is the margin there)
      held_profile_hand: 0.0
  feasibility:                    # safety/feasibility.py
    joint_margin: 0.015           # [rad] a goal closer than this to a Table 4.1 position limit is refused; the planner's IK keeps it too (ours: the impedance loop overshot goals on a limit by up to 9 mrad, closed loop, and the robot's reflex allows 2 mrad beyond, franka_sim.reflexes; v_T50_front_left's straight RETREAT ends 18 mrad inside J5's)
    resolution: 0.01              # [rad] largest joint change between two checked configurations of a path (ours)
  ssm:                            # speed and separation monitoring, ISO/TS 15066 5.5.4 (safety/ssm.py)
    human_speed: 1.6              # v_h [m/s], ISO/TS 15066 (from ISO 13855)
    reaction_time: 0.03           # T_r [s]: OptiTrack latency ~5 ms + a 4 ms frame + ROS ~2 ms + a 1 ms tick, x2.5 (ours)
    stop_latency: 0.01            # t_0 [s]: the stop starts at the next tick, Ruckig's jerk ramp ddq/dddq = 2 ms (ours)
    stop_acceleration_scale: 0.6  # [-] braking time estimated at 60 % of Table 4.1's ddq_max: JointTrajectory.stop brakes at 100 %, a slow-down along the path at trajectory.speed_scaling's 95 % less the segment's own acceleration (acceleration_scale 0.3; ours)
    intrusion_distance: 0.0       # C [m]: the hand's extent beyond the tracked marker is the sphere below (ours)
    human_uncertainty: 0.005      # Z_d [m]: OptiTrack 0.2 mm on a tool tip plus the marker's place on the hand (ours)
    robot_uncertainty: 0.01       # Z_r [m]: the impedance loop's tracking error, 8.3 mm at most (README, closed loop)
    hand_radius: 0.06             # [m] the person's hand around its tracked centre: franka_sim's hand, an ellipsoid of 45 x 35 x 50 mm semi-axes, plus 10 mm (ours)
    hysteresis: 0.02              # [m] a stopped robot starts again only this far beyond S_p(0) (ours)
    scale_rise_rate: 2.0          # [1/s] the speed scale recovers from 0 to 1 in 0.5 s at the fastest (ours)
    stop_when_hand_unknown: true  # no tracked hand: stop (the separation cannot be known)
    retreat_scale: 0.25           # [-] within S_p(0) a motion that brings no near part nearer the hand goes on at this scale; 0: stop (ours)
    retreat_speed_tolerance: 0.005 # [m/s] at scale 1: a near part this slow toward the hand counts as not nearer (numerics of a path the planner keeps within 0.2 mm of its start's distance; ours)
  pfl:                            # power and force limiting, ISO/TS 15066 5.5.5 (safety/pfl.py)
    force_threshold: 40.0         # [N] well under the 140 N quasi-static limit for hands; the thesis saw <= ~15 N aligning (ours)
    release_force: 10.0           # [N] the contact is gone below this ... (ours)
    filter_time_constant: 0.005   # [s] first-order low-pass on the force magnitude (ours)
    debounce_time: 0.004          # [s] ... the filtered force must stay over the threshold this long to trip (ours)
    release_time: 0.5             # [s] ... and under release_force this long to clear (ours)
    back_off_distance: 0.02       # [m] back off along the approach when tripped (ours)
    wrench_is_force_on_robot: false # the sign of O_F_ext_hat_K: franka's (and franka_sim's) is the wrench the robot exerts on its surroundings (a push along +z reads -z)
    contact_speed: 0.02           # [m/s] guarded approach: speed at contact, ~10x under ISO/TS 15066's bound for 40 N (0.19 m/s)
    approach_deceleration: 0.25   # [m/s^2] guarded approach: braking toward the contact speed (ours)
    hand_stiffness: 75000.0       # k [N/m]: ISO/TS 15066 Table A.2, hands and fingers (75 N/mm)
    hand_mass: 0.6                # m_H [kg]: ISO/TS 15066 Table A.3, hands and fingers
    robot_effective_mass: 9.2     # m_R [kg]: ISO/TS 15066 A.3.3, M/2 + m_L; links 1-7 16.1 kg (Gaz et al.) + 2F-85 1 kg + profile ~0.2 kg
  supervision:                    # how the Controller uses the layer (controller.py, issue #7)
    recheck_period: 0.1           # [s] a goal that failed its check is checked again at most this often ...
    recheck_position: 0.002       # [m] ... once a tracked profile moved this far since the last check (or at Resume); also the rest of a running path (ours)
    recheck_angle_deg: 1.0        # [deg] (ours)
    path_samples: 40              # [-] points of a joint segment's path handed to the check (resampled there at feasibility.resolution)
    ssm_period: 0.004             # [s] SSM runs at the motion-capture rate, 250 Hz (its reaction_time counts a 4 ms frame)
    ssm_replan_after: 2.0         # [s] a solo motion SSM has stopped, or slowed to ssm_crawl_scale or less, this long (a hand that stays on its way) holds and plans a way around the hand from where it stopped (ours; rnd_s1_011 of make experiments SET=random waited for ever)
    ssm_crawl_scale: 0.05         # [-] a speed scale this low is no progress: SSM's scale falls with the room left, so a still hand is neared ever more slowly, never reached (ours)
    contact_force_max_age: 0.02   # [s] franka_sim's profile contact force (simulation only) is used while this fresh
    held_profile_debounce_frames: 3  # [-] frames of the held profile off the grasp (controller.grasp_check) in a row before it counts as moved
    pull_force: 20.0              # [N] a force this large on the robot within pull_window makes those frames a pull-out, even when motion capture rejects them as jumps (ours)
    pull_window: 0.5              # [s] (ours)
    recovery_timeout: 3.0         # [s] the robot must be back from a reflex / hold this soon after the Start that asked for error recovery
  mocap:                          # motion-capture faults (safety/mocap_monitor.py)
    timeout: 0.1                  # [s] a body not seen for longer is lost (issue #7)
    max_speed: 3.0                # [m/s] faster than a person moves a hand-held part (ours; ISO 13855's walking speed 1.6, arm 2.0)
    max_angular_speed_deg: 360.0  # [deg/s] (ours)
    position_noise: 0.002         # [m] allowance on top, for jitter (~0.05 mm) and tremor (~0.2 mm) (docs/reference.md), x10
    angle_noise_deg: 1.0          # [deg]
    rejoin_distance: 0.02         # [m] after a jump, followed again once back within this of where it was (ours)
    rejoin_angle_deg: 5.0         # [deg]
    quaternion_tolerance: 0.001   # [-] |q| more than this from 1 is a corrupt sample (tracking.validated_pose)
