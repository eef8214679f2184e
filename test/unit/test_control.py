"""Joint impedance (Eq. 3.4), torque-rate limit (Eq. 3.5), saturation, and the position controller;
closed loop on a Pinocchio forward-dynamics plant (pin.aba at 1 ms, gravity-free like the Panda's
torque interface) tracking Ruckig trajectories."""

import numpy as np
import pinocchio as pin
import pytest

from hri_assembly_task.config import JointLimits
from hri_assembly_task.control import ControlError, JointImpedanceController, JointPositionController, rate_limit, saturate
from hri_assembly_task.trajectory import JointTrajectory

K = np.array([600.0, 600.0, 600.0, 600.0, 250.0, 150.0, 50.0])
D = np.array([50.0, 50.0, 50.0, 20.0, 20.0, 20.0, 10.0])
DT = 0.001


@pytest.fixture(scope="module")
def limits(config):
    return JointLimits.from_config(config)


class TestLaws:
    def test_rate_limit_exact(self):
        """Eq. 3.5 with 1 Nm per sample: changes of 2, -3, 0.5, 1 Nm become 1, -1, 0.5, 1 Nm."""
        prev = np.array([0.0, 10.0, -5.0, 1.0, 0.0, 0.0, 0.0])
        tau = prev + np.array([2.0, -3.0, 0.5, 1.0, 0.0, -0.999, 7.0])
        out = rate_limit(tau, prev, np.ones(7))
        np.testing.assert_array_equal(out - prev, [1.0, -1.0, 0.5, 1.0, 0.0, -0.999, 1.0])

    def test_saturate_exact(self, limits):
        """Saturation to Table 4.1: 100 Nm -> 87 on J1, -20 -> -12 on J5, 11.9 unchanged on J7."""
        out = saturate(np.array([100.0, 0, 0, 0, -20.0, 0, 11.9]), limits.tau_max)
        np.testing.assert_array_equal(out, [87.0, 0, 0, 0, -12.0, 0, 11.9])

    def test_eq_3_4_hand_computed(self, limits):
        """tau = c + K (q_d - q) + D (dq_d - dq): q_d - q = 1 mrad, dq_d - dq = 0.01 rad/s, c = 0.1 Nm
        gives 0.6 + 0.5 + 0.1 = 1.2 Nm on J1 and 0.05 + 0.1 + 0.1 = 0.25 Nm on J7 (rate limit not
        binding: the previous command is the result)."""
        ctl = JointImpedanceController(K, D, limits, DT)
        expected = 0.1 + K * 1e-3 + D * 0.01
        ctl.reset(expected)
        q = np.zeros(7)
        tau = ctl.compute(q, q, q + 1e-3, q + 0.01, q, np.full(7, 0.1))
        np.testing.assert_allclose(tau, expected, rtol=1e-12)
        assert tau[0] == pytest.approx(1.2) and tau[6] == pytest.approx(0.25)

    def test_rate_limited_from_rest(self, limits):
        """A 6 Nm request on J1 from 0 Nm rises by exactly 1 Nm per 1 ms sample."""
        ctl = JointImpedanceController(K, D, limits, DT)
        q = np.zeros(7)
        q_d = np.array([0.01, 0, 0, 0, 0, 0, 0])
        out = [ctl.compute(q, q, q_d, q, q, q)[0] for _ in range(8)]
        np.testing.assert_allclose(out, [1, 2, 3, 4, 5, 6, 6, 6], atol=1e-12)

    def test_saturated_in_compute(self, limits):
        """A large error on J5 saturates at 12 Nm once the rate limit lets it get there."""
        ctl = JointImpedanceController(K, D, limits, DT)
        ctl.reset(np.array([0, 0, 0, 0, 11.5, 0, 0]))
        q = np.zeros(7)
        tau = ctl.compute(q, q, np.array([0, 0, 0, 0, 1.0, 0, 0]), q, q, q)
        assert tau[4] == 12.0

    def test_inertia_feedforward(self, limits, solver, ready_pose):
        """With inertia_feedforward the command adds M(q) ddq_d exactly."""
        M = solver.mass_matrix(ready_pose)
        ddq = np.array([0.5, -0.2, 0.1, 0.3, 0.0, 0.0, 0.1])
        ctl = JointImpedanceController(K, D, limits, DT, inertia_feedforward=True)
        ctl.reset(M @ ddq)
        z = np.zeros(7)
        np.testing.assert_allclose(ctl.compute(ready_pose, z, ready_pose, z, ddq, z, M), M @ ddq, atol=1e-12)
        with pytest.raises(ControlError, match="mass_matrix"):
            ctl.compute(ready_pose, z, ready_pose, z, ddq, z)

    @pytest.mark.parametrize("field", range(6))
    def test_nan_refused(self, limits, field):
        """A NaN in any input is a ControlError; the previous command stays the rate limit's reference."""
        ctl = JointImpedanceController(K, D, limits, DT)
        ctl.reset(np.full(7, 0.5))
        args = [np.zeros(7) for _ in range(6)]
        args[field] = np.full(7, np.nan)
        with pytest.raises(ControlError, match="non-finite"):
            ctl.compute(*args)
        np.testing.assert_array_equal(ctl.tau_prev, np.full(7, 0.5))

    def test_from_config(self, config, limits):
        """Gains from config: Franka's example values, feed-forward off."""
        ctl = JointImpedanceController.from_config(config, limits)
        np.testing.assert_array_equal(ctl.stiffness, K)
        np.testing.assert_array_equal(ctl.damping, D)
        assert not ctl.inertia_feedforward
        np.testing.assert_array_equal(ctl.max_delta, np.ones(7))


def closed_loop(solver, plant, limits, ctl, q0, targets, steps_after=300):
    """Run Ruckig segments through the controller on the gravity-free aba plant (semi-implicit Euler, 1 ms).

    Returns the per-sample desired and measured end-effector positions, torques, velocities, positions.
    """
    model, data = plant
    tr = JointTrajectory(limits, DT, 0.5, 0.3, 0.05)
    tr.reset(q0)
    q, dq = q0.copy(), np.zeros(7)
    log = {"ee_d": [], "ee": [], "tau": [], "dq": [], "q": []}
    for target in targets:
        tr.plan(target)
        k_end = None
        k = 0
        while k_end is None or k < k_end:
            q_d, dq_d, ddq_d = tr.step()
            M = np.triu(pin.crba(model, data, q)) + np.triu(pin.crba(model, data, q), 1).T if ctl.inertia_feedforward else None
            tau = ctl.compute(q, dq, q_d, dq_d, ddq_d, solver.coriolis(q, dq), M)
            dq = dq + pin.aba(model, data, q, dq, tau) * DT
            q = q + dq * DT
            log["ee_d"].append(solver.forward_kinematics(q_d).translation)
            log["ee"].append(solver.forward_kinematics(q).translation)
            log["tau"].append(tau)
            log["dq"].append(dq.copy())
            log["q"].append(q.copy())
            k += 1
            if tr.done and k_end is None:
                k_end = k + steps_after
    return {key: np.array(v) for key, v in log.items()}


class TestClosedLoop:
    TARGETS = [np.array([0.35, -0.4, -0.3, -2.4, -0.2, 2.1, 0.4]), np.array([-0.2, -0.2, 0.3, -2.0, 0.3, 1.7, 1.2])]

    @pytest.mark.parametrize("feedforward,max_err", [(False, 0.010), (True, 0.001)])
    def test_tracks_ruckig(self, solver, plant, limits, ready_pose, feedforward, max_err):
        """Eq. 3.4 with Franka's gains tracks two Ruckig segments (0.5 / 0.3 / 0.05 of the limits)
        with the end-effector within 10 mm of the desired one (1 mm with the M(q) feed-forward), ends
        within 0.5 mm, and keeps the torques inside Table 4.1 and their rate at 1 Nm per sample."""
        ctl = JointImpedanceController(K, D, limits, DT, inertia_feedforward=feedforward)
        log = closed_loop(solver, plant, limits, ctl, ready_pose, self.TARGETS)
        err = np.linalg.norm(log["ee"] - log["ee_d"], axis=1)
        assert err.max() < max_err
        assert err[-1] < 0.5e-3
        assert np.all(np.abs(log["tau"]) <= limits.tau_max)
        assert np.all(np.abs(np.diff(log["tau"], axis=0)) <= 1.0 + 1e-9)
        assert np.all(np.abs(log["dq"]) <= limits.dq_max)
        assert np.all(log["q"] >= limits.q_min) and np.all(log["q"] <= limits.q_max)


class TestPositionController:
    def test_feasible_reference_passes_unchanged(self, limits, ready_pose):
        """A Ruckig trajectory (inside the scaled limits) comes out unchanged, to 1e-9 rad."""
        pc = JointPositionController(limits, DT)
        pc.reset(ready_pose)
        tr = JointTrajectory(limits, DT, 0.5, 0.3, 0.05)
        tr.reset(ready_pose)
        tr.plan(ready_pose + np.array([0.5, -0.3, 0.2, 0.4, -0.6, 0.3, 1.0]))
        worst = 0.0
        while not tr.done:
            q_d, dq_d, _ = tr.step()
            worst = max(worst, float(np.max(np.abs(pc.compute(q_d, dq_d) - q_d))))
        assert worst < 1e-9

    def test_step_reference(self, limits, ready_pose):
        """A 0.3 rad step of the reference: the command moves continuously, within 0.9 of the velocity,
        acceleration and jerk limits, settles at the target, and overshoots it by less than 1 mrad."""
        pc = JointPositionController(limits, DT, limit_scale=0.9)
        pc.reset(ready_pose)
        target = ready_pose + 0.3
        q = [ready_pose]
        for _ in range(3000):
            q.append(pc.compute(target))
        q = np.array(q)
        v = np.diff(q, axis=0) / DT
        a = np.diff(v, axis=0) / DT
        j = np.diff(a, axis=0) / DT
        assert np.all(np.abs(v) <= 0.9 * limits.dq_max + 1e-9)
        assert np.all(np.abs(a) <= 0.9 * limits.ddq_max + 1e-6)
        assert np.all(np.abs(j) <= 0.9 * limits.dddq_max * (1 + 1e-6) + 1e-3)
        np.testing.assert_allclose(q[-1], target, atol=1e-9)
        assert np.max(q - target) < 1e-3

    def test_rejoins_a_jumping_reference(self, config, limits, ready_pose):
        """A Ruckig reference that jumps by 0.1 rad mid-motion (a replanning bug upstream): the command
        stays within the limits, continuous, and is back on the moving reference (to 1e-9 rad) within 1 s."""
        pc = JointPositionController.from_config(config, limits, DT)
        pc.reset(ready_pose)
        tr = JointTrajectory(limits, DT, 0.5, 0.3, 0.05)
        tr.reset(ready_pose)
        tr.plan(ready_pose + 1.0, min_duration=4.0)
        cmd, ref = [ready_pose], []
        for k in range(3000):
            q_d, dq_d, _ = tr.step()
            r = q_d + (0.1 if k >= 500 else 0.0)
            ref.append(r)
            cmd.append(pc.compute(r, dq_d))
        cmd, ref = np.array(cmd), np.array(ref)
        v = np.diff(cmd, axis=0) / DT
        a = np.diff(v, axis=0) / DT
        assert np.all(np.abs(v) <= 0.9 * limits.dq_max + 1e-9)
        assert np.all(np.abs(a) <= 0.9 * limits.ddq_max + 1e-6)
        assert np.max(np.abs(cmd[1 + 1500:] - ref[1500:])) < 1e-9

    def test_clipped_to_position_limits(self, limits, ready_pose):
        """A reference beyond J4's upper limit (-0.0698 rad) is clipped to it."""
        pc = JointPositionController(limits, DT)
        pc.reset(ready_pose)
        ref = ready_pose.copy()
        ref[3] = 0.5
        for _ in range(4000):
            q = pc.compute(ref)
        assert q[3] == pytest.approx(limits.q_max[3], abs=1e-9)

    def test_errors(self, limits, ready_pose):
        """compute before reset and a NaN reference are ControlErrors; the last command is kept."""
        pc = JointPositionController(limits, DT)
        with pytest.raises(ControlError, match="reset"):
            pc.compute(ready_pose)
        pc.reset(ready_pose)
        with pytest.raises(ControlError, match="non-finite"):
            pc.compute(np.full(7, np.nan))
        np.testing.assert_array_equal(pc.command[0], ready_pose)
