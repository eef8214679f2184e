"""The method switch (issue #15 item 2, hri_assembly_task.method): config validation, the thesis
method's strategy (plain DLS IK, no SSM, no planned ways, fixed segment durations, the vertical
REORIENTATION as a joint segment, 1 Hz retargets) in the Controller on franka_sim's MuJoCo physics
(test/unit/mujoco_loop.py), and the wrist-singularity evidence of the evaluation
(evaluation.path_margins) on known configurations."""

import math
import shutil
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml

from mujoco_loop import MujocoLoop
from hri_assembly_task.config import ConfigError, JointLimits, load_config
from hri_assembly_task.controller import Controller
from hri_assembly_task.controller.alignment_phase import AlignmentPhase
from hri_assembly_task.controller.thesis_alignment import ThesisAlignment
from hri_assembly_task.evaluation.path_margins import joint_margin, path_margins, sigma_min
from hri_assembly_task.fsm import State
from hri_assembly_task.kinematics import KinematicsSolver
from hri_assembly_task.method import THESIS_IK, Method, configured
from hri_assembly_task.task import load_scenarios
from hri_assembly_task.safety.collision_scene import HELD_HUMAN

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def thesis_config(config):
    return config.updated({"method.name": "thesis"})


class TestConfig:
    def test_default_is_ours(self, config):
        assert config.method.name == "ours" and config.source("method") == "config/method.yaml"

    def test_unknown_method_refused(self, tmp_path):
        """A method that is not ours or thesis: a ConfigError naming the file, the key and the choices."""
        d = Path(shutil.copytree(ROOT / "config", tmp_path / "config"))
        data = yaml.safe_load((d / "method.yaml").read_text())
        data["method"]["name"] = "planner"
        (d / "method.yaml").write_text(yaml.safe_dump(data))
        with pytest.raises(ConfigError) as e:
            load_config(d)
        assert list(e.value.problems) == [f"{d}/method.yaml: method.name: input should be 'ours' or 'thesis' (got 'planner')"]

    def test_unknown_key_refused(self, config):
        with pytest.raises(ConfigError, match="method.thesis.null_space: no such key"):
            config.updated({"method.thesis.null_space": True})

    def test_combinations_refuse_an_unknown_profile(self, config):
        with pytest.raises(ConfigError, match="profile: 'noisy' is not one of ideal, realistic"):
            config.updated({"evaluation.run.combinations": [{"profile": "noisy", "method": "ours"}]})


class TestStrategy:
    def test_ours_changes_nothing(self, config):
        m = Method.from_config(config)
        assert (m.name, m.ssm, m.planned_ways, m.straight_segments, dict(m.durations)) == ("ours", True, True, True, {})
        assert configured(config).kinematics == config.kinematics

    def test_thesis_choices(self, thesis_config):
        """The thesis' durations (Listings A.1-A.6), its 1 Hz retarget, no SSM, no planned ways, joint segments."""
        m = Method.from_config(thesis_config)
        assert m.thesis and not m.ssm and not m.planned_ways and not m.straight_segments
        assert {s: m.duration(s) for s in (State.APPROACH, State.PRE_GRASP, State.LIFT, State.REORIENTATION,
                                           State.ALIGNMENT)} == {
            State.APPROACH: 6.0, State.PRE_GRASP: 3.0, State.LIFT: 3.0, State.REORIENTATION: 7.0, State.ALIGNMENT: 6.0}
        assert m.duration(State.GRASP) is None and m.retarget_period == 1.0

    def test_thesis_ik_is_plain_dls(self, thesis_config):
        """The overlay turns off every addition to Listing B.2 and applies once."""
        cfg = configured(thesis_config)
        ik = cfg.kinematics.ik
        assert (ik.null_space_gain, ik.manipulability_gain, ik.posture_iterations, ik.restarts, ik.error_damping) == (0, 0, 0, 0, 0)
        assert not cfg.kinematics.analytic_ik.enabled
        assert configured(cfg) == cfg and set(THESIS_IK) >= {"kinematics.ik.null_space_gain", "kinematics.analytic_ik.enabled"}

    def test_thesis_ik_has_no_posture_phase(self, config, thesis_config):
        """With the thesis' IK the posture flag changes nothing (no null-space term, no posture phase, no
        analytic seeds), where ours moves the solution along the self-motion for the same targets."""
        ours = KinematicsSolver(config=config)
        plain = KinematicsSolver(config=configured(thesis_config))
        assert plain.analytic is None and ours.analytic is not None
        rng = np.random.default_rng(3)
        ready = np.array(config.robot.ready_pose)
        differ = 0
        for _ in range(6):
            q_goal = ready + rng.uniform(-0.4, 0.4, 7)
            target = plain.forward_kinematics(q_goal)
            a = plain.inverse_kinematics(target, ready, posture=True)
            b = plain.inverse_kinematics(target, ready, posture=False)
            assert (a is None) == (b is None) and (a is None or np.allclose(a, b, rtol=0.0, atol=1e-9))
            if a is not None:
                assert np.linalg.norm(pin.log6(plain.forward_kinematics(a).actInv(target)).vector) < 1e-3
            c, d = ours.inverse_kinematics(target, ready, posture=True), ours.inverse_kinematics(target, ready, posture=False)
            differ += c is not None and d is not None and not np.allclose(c, d, atol=1e-6)
        assert differ > 0   # the test can fail: ours does use its posture phase on these targets

    def test_controller_parts(self, thesis_config):
        c = Controller(thesis_config)
        assert isinstance(c.alignment, ThesisAlignment) and c.kin.analytic is None and not c.motion.planned_ways
        assert type(Controller(load_config()).alignment) is AlignmentPhase

    def test_thesis_sees_no_hand_for_ssm(self, config, thesis_config):
        """The person's hand, seen next to the robot: ours hands it to the planning scene of a solo state (SSM and
        the planned ways keep their distance from it), the thesis method does not."""
        for cfg, expect in ((config, True), (thesis_config, False)):
            c = Controller(cfg)
            c.now = 1.0
            hand = c.kin.forward_kinematics(np.array(cfg.robot.ready_pose))
            c.on_mocap("human_hand", hand, 1.0)
            assert (c.scene(State.APPROACH).hand is not None) is expect


def _thesis_loop(config, name, until):
    sc = next(s for s in load_scenarios(ROOT / "config" / "experiments.yaml") if s.name == name)
    loop = MujocoLoop(config, sc, profile="ideal")
    for _ in range(10):
        loop.step()
    loop.controller.command("start", sc.spec)
    entered, scales = {}, set()
    while loop.t < 40.0 and loop.controller.state.value not in (until, "ERROR", "SAFE_HOLD"):
        loop.step()
        entered.setdefault(loop.controller.state.value, loop.t)
        scales.add(loop.controller.traj.speed_scale)
    return loop, entered, scales


def test_thesis_segments_vertical_reorientation(thesis_config):
    """v_L_front_right with the thesis method (the ideal profile: no motion-capture holds): APPROACH 6 s,
    PRE-GRASP 3 s, LIFT 3 s, REORIENTATION 7 s (Listings A.1-A.5; GRASP takes the gripper's time); the
    REORIENTATION a joint segment ending with x_ee along -z_world (the profile strictly vertical, Algorithm 6);
    never slowed by SSM."""
    loop, t, scales = _thesis_loop(thesis_config, "v_L_front_right", "ALIGNMENT")
    assert loop.controller.state.value == "ALIGNMENT", (loop.states, loop.controller.alert)
    for a, b, length in (("APPROACH", "PRE_GRASP", 6.0), ("PRE_GRASP", "GRASP", 3.0), ("LIFT", "REORIENTATION", 3.0),
                         ("REORIENTATION", "ALIGNMENT", 7.0)):
        # plus the planning job's time (the test config's seeded latency model: tens of ms)
        assert length <= t[b] - t[a] < length + 0.15, (a, t)
    x_ee = loop.controller.kin.forward_kinematics(loop.controller.traj.q_d).rotation[:, 0]
    assert x_ee @ np.array([0.0, 0.0, -1.0]) > 1.0 - 1e-6
    assert scales == {1.0}


def test_thesis_alignment_retargets_at_1_hz(thesis_config):
    """exp1 with the thesis method: the alignment segment is planned once and retargeted every second (a new
    6 s segment from the desired state each time, whether the profile moved or not). The thesis' joint-space
    way to Eq. 5.3's pose sweeps the held profile 4-7 mm into the person's near its end: its checks leave that
    pair out (the thesis checks no profile against profile; contact is its goal), every other pair stays."""
    loop, _, _ = _thesis_loop(thesis_config, "exp1", "ALIGNMENT")
    c = loop.controller
    assert c.state is State.ALIGNMENT, (loop.states, c.alert)
    human = c.fresh_pose("human_profile")
    assert human is not None
    assert HELD_HUMAN in c.alignment.scene(human).allow and HELD_HUMAN not in c.scene(State.ALIGNMENT, human).allow
    start, events, seen = loop.t, c.segment_events, []
    while loop.t < start + 3.5 and c.state is State.ALIGNMENT:
        loop.step()
        if c.segment_events != events:
            events = c.segment_events
            seen.append(loop.t)
    assert c.state is State.ALIGNMENT, (loop.states, c.alert)
    assert len(seen) >= 3 and np.allclose(np.diff(seen[1:]), 1.0, atol=0.05), seen


class TestPathMargins:
    def test_singular_pose(self):
        """All joints zero: the arm stretched up, joints 1, 3, 5 and 7 on one line: sigma_min ~ 0."""
        kin = KinematicsSolver()
        assert sigma_min(kin, np.zeros(7)) < 1e-9
        assert sigma_min(kin, np.array(kin_ready())) > 0.1

    def test_joint_margin(self, config):
        lim = JointLimits.from_config(config)
        q = np.array(kin_ready())
        expect = min(np.min(q - lim.q_min), np.min(lim.q_max - q))
        assert joint_margin(q, lim) == pytest.approx(expect)
        beyond = q.copy()
        beyond[3] = lim.q_max[3] + 0.01
        assert joint_margin(np.vstack([q, beyond]), lim) == pytest.approx(-0.01)

    def test_path(self, config):
        """Along a path from the ready pose to the singular one: the minimum is at the singular end; the
        non-finite samples are skipped; an empty path gives NaN."""
        kin, lim = KinematicsSolver(config=config), JointLimits.from_config(config)
        path = np.linspace(np.array(kin_ready()), np.zeros(7), 50)
        path = np.vstack([path, np.full(7, np.nan)])
        pm = path_margins(kin, path, lim)
        assert pm.min_sigma_min < 1e-9 and pm.min_joint_margin_rad == pytest.approx(joint_margin(path[:-1], lim))
        empty = path_margins(kin, np.zeros((0, 7)), lim)
        assert math.isnan(empty.min_sigma_min) and math.isnan(empty.min_joint_margin_rad)


def kin_ready():
    return load_config().robot.ready_pose
