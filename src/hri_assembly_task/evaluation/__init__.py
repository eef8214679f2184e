"""Evaluation of the experiments (thesis 5.3, 6.1, 6.3): bags in, metrics, tables and figures out.

- :mod:`.assembly`: the assembled relative pose of the two profiles that a task defines;
- :mod:`.bagio`: a rosbag of the thesis 6.1 signals read into :class:`hri_assembly_task.metrics.RunSignals`
  (imports rosbag, hence rospy: the only module here that does);
- :mod:`.plots`: the five panels of the thesis' Figure 6.2;
- :mod:`.report`: metrics.csv and table.md (Table 6.1's layout, beside the thesis' values);
- :mod:`.evaluate`: one bag to metrics and figure;
- :mod:`.runner`: one experiment run through roslaunch on a private master, headless, in lockstep.

Nothing is imported here, so ``import hri_assembly_task.evaluation.report`` stays free of ROS.
"""
