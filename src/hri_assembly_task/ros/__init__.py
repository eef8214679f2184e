"""The ROS shell: message conversion and the nodes glue. Imports rospy; the core does not."""
