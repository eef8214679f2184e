"""The controller takes the motion planner's way when its own fails (issue #13 items 1 and 2): in
closed loop (closed_loop.Loop, no ROS), a motion whose straight way fails the check or passes the
person's hand within SSM's distance completes on the planned way, and a planner that finds none
ends in a SAFE_HOLD naming the motion, the state and why."""

from __future__ import annotations

import numpy as np

from closed_loop import Loop
from hri_assembly_task.alignment import alignment_error, assembled_relative_pose
from hri_assembly_task.config import JointLimits
from hri_assembly_task.controller import Controller
from hri_assembly_task.controller.motion import CheckScene, shifted
from hri_assembly_task.motion_planning.planner import PlanningScene
from hri_assembly_task.task import TaskSpec, find_scenario, profiles_from_config
from test_controller import check_limits

#: A robustness scene whose ALIGNMENT's joint line (and via points) hit the person's profile.
BLOCKED_ALIGNMENT = "rob_hL_left_of_robot"
#: The person's hand in the default scene, 70 mm from the arm half way along APPROACH's joint line
#: (under SSM's S_p(0) + hysteresis), over 130 mm from it at both ends [m, panda_link0].
HAND_ON_THE_WAY = np.array([0.472, -0.019, 0.213])


def unhurried(config):
    """Planning deadlines far out: on a loaded machine a search must end on its state-check budget
    (deterministic), not on the wall clock (that case has its own test)."""
    return config.updated({"motion_planning.sampling.deadline": 10.0, "controller.job_deadlines.pose": 120.0,
                           "controller.job_deadlines.straight": 120.0, "controller.job_deadlines.alignment": 120.0})


def start(controller: Controller, scenario, hand=None) -> Loop:
    loop = Loop(controller, scenario.robot_start.copy(), scenario.robot_profile, scenario.human_profile, hand=hand)
    loop.run_for(0.01)
    controller.command("start", scenario.spec if scenario.spec is not None else TaskSpec())
    return loop


def recorded(controller: Controller, method: str) -> list:
    """Every result of the planning job ``method`` (MotionPlanning's), as the Controller took it."""
    seen: list = []
    job = getattr(controller.motion, method)

    def wrapped(req):
        out = job(req)
        seen.append(out)
        return out

    setattr(controller.motion, method, wrapped)
    return seen


def test_alignment_blocked_on_the_straight_way_goes_around(config):
    """rob_hL_left_of_robot: the straight way to the stand-off (and through every via point) takes
    the gripper into the person's profile, which held in SAFE_HOLD for ever; now the ranked goal
    is reached on the planned way, without a hold, the profiles assembled within 2 mm / 1 deg and
    Table 4.1 kept throughout."""
    sc = find_scenario("config/experiments.yaml", BLOCKED_ALIGNMENT)
    c = Controller(unhurried(config))
    plans = recorded(c, "alignment")
    loop = start(c, sc)
    assert loop.run_until("ASSEMBLY", 40.0), (loop.states, c.alert)
    assert "SAFE_HOLD" not in loop.states
    assert plans and plans[0].segment is not None and plans[0].check.ok
    assert plans[0].depth is not None and plans[0].depth >= c.alignment.standoff
    # The way the controller took before: the joint line to the nearest IK solution collides.
    ex, q0 = c.motion.executor, plans[0].segment.q[0]
    q_al, cand = ex.init_align_object(sc.human_profile, c.grasp, sc.spec, q0, posture=True, ee_T_profile=c.ee_T_profile)
    q = ex.solve(shifted(cand, sc.human_profile, c.alignment.standoff, np.zeros(3)), q_al, posture=False)
    straight = c.motion.check(c.motion.line(q0, q), q, CheckScene(c.ee_T_profile, sc.human_profile, None), "alignment")
    assert not straight.ok and straight.check == "collision" and "person's profile" in straight.reason
    loop.run_for(1.0)
    robot, human = profiles_from_config(config)
    mm, deg = alignment_error(loop.robot_profile, loop.human_profile, assembled_relative_pose(sc.spec, robot, human),
                              config.evaluation.profile_symmetry_order)
    assert mm < 2.0 and deg < 1.0, (mm, deg)
    check_limits(loop, JointLimits.from_config(config))


def test_approach_keeps_away_from_the_hand(config):
    """The person's hand held still beside the default APPROACH: its joint line passes the
    hand nearer than SSM's protective distance (SSM would stop it there for as long as the hand
    stays); the planned way keeps the distance, so SSM never stops the robot, and PRE_GRASP follows."""
    sc = find_scenario("config/scenarios.yaml", "default")
    c = Controller(unhurried(config))
    plans = recorded(c, "approach")
    loop = start(c, sc, hand=lambda _t: HAND_ON_THE_WAY)
    scales = []
    while c.state.value != "PRE_GRASP" and loop.t < 20.0:
        loop.step()
        scales.append(c.traj.speed_scale)
    assert c.state.value == "PRE_GRASP", (loop.states, c.alert)
    assert plans[0].segment is not None and plans[0].check.ok
    line = np.vstack((plans[0].segment.q[0], plans[0].q))
    scene = PlanningScene(hand_position=HAND_ON_THE_WAY)
    assert not c.motion.ways.hand_check(c.motion.line(line[0], line[1]), scene).ok
    assert min(scales) > 0.0 and "SAFE_HOLD" not in loop.states
    check_limits(loop, JointLimits.from_config(config))


def test_planner_failure_is_a_named_hold_tried_again(config):
    """The planner finds no way in its time (motion_planning.sampling.deadline 1 us, as on a machine
    loaded beyond it): the blocked ALIGNMENT ends in a SAFE_HOLD (planning) whose alert names the
    state, the motion and why (the straight way's collision with the person's profile, the
    planner's deadline); the robot stands still, and the alignment is planned again after
    safety.supervision's recheck period without anything having moved."""
    sc = find_scenario("config/experiments.yaml", BLOCKED_ALIGNMENT)
    c = Controller(config.updated({"motion_planning.sampling.deadline": 1e-6}))
    plans = recorded(c, "alignment")
    loop = start(c, sc)
    assert loop.run_until("SAFE_HOLD", 40.0), (loop.states, c.alert)
    alert = c.alert
    assert alert.startswith("SAFE_HOLD in ALIGNMENT: planning: the alignment motion failed the planning_time check")
    assert "the straight alignment way fails (collision:" in alert and "person's profile" in alert
    assert "no collision-free way was found" in alert and "deadline" in alert and "plans again by itself" in alert
    assert not np.any(c.traj.dq_d)
    tries = len(plans)
    loop.run_for(c.sup.recheck_period + 0.5)
    assert len(plans) > tries and c.state.value == "SAFE_HOLD"


def test_retreat_from_a_folded_elbow_plans_a_way(config):
    """A folded elbow (J4 -3.0 rad, 0.07 rad from its limit), free space: every straight RETREAT (back, back
    and up, up) follows the elbow and ends with J4 beside its limit. The planned way takes an IK solution
    with the posture terms (and a later goal where the first has none) and passes; before, the way was
    planned to the straight line's own end, beside the limit, and the robot held in RETREAT for good (make
    experiments SET=random SEED=1's rnd_s1_054)."""
    import pinocchio as pin
    from hri_assembly_task.controller.motion import SegmentRequest
    from hri_assembly_task.fsm import State

    c = Controller(config)
    q = np.array([-0.749, -1.514, 2.689, -2.999, -0.869, 1.197, -0.218])
    goals = tuple(c.motion.executor.retreat_poses(c.kin.forward_kinematics(q)))
    speed = min(c.traj.cartesian.max_speed, c.motion.tool_speed)
    req = SegmentRequest("retreat", State.RETREAT, goals, q, CheckScene(None, None, None), False, True, True, False, speed)
    straight = c.motion._straight(req)
    assert not straight.check.ok and straight.check.check == "joint_limits", straight.check
    plan = c.motion.segment(req)
    assert plan.check.ok and plan.motion is not None, plan.check.reason
    end = plan.motion.q[-1]
    lim = JointLimits.from_config(config)
    assert np.all(end - lim.q_min >= 0.015) and np.all(lim.q_max - end >= 0.015)
    assert any(np.allclose(plan.goal.homogeneous, g.homogeneous) for g in goals)
    assert isinstance(plan.goal, pin.SE3)
