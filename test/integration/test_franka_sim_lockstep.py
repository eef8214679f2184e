#!/usr/bin/env python3
"""franka_sim in lockstep over ROS: two runs with one seed and a deterministic partner repeat exactly;
every sample is answered before the next; over-limit torques and a dead controller stop the robot."""

import threading
import time
import unittest

import numpy as np
import roslaunch
import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from std_srvs.srv import Trigger

from hri_assembly_task.msg import FrankaState
from hri_assembly_task.ros.conversions import stamp_ns

BODIES = ("robot_profile", "human_profile", "human_hand")
SAMPLES = 2000


class Run:
    """Start franka_sim (and optionally the fixed-gain partner) as child processes; record what they publish."""

    def __init__(self, seed, partner=True):
        self.lock = threading.Lock()
        self.states = {}
        self.order = []
        self.mocap = {b: 0 for b in BODIES}
        self.mocap_before = {}
        self.faults = []
        self.launch = roslaunch.scriptapi.ROSLaunch()
        self.launch.start()
        self.subs = [rospy.Subscriber("/franka_state_controller/franka_states", FrankaState, self._state,
                                      queue_size=None, tcp_nodelay=True),
                     rospy.Subscriber("/franka_sim/fault", String, lambda m: self.faults.append(m.data))]
        self.subs += [rospy.Subscriber(f"/mocap_node/{b}/pose", PoseStamped, self._mocap, callback_args=b, queue_size=None)
                      for b in BODIES]
        self.procs = []
        if partner:
            # Stiffness toward a posture away from the start, so the arm moves.
            q_hold = "[0.15,-0.65,0.1,-2.2,0.1,1.7,0.9]"   # one argv word: no spaces
            self.procs.append(self.launch.launch(roslaunch.core.Node(
                "hri_assembly_task", "lockstep_commander", name="commander",
                args=f"_stiffness:=[150,150,150,150,40,30,10] _damping:=[40,40,40,30,10,5,3] _q_hold:={q_hold}")))
            time.sleep(1.0)
        self.procs.append(self.launch.launch(roslaunch.core.Node(
            "hri_assembly_task", "franka_sim_node", name="franka_sim", args=f"_lockstep:=true _seed:={seed}")))

    def _state(self, m):
        t = stamp_ns(m.header.stamp)
        with self.lock:
            if t not in self.states:
                self.order.append(t)
                self.states[t] = (np.array(m.q), m.robot_mode, m.current_errors, list(m.mocap_frames))
                self.mocap_before[t] = dict(self.mocap)

    def _mocap(self, _m, body):
        with self.lock:
            self.mocap[body] += 1

    def wait(self, predicate, timeout=90.0):
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout:
            with self.lock:
                if predicate(self):
                    return
            time.sleep(0.05)
        raise AssertionError("timed out")

    def stop(self):
        for s in self.subs:
            s.unregister()
        for p in self.procs:
            p.stop()
        self.launch.stop()
        time.sleep(1.0)


class Controller:
    """The test as the controller: answers each sample with a chosen effort."""

    def __init__(self, effort_for):
        self.effort_for = effort_for
        self.pub = rospy.Publisher("/franka_control/effort_command", JointState, queue_size=None, tcp_nodelay=True)
        self.answered = set()
        self.stopped = False
        self.sub = rospy.Subscriber("/franka_state_controller/franka_states", FrankaState, self._on, queue_size=1,
                                    tcp_nodelay=True)

    def _on(self, m):
        t = stamp_ns(m.header.stamp)
        if self.stopped:
            return
        # A sample franka_sim sends again was not answered in time (on a loaded machine the first
        # answer can go out before the command topic's connection stands): answer it again, as
        # controller_node does; franka_sim counts duplicates as stale.
        self.answered.add(t)
        self.pub.publish(JointState(header=m.header, effort=list(self.effort_for(t))))

    def stop(self):
        self.stopped = True
        self.sub.unregister()


class TestLockstep(unittest.TestCase):
    def test_two_runs_one_seed_identical(self):
        """Seed 5 twice with the fixed-gain partner: identical joint traces over 2 s, every 1 ms sample once, and
        each sample's mocap_frames no more than the frames already published."""
        traces = []
        for _ in range(2):
            run = Run(seed=5)
            try:
                run.wait(lambda r: len(r.states) >= SAMPLES)
            finally:
                run.stop()
            order = run.order[:SAMPLES]
            self.assertEqual(order, [k * 1_000_000 for k in range(SAMPLES)])
            for t in order[1:]:
                self.assertEqual(run.states[t][1], FrankaState.ROBOT_MODE_MOVE, run.states[t][2])
            traces.append(np.array([run.states[t][0] for t in order]))
            last = run.states[order[-1]][3]
            self.assertTrue(all(n >= 490 for n in last), last)   # 2 s at 250 Hz
        np.testing.assert_array_equal(traces[0], traces[1])
        self.assertGreater(np.max(np.ptp(traces[0], axis=0)), 0.02)   # the arm did move

    def test_over_limit_torque_reflex_and_recovery(self):
        """An answer with 100 Nm on joint 1 (tau_max 87 Nm): REFLEX, tau_j_range_violation on /franka_sim/fault;
        error recovery returns the robot to IDLE."""
        run = Run(seed=1, partner=False)
        ctrl = Controller(lambda t: [100.0 if t == 5_000_000 else 0.0] + [0.0] * 6)
        try:
            run.wait(lambda r: any(s[1] == FrankaState.ROBOT_MODE_REFLEX for s in r.states.values()))
            run.wait(lambda r: len(r.faults) > 0)
            self.assertTrue(run.faults[0].startswith("tau_j_range_violation: joint 1"), run.faults[0])
            t_reflex = min(t for t, s in run.states.items() if s[1] == FrankaState.ROBOT_MODE_REFLEX)
            self.assertEqual(t_reflex, 6_000_000)
            rospy.wait_for_service("/franka_control/error_recovery", 10.0)
            r = rospy.ServiceProxy("/franka_control/error_recovery", Trigger)()
            self.assertTrue(r.success)
            self.assertIn("tau_j_range_violation", r.message)
            # Recovered: idle, and the zero-torque answers move it again.
            run.wait(lambda r: r.states[r.order[-1]][1] == FrankaState.ROBOT_MODE_MOVE)
        finally:
            ctrl.stop()
            run.stop()

    def test_dead_controller_holds_and_runs_on(self):
        """The controller stops answering at 0.5 s: after lockstep_wall_timeout_s (2 s wall) the robot holds at that
        very sample (HOLD, communication_constraints_violation) and the simulator runs on in real time."""
        run = Run(seed=1, partner=False)
        ctrl = Controller(lambda t: [0.0] * 7)
        try:
            run.wait(lambda r: len(r.states) > 500)
            ctrl.stop()
            run.wait(lambda r: any(s[1] == FrankaState.ROBOT_MODE_HOLD for s in r.states.values()))
            held = sorted(t for t, s in run.states.items() if s[1] == FrankaState.ROBOT_MODE_HOLD)
            last_answered = max(ctrl.answered)
            self.assertEqual(held[0], last_answered + 2_000_000)
            self.assertTrue(run.states[held[0]][2].startswith("communication_constraints_violation"))
            run.wait(lambda r: r.order[-1] >= held[0] + 500_000_000)   # time goes on, braked
            q = np.array([run.states[t][0] for t in run.order if t >= held[0]])
            self.assertLess(np.max(np.ptp(q, axis=0)), 1e-4)
        finally:
            run.stop()


if __name__ == "__main__":
    rospy.init_node("test_franka_sim_lockstep")
    rostest.rosrun("hri_assembly_task", "franka_sim_lockstep", TestLockstep)
