# Numerical telemetry of the controller, for plots and metrics (thesis Appendix A "Data.msg",
# and the signals of thesis 6.1). Joint quantities are for panda_joint1..7; all poses and the
# wrench are in panda_link0.
Header header
string state

float64[7] q             # measured joint positions [rad]
float64[7] q_d           # desired joint positions (Ruckig) [rad]
float64[7] dq            # measured joint velocities [rad/s]
float64[7] dq_d          # desired joint velocities [rad/s]
float64[7] ddq_d         # desired joint accelerations [rad/s^2]
float64[7] tau_cmd       # commanded torque, gravity-free as the robot takes it [Nm]
float64[7] tau_measured  # measured joint torque tau_J [Nm]

geometry_msgs/Pose ee_pose_d    # desired end-effector (panda_ee) pose, FK of q_d
geometry_msgs/Pose ee_pose      # measured end-effector pose (O_T_EE)
geometry_msgs/Wrench wrench_ext # estimated external wrench at the end-effector, O_F_ext_hat_K [N, Nm]
