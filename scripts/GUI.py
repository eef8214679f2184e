#!/usr/bin/env python3
"""The operator GUI (thesis 3.1, Figure 3.2): hri_assembly_task.gui's Tk panel on the ROS topics.

Publishes hri_assembly_task/TaskInfo commands on ~task_command_topic and std_msgs/String gripper
commands on ~gripper_command_topic; shows the controller's TaskInfo status of ~task_status_topic and
gripper_node's ~gripper_feedback_topic. Private parameters, defaults from the ``gui`` section of
config/hri_assembly_task.yaml: those four topics, status_timeout_s, poll_period_s, max_alert_lines.

    rosrun hri_assembly_task GUI.py
"""

from __future__ import annotations

import queue
import sys
import tkinter as tk
from typing import Any

import rospy
from std_msgs.msg import String

from hri_assembly_task.config import load_config
from hri_assembly_task.gui.model import CommandRequest, ControllerStatus, Instant, PanelModel
from hri_assembly_task.gui.panel import OperatorPanel
from hri_assembly_task.msg import TaskInfo
from hri_assembly_task.task import ProfileGeometry


def status_from_msg(msg: TaskInfo, sim_time: bool) -> ControllerStatus:
    """The fields of a TaskInfo status that the panel shows; its stamp only under simulated time
    (a wall-clock stamp adds nothing to the log's own clock)."""
    return ControllerStatus(
        state=msg.state, previous_state=msg.previous_state, step=int(msg.step), steps=int(msg.steps),
        alert=msg.alert, alert_level=int(msg.alert_level), collaborative_mode=msg.collaborative_mode,
        stamp=msg.header.stamp.to_sec() if sim_time else None, task=msg.task, t_percentage=float(msg.t_percentage),
        assignment=msg.assignment, hand=msg.hand, table_side=msg.table_side,
    )


class GuiNode:
    """The panel in ``root`` wired to ROS. rospy's callbacks run in their own threads and Tk is not
    thread-safe, so they only queue messages; a Tk timer takes them in every poll_period_s."""

    def __init__(self, root: tk.Tk) -> None:
        defaults = load_config()["gui"]
        p: dict[str, Any] = {k: rospy.get_param("~" + k, v) for k, v in defaults.items()}
        self.root = root
        self._sim_time = bool(rospy.get_param("/use_sim_time", False))
        self._poll_ms = max(1, int(round(1000.0 * float(p["poll_period_s"]))))
        self._inbox: queue.SimpleQueue[tuple[str, Any]] = queue.SimpleQueue()
        self.model = PanelModel(status_timeout_s=float(p["status_timeout_s"]), max_alert_lines=int(p["max_alert_lines"]))
        # Not latched: a controller that restarts must not receive an old "start".
        self._command_pub = rospy.Publisher(p["task_command_topic"], TaskInfo, queue_size=10)
        self._gripper_pub = rospy.Publisher(p["gripper_command_topic"], String, queue_size=10)
        self.panel = OperatorPanel(root, self.model, self.now, self._publish_command, self._publish_gripper,
                                   grasp_width_mm=1000.0 * ProfileGeometry(length=0.0).width)
        rospy.Subscriber(p["task_status_topic"], TaskInfo, lambda m: self._inbox.put(("status", m)), queue_size=100)
        rospy.Subscriber(p["gripper_feedback_topic"], String, lambda m: self._inbox.put(("gripper", m.data)), queue_size=10)
        root.protocol("WM_DELETE_WINDOW", self.close)
        root.after(self._poll_ms, self._poll)

    def now(self) -> Instant:
        return Instant.now(rospy.get_time() if self._sim_time else None)

    def close(self) -> None:
        rospy.signal_shutdown("operator closed the window")
        self.root.destroy()

    def _publish_command(self, request: CommandRequest) -> None:
        s = request.spec
        msg = TaskInfo(task=s.task, t_percentage=s.t_percentage, assignment=s.assignment, hand=s.hand,
                       table_side=s.table_side, command=request.command)
        msg.header.stamp = rospy.Time.now()
        self._command_pub.publish(msg)
        rospy.loginfo("GUI: sent %s (%s, t=%.1f %%, %s, %s, %s)", request.command, s.task, s.t_percentage,
                      s.assignment, s.hand, s.table_side)

    def _publish_gripper(self, command: str) -> None:
        self._gripper_pub.publish(String(data=command))
        rospy.loginfo("GUI: gripper %s", command)

    def _poll(self) -> None:
        if rospy.is_shutdown():
            self.root.destroy()
            return
        while True:
            try:
                kind, payload = self._inbox.get_nowait()
            except queue.Empty:
                break
            now = self.now()
            if kind == "status":
                self.panel.append(*self.model.on_status(status_from_msg(payload, self._sim_time), now))
            else:
                self.panel.show_gripper_feedback(payload, now)
        self.model.gripper_connected = self._gripper_pub.get_num_connections() > 0
        self.panel.append(*self.model.check_timeout(self.now()))
        self.panel.refresh()
        self.root.after(self._poll_ms, self._poll)


def main() -> int:
    rospy.init_node("operator_gui")
    try:
        root = tk.Tk()
    except tk.TclError as e:
        rospy.logfatal("GUI: cannot open a window (%s); is DISPLAY set?", e)
        return 1
    GuiNode(root)
    root.mainloop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
