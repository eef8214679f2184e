"""The Controller's safety layer in closed loop (issue #7): safe hold and resume, motion-capture
faults, contact (PFL) with back-off, speed and separation (SSM), grasp faults, the robot's stops
and a restarted controller, on the gravity-free Pinocchio plant of closed_loop.py."""

import numpy as np
import pinocchio as pin
import pytest

from closed_loop import Loop
from hri_assembly_task.config import JointLimits
from hri_assembly_task.controller.alignment_phase import Insertion
from hri_assembly_task.controller import Controller
from hri_assembly_task.task import TaskSpec, find_scenario
from test_controller import carry, check_limits, make_loop


def run_until_state(loop, state, timeout):
    """Step until the controller is in ``state``; the time it got there [s] (None: it did not)."""
    end = loop.t + timeout
    while loop.t < end:
        loop.step()
        if loop.controller.state.value == state:
            return loop.t
    return None


def continuous(loop, limits, since=0):
    """The desired motion from sample ``since`` on: velocity changes within ddq_max dt (no jump)."""
    q_d = np.array(loop.log["q_d"][since:])
    dq = np.diff(q_d, axis=0) / 1e-3
    return bool(np.all(np.abs(np.diff(dq, axis=0)) <= limits.ddq_max * 1e-3 * 1.05 + 1e-9))


@pytest.fixture(scope="module")
def limits(config):
    return JointLimits.from_config(config)


class TestMotionCapture:
    def test_lost_profile_holds_then_resumes(self, config, limits):
        """The person's profile unseen for 60 ms during ALIGNMENT: nothing happens. Unseen for 0.5 s:
        SAFE_HOLD (motion_capture) 0.1 s after its last frame (safety.mocap.timeout, within a tick),
        naming the body; seen again, the task resumes and reaches ASSEMBLY, aligned, within the limits."""
        loop = make_loop(config, TaskSpec())
        c = loop.controller
        assert loop.run_until("ALIGNMENT", 20.0)
        loop.run_for(0.3)
        t0 = loop.t
        loop.mocap_filter = lambda t, body, pose: None if body == "human_profile" and t0 <= t < t0 + 0.06 else pose
        loop.run_for(0.3)
        assert "SAFE_HOLD" not in loop.states
        t1 = loop.t
        loop.mocap_filter = lambda t, body, pose: None if body == "human_profile" and t1 <= t < t1 + 0.5 else pose
        last_frame = c.mocap.latest["human_profile"][0]
        t_hold = run_until_state(loop, "SAFE_HOLD", 0.5)
        assert t_hold is not None
        assert 0.1 <= t_hold - last_frame <= 0.1 + 0.004 + 0.002
        assert "motion_capture" in c.alert and "human_profile not seen" in c.alert
        assert loop.run_until("ASSEMBLY", 15.0), (loop.states, c.alert)
        assert loop.states[-3:] == ["SAFE_HOLD", "ALIGNMENT", "ASSEMBLY"]
        check_limits(loop, limits)

    def test_nan_and_non_unit_frames_rejected(self, config):
        """Raw frames as the node hands them over (on_mocap_frame) with NaN or a non-unit quaternion
        are rejected with the reason in the alert and never reach the tracked pose; 40 ms of them
        hold nothing, 0.3 s of them is a body not seen (SAFE_HOLD), and good frames resume the task."""
        loop = make_loop(config, TaskSpec())
        c = loop.controller
        assert loop.run_until("ALIGNMENT", 20.0)
        loop.run_for(0.3)
        tracked = c.mocap.latest["human_profile"][1]
        bad = {"position": [np.nan, 0.0, 0.0], "quaternion": [0.0, 0.0, 0.0, 1.0]}

        def corrupt(t0, seconds, frame):
            def f(t, body, pose):
                if body == "human_profile" and t0 <= t < t0 + seconds:
                    c.on_mocap_frame(body, frame["position"], frame["quaternion"], t, pin.SE3.Identity())
                    return None
                return pose
            return f

        loop.mocap_filter = corrupt(loop.t, 0.04, bad)
        loop.run_for(0.01)
        assert "frame rejected" in c.alert and "non-finite" in c.alert
        assert c.mocap.latest["human_profile"][1] is tracked
        loop.run_for(0.2)
        assert "SAFE_HOLD" not in loop.states
        non_unit = {"position": [0.6, 0.05, 0.3], "quaternion": [0.0, 0.0, 0.0, 1.2]}
        loop.mocap_filter = corrupt(loop.t, 0.3, non_unit)
        loop.run_for(0.01)
        assert "not unit" in c.alert
        assert run_until_state(loop, "SAFE_HOLD", 0.3) is not None
        assert loop.run_until("ASSEMBLY", 15.0), (loop.states, c.alert)

    def test_jump_never_followed(self, config):
        """The person's profile seen 0.2 m off for 0.5 s (a jump, faster than a person moves): its
        frames are rejected with the message, the tracked pose and the target never move toward it,
        the body counts as lost after 0.1 s (SAFE_HOLD), and back where it was the task resumes."""
        loop = make_loop(config, TaskSpec())
        c = loop.controller
        assert loop.run_until("ALIGNMENT", 20.0)
        loop.run_for(0.3)
        t0 = loop.t
        shift = pin.SE3(np.eye(3), np.array([0.2, 0.0, 0.0]))
        loop.mocap_filter = lambda t, body, pose: shift * pose if body == "human_profile" and t0 <= t < t0 + 0.5 else pose
        worst = 0.0
        while loop.t < t0 + 0.5:
            loop.step()
            worst = max(worst, float(np.linalg.norm(c.mocap.human_filtered[1].translation - loop.human_profile.translation)))
        assert worst < 0.005
        assert "SAFE_HOLD" in loop.states
        assert any("jumped 200 mm" in e for _, e in c.events)
        assert loop.run_until("ASSEMBLY", 15.0), (loop.states, c.alert)


class TestFeasibility:
    def test_profile_across_the_path_holds_until_moved(self, config, limits):
        """The person's profile held across the robot's way to its profile: SAFE_HOLD before APPROACH
        moves, naming the collision check, the parts and where on the path; carried away (at a human
        speed) the check passes on a new pose and APPROACH goes on to PRE_GRASP."""
        sc = find_scenario("config/scenarios.yaml", "default")
        across = pin.SE3(pin.utils.rotate("z", np.pi / 2), np.array([0.373, -0.119, 0.312]))  # mid-way
        loop = make_loop(config, TaskSpec(), across)
        c = loop.controller
        q0 = loop.q.copy()
        assert run_until_state(loop, "SAFE_HOLD", 1.0) is not None
        assert "approach" in c.alert and "collision" in c.alert and "person's profile" in c.alert
        assert "% of the path" in c.alert or "at the goal" in c.alert
        loop.run_for(0.5)
        assert np.linalg.norm(loop.q - q0) < 1e-3
        carry(loop, sc.human_profile, 2.0)
        assert loop.run_until("PRE_GRASP", 15.0), (loop.states, c.alert)
        assert loop.states[1:4] == ["APPROACH", "SAFE_HOLD", "APPROACH"]
        check_limits(loop, limits)

    def test_operator_stop_during_a_feasibility_hold(self, config):
        """Stop adds the operator's cause to a hold: the check passing no longer resumes it; Resume does."""
        sc = find_scenario("config/scenarios.yaml", "default")
        across = pin.SE3(pin.utils.rotate("z", np.pi / 2), np.array([0.373, -0.119, 0.312]))
        loop = make_loop(config, TaskSpec(), across)
        c = loop.controller
        assert run_until_state(loop, "SAFE_HOLD", 1.0) is not None
        c.command("stop")
        carry(loop, sc.human_profile, 1.5)
        loop.run_for(3.0)
        assert c.state.value == "SAFE_HOLD" and dict(c.status().holds).keys() == {"operator"}
        c.command("resume")
        assert loop.run_until("PRE_GRASP", 15.0), (loop.states, c.alert)


class TestContact:
    def test_push_stops_backs_off_and_resumes(self, config, limits):
        """A 60 N push on the end-effector during APPROACH (franka's sign: the robot exerts -60 N):
        SAFE_HOLD (contact) within 14 ms, a jerk-limited stop, then a 20 mm back-off along the
        approach's reverse; the push over, the hold clears (0.5 s under 10 N) and APPROACH goes on
        to PRE_GRASP; continuous and within Table 4.1 throughout."""
        loop = make_loop(config, TaskSpec())
        c = loop.controller
        loop.run_for(0.6)
        assert c.state.value == "APPROACH" and np.any(c.traj.dq_d)
        t0 = loop.t
        v = c.kin.frame_jacobian(c.traj.q_d, c.kin.ee_frame, pin.LOCAL_WORLD_ALIGNED)[:3] @ c.traj.dq_d
        loop.wrench = lambda t: np.array([0.0, 0.0, -60.0, 0, 0, 0]) if t0 <= t < t0 + 0.3 else np.zeros(6)
        t_hold = run_until_state(loop, "SAFE_HOLD", 0.1)
        # 5 ms filter + 4 ms debounce + a supervision cycle (PFL runs at the supervision rate) + a sample
        assert t_hold is not None and t_hold - t0 <= 0.009 + c.period + 0.0015
        assert "contact" in c.alert and "N over the 40 N limit" in c.alert
        while not c.traj.done:
            loop.step()
        stopped = c.kin.forward_kinematics(c.traj.q_d).translation
        loop.run_for(0.05)
        while not c.traj.done:
            loop.step()
        backed = c.kin.forward_kinematics(c.traj.q_d).translation
        assert np.linalg.norm(backed - stopped) == pytest.approx(0.02, abs=1e-3)
        assert np.dot(backed - stopped, v / np.linalg.norm(v)) < -0.019
        assert loop.run_until("PRE_GRASP", 15.0), (loop.states, c.alert)
        assert loop.states[1:4] == ["APPROACH", "SAFE_HOLD", "APPROACH"]
        check_limits(loop, limits)
        assert continuous(loop, limits)

    def test_guarded_insertion_meets_contact_slowly(self, config):
        """ALIGNMENT's insertion is pfl.GuardedApproach: the desired depth closes at most at the
        insertion speed and at the contact speed (0.02 m/s) at zero gap."""
        loop = make_loop(config, TaskSpec())
        c = loop.controller
        depths = []
        while loop.t < 30.0 and c.state.value != "ASSEMBLY":
            loop.step()
            on_cycle = round(loop.t / c.dt) % c.stream_params.steps_per_cycle == 0
            if on_cycle and c.state.value == "ALIGNMENT" and c.alignment.insertion is Insertion.INSERT:
                depths.append(c.alignment.depth)
        rate = -np.diff(depths) / c.period
        assert rate.max() <= c.alignment.guarded.max_speed + 1e-9
        assert rate[-1] <= c.alignment.guarded.params.contact_speed + 1e-3


class TestSpeedAndSeparation:
    def test_hand_near_the_path_slows_and_stops_the_robot(self, config, limits):
        """The person's hand put on the way of APPROACH: the motion slows (scale under 5 % for over a
        second as the hand's separation nears S_p(0)), stops on its path (desired velocity 0, the mode
        SSM), and goes on once the hand is withdrawn, to PRE_GRASP;
        the desired motion continuous and within Table 4.1 throughout."""
        on_path = np.array([0.38, -0.14, 0.31])
        loop = make_loop(config, TaskSpec())
        c = loop.controller
        t0 = loop.t

        home = (loop.human_profile * loop.grip).translation

        def hand(t):
            # From where it holds the profile onto the path and back, at 1 m/s (motion capture
            # rejects faster jumps).
            d = float(np.linalg.norm(home - on_path))
            s = min(max(t - t0, 0.0), d) if t < t0 + 2.0 else max(d - (t - t0 - 2.0), 0.0)
            return home + (on_path - home) * (s / d)

        loop.hand = hand
        scales = []
        stopped = 0
        while loop.t < t0 + 3.0:
            loop.step()
            scales.append(c.traj.speed_scale)
            if c.traj.speed_scale == 0.0 and c.state.value == "APPROACH":
                stopped += 1
                assert not np.any(c.traj.dq_d)
        # Nearer than S_p(0) + hysteresis it stops; on the way there the scale falls with the room left.
        assert min(scales) == 0.0 and stopped > 50 and np.sum(np.array(scales) < 0.05) > 1000
        assert c.state.value == "APPROACH" and c.status().collaborative_mode == "speed_and_separation_monitoring"
        assert "Speed and separation" in c.alert
        assert loop.run_until("PRE_GRASP", 15.0), (loop.states, c.alert)
        check_limits(loop, limits)
        assert continuous(loop, limits)

    def test_hand_that_stays_on_the_way_is_planned_around(self, config, limits):
        """The hand put on the way of APPROACH and left there: SSM slows the robot ever more (its scale falls with
        the room left: it would crawl toward the hand for ever); once the scale has been at most
        safety.supervision.ssm_crawl_scale for ssm_replan_after it holds, plans a way around the hand from where it
        stopped and goes on to PRE_GRASP with the hand still there."""
        on_path = np.array([0.479, -0.031, 0.267])   # 38 mm from the straight way, 123 mm from its ends
        loop = make_loop(config, TaskSpec())
        c = loop.controller
        t0 = loop.t
        home = (loop.human_profile * loop.grip).translation
        d = float(np.linalg.norm(home - on_path))
        loop.hand = lambda t: home + (on_path - home) * (min(max(t - t0, 0.0), d) / d)   # 1 m/s, then it stays
        stopped_at = None
        while loop.t < t0 + 8.0 and stopped_at is None:
            loop.step()
            if c.separation.regime != "clear" and c.traj.speed_scale <= config.safety.supervision.ssm_crawl_scale:
                stopped_at = loop.t
        assert stopped_at is not None and c.state.value == "APPROACH", (loop.states, c.alert)
        held = run_until_state(loop, "SAFE_HOLD", 3.0)
        assert held is not None and held - stopped_at >= config.safety.supervision.ssm_replan_after - 0.01
        assert "planning a way around the hand" in c.alert
        assert loop.run_until("PRE_GRASP", 15.0), (loop.states, c.alert)   # on main before this: APPROACH after 25 s
        assert any("moving away from the person's hand" in e for _, e in c.events)
        assert np.allclose(loop.hand(loop.t), on_path)
        check_limits(loop, limits)
        assert continuous(loop, limits)

    def test_no_hand_tracked_stops(self, config):
        """No hand seen at all (safety.ssm.stop_when_hand_unknown): the robot does not start its APPROACH."""
        sc = find_scenario("config/scenarios.yaml", "default")
        loop = Loop(Controller(config), sc.robot_start.copy(), sc.robot_profile, sc.human_profile, hand=lambda t: None)
        loop.run_for(0.01)
        loop.controller.command("start", TaskSpec())
        loop.run_for(1.0)
        assert loop.controller.state.value == "APPROACH"
        assert np.linalg.norm(loop.q - sc.robot_start) < 1e-3 and "not tracked" in loop.controller.alert


class TestGrasp:
    def test_grasp_on_nothing_is_an_error(self, config):
        """The robot's profile slid 10 cm away while the gripper went down: the fingers close on
        nothing, gripper_failure: ERROR naming the failed grasp; nothing moves afterwards."""
        loop = make_loop(config, TaskSpec())
        c = loop.controller
        assert loop.run_until("PRE_GRASP", 10.0)
        for _ in range(200):   # 0.5 m/s sideways, as a push would slide it
            loop.robot_profile = pin.SE3(loop.robot_profile.rotation, loop.robot_profile.translation + [0.0, 0.0005, 0.0])
            loop.step()
        assert run_until_state(loop, "ERROR", 10.0) is not None
        assert "grasp failed" in c.alert and c.alert_level == 3
        loop.run_for(0.5)
        q = loop.q.copy()
        loop.run_for(1.0)
        assert np.linalg.norm(loop.q - q) < 1e-4

    def test_pulled_out_is_an_error_a_glitch_is_not(self, config):
        """During LIFT the held profile leaves the gripper at 5 m/s (faster than a person moves: its
        frames are rejected for following) right after a 40 N pull: ERROR, 'pulled out', within 3
        frames. The same frames without a force are a motion-capture glitch: SAFE_HOLD (the body
        lost), not ERROR."""
        for pull in (True, False):
            loop = make_loop(config, TaskSpec())
            c = loop.controller
            assert loop.run_until("LIFT", 10.0)
            loop.run_for(0.3)
            t0 = loop.t
            if pull:
                loop.wrench = lambda t: np.array([0.0, 40.0, 0.0, 0, 0, 0]) if t0 <= t < t0 + 0.02 else np.zeros(6)
            loop.attached = None
            p0 = loop.robot_profile.translation.copy()
            while loop.t < t0 + 0.3 and c.state.value == "LIFT":
                loop.robot_profile = pin.SE3(loop.robot_profile.rotation, p0 + [0.0, 5.0 * (loop.t - t0), 0.0])
                loop.step()
            if pull:
                assert c.state.value == "ERROR" and "pulled out" in c.alert, c.alert
                assert loop.t - t0 <= 3 * 0.004 + 0.02
            else:
                assert c.state.value == "SAFE_HOLD" and "robot_profile not seen" in c.alert, c.alert


class TestRobotStops:
    def test_reflex_is_an_error(self, config):
        """The robot's reflex (robot_mode REFLEX) in a running task: ERROR with libfranka's reason;
        Reset asks for error recovery."""
        loop = make_loop(config, TaskSpec())
        c = loop.controller
        loop.run_for(0.5)
        loop.robot_mode, loop.robot_errors = 2, "joint_velocity_violation: joint 2"
        loop.run_for(0.01)
        assert c.state.value == "ERROR" and "reflex" in c.alert and "joint_velocity_violation" in c.alert
        c.command("reset")
        loop.run_for(0.01)
        assert c.state.value == "IDLE" and list(c.recovery_requests) == ["reset"]

    def test_restarted_controller_waits_for_start(self, config):
        """A controller started with the robot held by franka's watchdog (HOLD): IDLE, saying so, and
        the arm not commanded anywhere for 1 s; Start asks for error recovery and APPROACH begins
        only once the robot is back (IDLE), from where the brakes held it."""
        sc = find_scenario("config/scenarios.yaml", "default")
        q_held = sc.robot_start + 0.05
        loop = Loop(Controller(config), q_held.copy(), sc.robot_profile, sc.human_profile, robot_mode=3,
                    robot_errors="communication_constraints_violation: no command for 2 s")
        c = loop.controller
        loop.run_for(1.0)
        assert c.state.value == "IDLE" and "stopped" in c.alert and "Start" in c.alert
        np.testing.assert_allclose(c.traj.q_d, q_held)
        c.command("start", TaskSpec())
        loop.run_for(0.2)
        assert c.state.value == "IDLE" and list(c.recovery_requests) == ["start"]
        loop.robot_mode, loop.robot_errors = 0, ""
        assert loop.run_until("APPROACH", 0.1)
        np.testing.assert_allclose(loop.log["q_d"][-1], q_held, atol=1e-3)
        assert loop.run_until("PRE_GRASP", 10.0), (loop.states, c.alert)

    def test_missing_calibration_refuses_start(self, config):
        """Without the motion-capture calibration, Start is refused with an error naming it; once
        it is there, Start works."""
        sc = find_scenario("config/scenarios.yaml", "default")
        loop = Loop(Controller(config), sc.robot_start.copy(), sc.robot_profile, sc.human_profile)
        c = loop.controller
        c.set_calibration_error("no transform world -> panda_link0 on tf")
        assert c.alert_level == 3 and "world -> panda_link0" in c.alert
        c.command("start", TaskSpec())
        loop.run_for(0.05)
        assert c.state.value == "IDLE" and "refused" in c.alert
        c.set_calibration_error(None)
        c.command("start", TaskSpec())
        loop.run_for(0.05)
        assert c.state.value == "APPROACH"
