<?xml version="1.0"?>
<package format="3">
  <name>hri_assembly_task</name>
  <version>0.1.0</version>
  <description>
    Human-robot collaborative assembly of two aluminium profiles (L or T) with a Franka Emika Panda
    and a Robotiq 2F-85: operator GUI, grasp QP, motion-capture tracking, Ruckig trajectories and
    joint impedance control, with a MuJoCo stand-in for the robot, the gripper and OptiTrack.
    A Python rewrite of the thesis "Human-Robot Collaboration Framework for Industrial Assembly
    Tasks" (C. De Vittorio, Politecnico di Torino / EPFL LASA, 2025).
  </description>
  <maintainer email="dev@example.com">hri_assembly_task developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>

  <exec_depend>rospy</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>tf2_geometry_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>

  <test_depend>rostest</test_depend>
</package>
