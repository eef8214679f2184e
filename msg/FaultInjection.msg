# A fault injected into franka_sim at run time (tests, the safety layer's fault cases), on
# /franka_sim/fault_injection: the experiment format's `faults:` entry (src/hri_assembly_task/sim/faults.py).
# header.stamp: when it starts, in sim time; zero or a past time = now (a future one makes a
# scripted fault repeat exactly in lockstep).
Header header
string kind         # mocap_loss, mocap_nan, mocap_jump, mocap_freeze, move_human_profile, push_arm, pull_profile, gripper_failure; or clear
string body         # mocap_*: the tracked body (robot_profile, human_profile, human_hand); clear: the body whose faults end, empty = all
float64 duration_s  # how long [s]; 0 = until a clear
float64[] value     # mocap_jump: [dx, dy, dz] [m] in panda_link0 (or one number: along x);
                    # move_human_profile: [x, y, z, qw, qx, qy, qz] in panda_link0;
                    # push_arm, pull_profile: [fx, fy, fz] [N] in panda_link0

string KIND_CLEAR=clear
