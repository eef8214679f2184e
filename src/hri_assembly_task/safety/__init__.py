"""The safety layer's pure-Python core (issue #7): feasibility of a motion, speed and separation
monitoring, power and force limiting, motion-capture faults. No ROS; the Controller and the nodes
wire them in."""
