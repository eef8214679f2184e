"""The thesis' metrics (6.3, Table 6.1) and ours on hand-computed synthetic signals."""

import numpy as np
import pytest

from hri_assembly_task.config import JointLimits
from synthetic import synthetic_run

from hri_assembly_task.metrics import (
    ExperimentMetrics, MetricParams, MetricsError, Outcome, RunSignals, compute_metrics, count_episodes,
    ee_rmse, joint_rmse, joint_rmse_per_joint, limit_violations, motion_window, moving_average,
    run_outcome, state_changes, tau_rms_mean, tau_rms_per_joint,
)

DT = 0.001  # [s] the 1 kHz control rate


def velocity_profile() -> tuple[np.ndarray, np.ndarray]:
    """1000 samples at 1 kHz: still, J3 at 0.1 rad/s (samples 100-299), a stop (300-399) as
    between two states, J3 at 0.05 rad/s (400-699), still again (700-999)."""
    t = np.arange(1000) * DT
    dq = np.zeros((1000, 7))
    dq[100:300, 2] = 0.1
    dq[400:700, 2] = 0.05
    return t, dq


class TestMovingAverage:
    def test_trailing_values(self):
        """A 3-sample trailing average of 3, 6, 9, 12 is 3, 4.5, 6, 9 (the first samples use what there is)."""
        np.testing.assert_allclose(moving_average([3.0, 6.0, 9.0, 12.0], 3), [3.0, 4.5, 6.0, 9.0])

    def test_columns_independent(self):
        """Each column is averaged on its own."""
        x = np.column_stack([np.ones(10), np.arange(10.0)])
        y = moving_average(x, 7)
        np.testing.assert_allclose(y[:, 0], 1.0)
        assert y[9, 1] == pytest.approx(np.mean(np.arange(3.0, 10.0)))


class TestDuration:
    def test_hand_computed_window(self):
        """Onset at sample 100 (0.1/7 >= 0.005 at once); the 7-sample average of 0.05 rad/s stays >= 0.005
        while at least one of its 7 samples is still moving, i.e. up to sample 705, so the robot is still
        from sample 706: duration 0.706 - 0.100 = 0.606 s. The stop at samples 300-399 does not end it."""
        t, dq = velocity_profile()
        w = motion_window(t, dq, 0.005, 7, 0.005)
        assert (w.i_start, w.i_settled) == (100, 706)
        assert w.duration == pytest.approx(0.606, abs=1e-12)

    def test_noise_below_threshold_is_not_motion(self):
        """Sensor noise of +-0.004 rad/s on every joint neither starts nor prolongs the motion."""
        t, dq = velocity_profile()
        noise = 0.004 * np.where(np.arange(1000) % 2 == 0, 1.0, -1.0)[:, None] * np.ones((1, 7))
        w = motion_window(t, dq + noise, 0.005, 7, 0.005)
        assert w.i_start == 100 and w.i_settled == 706

    def test_not_settled_at_window_end(self):
        """If the window ends while the averaged velocity is still above the threshold, there is no duration."""
        t, dq = velocity_profile()
        w = motion_window(t, dq, 0.005, 7, 0.005, i_end=705)
        assert w.moved and not w.settled and np.isnan(w.duration)

    def test_window_end_cuts_later_motion(self):
        """Motion after the end of the evaluated window (the retreat) does not count."""
        t, dq = velocity_profile()
        dq[900:, 0] = 0.2
        assert motion_window(t, dq, i_end=850).i_settled == 706
        assert not motion_window(t, dq).settled

    def test_never_moved(self):
        """A robot that never moves has no onset and no duration."""
        t = np.arange(100) * DT
        w = motion_window(t, np.zeros((100, 7)))
        assert not w.moved and np.isnan(w.duration)

    def test_bad_input(self):
        """NaN velocities and wrong shapes are refused with the signal's name."""
        t, dq = velocity_profile()
        dq[5, 1] = np.nan
        with pytest.raises(MetricsError, match=r"dq: non-finite value at sample 5"):
            motion_window(t, dq)
        with pytest.raises(MetricsError, match=r"dq: expected shape \(N, 7\)"):
            motion_window(t, np.zeros((1000, 6)))


class TestTracking:
    def test_ee_rmse_is_the_3d_distance(self):
        """A constant error (3, 4, 0) mm is an RMSE of 5 mm; half the time 6 mm, half 0: 6/sqrt(2) mm."""
        p_d = np.zeros((10, 3))
        assert ee_rmse(p_d, np.tile([0.003, 0.004, 0.0], (10, 1))) == pytest.approx(0.005)
        p = np.zeros((10, 3))
        p[:5, 0] = 0.006
        assert ee_rmse(p_d, p) == pytest.approx(0.006 / np.sqrt(2))

    def test_joint_rmse_mean_over_joints(self):
        """Joint j off by (j + 1) mrad: per joint RMSE (j + 1) mrad, mean 4 mrad; a sine of amplitude A has RMSE A/sqrt(2)."""
        q = np.zeros((50, 7))
        q_d = np.tile(0.001 * np.arange(1, 8), (50, 1))
        np.testing.assert_allclose(joint_rmse_per_joint(q_d, q), 0.001 * np.arange(1, 8))
        assert joint_rmse(q_d, q) == pytest.approx(0.004)
        s = 0.01 * np.sin(2 * np.pi * np.arange(1000) / 100)
        assert joint_rmse_per_joint(np.tile(s[:, None], (1, 7)), np.zeros((1000, 7)))[0] == pytest.approx(0.01 / np.sqrt(2))

    def test_length_mismatch(self):
        """Desired and measured signals of different lengths are refused."""
        with pytest.raises(MetricsError, match="different lengths"):
            joint_rmse(np.zeros((5, 7)), np.zeros((6, 7)))


class TestTorque:
    def test_tau_rms_mean_thesis_magnitude(self):
        """J2 at a constant 40 Nm, the other six a square wave of +-7 Nm: RMS 40 and 7, mean (40 + 6 * 7) / 7 = 11.71 Nm,
        the magnitude of the thesis' 11.07 Nm with its J2 at 35-46 Nm."""
        tau = np.tile(np.where(np.arange(200) % 2 == 0, 7.0, -7.0)[:, None], (1, 7))
        tau[:, 1] = 40.0
        np.testing.assert_allclose(tau_rms_per_joint(tau), [7, 40, 7, 7, 7, 7, 7])
        assert tau_rms_mean(tau) == pytest.approx(82.0 / 7.0)


class TestLimits:
    def test_episodes_and_samples(self):
        """J4 above q_max for samples 10-19 and 30-34 (2 episodes, 15 samples); J5 over dq_max once; J6's command
        over 12 Nm for 3 samples; a measured torque exactly at 87 Nm is not beyond: 4 episodes in all."""
        lim = JointLimits.from_config()
        n = 100
        q = np.tile([0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0], (n, 1))
        q[10:20, 3] = -0.05
        q[30:35, 3] = -0.06
        dq = np.zeros((n, 7))
        dq[50, 4] = -2.7
        tau_cmd = np.zeros((n, 7))
        tau_cmd[60:63, 5] = 12.5
        tau_meas = np.zeros((n, 7))
        tau_meas[:, 1] = 87.0
        lv = limit_violations(q, dq, tau_cmd, tau_meas, lim)
        assert lv.episodes == {"q": 2, "dq": 1, "tau_cmd": 1, "tau_measured": 0}
        assert lv.samples == {"q": 15, "dq": 1, "tau_cmd": 3, "tau_measured": 0}
        assert lv.total_episodes == 4
        tau_meas[70, 1] = 90.0
        lv = limit_violations(q, dq, tau_cmd, tau_meas, lim)
        assert lv.episodes["tau_measured"] == 1 and lv.total_episodes == 4 and lv.total_samples == 19

    def test_count_episodes(self):
        """Runs of True per column, a run at the first sample included."""
        m = np.array([[1, 0], [1, 1], [0, 1], [1, 0]], dtype=bool)
        assert count_episodes(m) == 3
        assert count_episodes(np.zeros((0, 7), dtype=bool)) == 0


class TestOutcome:
    def test_states(self, config):
        """DONE through ASSEMBLY succeeds; ERROR anywhere, or no ASSEMBLY, or nothing logged, does not."""
        p = MetricParams.from_config(config)
        ok = ["IDLE", "APPROACH", "PRE_GRASP", "GRASP", "LIFT", "ALIGNMENT", "ASSEMBLY", "RELEASE", "RETREAT", "DONE"]
        nan = float("nan")
        assert run_outcome(ok, nan, nan, p) == Outcome(True, "DONE")
        assert run_outcome(["IDLE", "APPROACH", "ERROR"], nan, nan, p) == Outcome(False, "ERROR", "ended in ERROR, not DONE")
        assert run_outcome(["IDLE", "APPROACH", "ERROR", "IDLE", "DONE"], nan, nan, p) == \
            Outcome(False, "DONE", "passed through ERROR")
        assert run_outcome(["IDLE", "ALIGNMENT", "DONE"], nan, nan, p) == Outcome(False, "DONE", "never in ASSEMBLY")
        assert run_outcome([], nan, nan, p) == Outcome(False, "", "ended in no state, not DONE")

    def test_alignment_thresholds(self, config):
        """A completed run within 2 mm and 1 deg succeeds (issue #4); beyond either, it does not; an
        alignment that was not measured (no ground truth) is not held against it."""
        p = MetricParams.from_config(config)
        ok = ["IDLE", "ASSEMBLY", "DONE"]
        assert run_outcome(ok, 2.0, 1.0, p).success
        assert run_outcome(ok, 2.01, 0.5, p) == Outcome(False, "DONE", "alignment 2.01 mm / 0.50 deg beyond 2 mm / 1 deg")
        assert not run_outcome(ok, 0.5, 1.01, p).success
        assert run_outcome(ok, float("nan"), float("nan"), p).success

    def test_state_changes(self):
        """Consecutive repeats collapse to the first time of each state; empty states are skipped."""
        assert state_changes([0, 1, 2, 3, 4], ["", "A", "A", "B", "A"]) == [(1.0, "A"), (3.0, "B"), (4.0, "A")]

    def test_params_from_config(self, config):
        """The configuration holds the thesis' numbers: 0.005 rad/s, 7 samples; the success thresholds
        2 mm, 1 deg (issue #4)."""
        p = MetricParams.from_config(config)
        assert (p.still_velocity, p.moving_average_samples) == (0.005, 7)
        assert (p.max_align_mm, p.max_align_deg) == (2.0, 1.0)


class TestComputeMetrics:
    def test_synthetic_run(self):
        """Every metric of a run built with known values: duration 0.606 s (onset 0.200, still from 0.806 s), tracking
        and torque over [onset, RELEASE] only (2 mm, 1 mrad, 14/7 = 2 Nm), alignment 1 mm at the last ground truth
        before RELEASE, forces over the whole run (30 N), the run succeeded."""
        sig, T_asm, exp = synthetic_run()
        m = compute_metrics("syn", sig, T_asm, JointLimits.from_config())
        assert (m.success, m.final_state) == (True, "DONE")
        assert m.t_window_end == pytest.approx(exp["t_window_end"])
        assert m.duration_s == pytest.approx(exp["duration"], abs=1e-9)
        assert m.ee_rmse_m == pytest.approx(exp["ee_rmse"])
        assert m.joint_rmse_rad == pytest.approx(exp["joint_rmse"])
        assert m.tau_rms_nm == pytest.approx(exp["tau_rms"])
        assert m.tau_rms_measured_nm == pytest.approx(3.0)
        assert m.align_err_mm == pytest.approx(exp["align_mm"], abs=1e-9)
        assert m.align_err_deg == pytest.approx(0.0, abs=1e-6)
        assert m.max_contact_force_n == pytest.approx(exp["max_contact"])
        assert m.max_profile_contact_force_n == pytest.approx(12.0)
        assert m.max_ext_force_n == pytest.approx(5.0)
        assert m.limit_violations == 0
        assert m.extra == {"duration_settled": True, "tau_j_over_limit": 0}
        assert [s for _, s in m.phases] == ["IDLE", "APPROACH", "ASSEMBLY", "RELEASE", "RETREAT", "DONE"]

    def test_unsettled_success_lasts_to_the_window_end(self):
        """A successful run whose joints still move (here J1 at 0.01 rad/s from 1.2 s: an arm in compliant contact
        with a trembling hand) when RELEASE is entered at 1.5 s: its duration runs from the onset (0.2 s) to 1.5 s,
        flagged duration_settled false, with a note; a failed run that never settles keeps NaN."""
        sig, T_asm, _ = synthetic_run()
        sig.dq[1200:1500, 0] = 0.01
        m = compute_metrics("tremor", sig, T_asm, JointLimits.from_config())
        assert m.success and m.duration_s == pytest.approx(1.3, abs=1e-9)
        assert m.extra["duration_settled"] is False
        assert any("window's end" in n for n in m.notes)
        sig.state = [("ERROR" if s in ("RELEASE", "RETREAT", "DONE") else s) for s in sig.state]
        sig.status_t, sig.status_state = np.zeros(0), []
        sig.dq[1200:, 0] = 0.01
        failed = compute_metrics("failed", sig, T_asm, JointLimits.from_config())
        assert not failed.success and np.isnan(failed.duration_s)

    def test_measured_torque_impulse_counted_apart(self):
        """A 1 ms contact impulse drives the measured tau_J of J5 to 16 Nm (limit 12 Nm) with nothing commanded
        beyond a limit: no limit violation, one tau_j_over_limit episode."""
        sig, T_asm, _ = synthetic_run()
        sig.tau_measured[1200, 4] = 16.0
        m = compute_metrics("impulse", sig, T_asm, JointLimits.from_config())
        assert m.limit_violations == 0 and m.extra["tau_j_over_limit"] == 1
        assert m.limit_violations_by_kind["tau_measured"] == 1
        sig.tau_cmd[1200:1203, 4] = 12.5
        assert compute_metrics("commanded", sig, T_asm, JointLimits.from_config()).limit_violations == 1

    def test_without_status_or_ground_truth(self):
        """Without TaskInfo the phases come from Data's state; without ground truth the alignment error is NaN, with a note."""
        sig, T_asm, _ = synthetic_run()
        sig.status_t, sig.status_state = np.zeros(0), []
        sig.gt_t, sig.gt_T_robot, sig.gt_T_human = np.zeros(0), np.zeros((0, 4, 4)), np.zeros((0, 4, 4))
        sig.gt_profile_force_max, sig.gt_arm_force_max = np.zeros(0), np.zeros(0)
        m = compute_metrics("syn", sig, T_asm, JointLimits.from_config())
        assert m.success and m.t_window_end == pytest.approx(1.5)
        assert np.isnan(m.align_err_mm) and np.isnan(m.max_contact_force_n)
        assert any("no ground truth" in n for n in m.notes)

    def test_status_on_another_clock(self):
        """Status stamps outside the telemetry's time span (a wall clock against sim time) are not used for the
        phases: Data's state gives them, and a note says so."""
        sig, T_asm, _ = synthetic_run()
        sig.status_t = sig.status_t + 1.7e9
        m = compute_metrics("clock", sig, T_asm, JointLimits.from_config())
        assert m.t_window_end == pytest.approx(1.5) and m.success
        assert any("another clock" in n for n in m.notes)

    def test_slow_telemetry_noted(self):
        """Telemetry every 10 ms instead of every 1 ms is noted: the 7-sample average then spans 70 ms."""
        sig, T_asm, _ = synthetic_run()
        k = slice(None, None, 10)
        slow = RunSignals(**{**sig.__dict__, **{f: getattr(sig, f)[k] for f in (
            "t", "q", "q_d", "dq", "dq_d", "tau_cmd", "tau_measured", "ee_p", "ee_p_d", "wrench")},
            "state": sig.state[k]})
        m = compute_metrics("slow", slow, T_asm, JointLimits.from_config())
        assert any("every 10.0 ms" in n and "spans 70 ms" in n for n in m.notes)
        assert not any("every" in n for n in compute_metrics("fast", sig, T_asm, JointLimits.from_config()).notes)

    def test_signals_validated(self):
        """RunSignals refuses arrays of mismatched length and times that go backwards."""
        sig, _, _ = synthetic_run()
        with pytest.raises(MetricsError, match=r"q_d: 1999 samples for 2000 times"):
            RunSignals(**{**sig.__dict__, "q_d": sig.q_d[:-1]})
        t = sig.t.copy()
        t[10] = -1.0
        with pytest.raises(MetricsError, match="backwards"):
            RunSignals(**{**sig.__dict__, "t": t})

    def test_not_evaluated(self):
        """A run with nothing to evaluate is a failed row with NaN metrics and the reason."""
        m = ExperimentMetrics.not_evaluated("x", "no bag")
        assert not m.success and m.final_state == "NO_DATA" and np.isnan(m.duration_s) and m.notes == ["no bag"]


def test_misaligned_run_is_not_a_success():
    """A run that reaches DONE but ends 3 mm off the assembled pose is not a success (issue #4: 2 mm, 1 deg)."""
    import synthetic

    from hri_assembly_task.config import JointLimits, load_config
    from hri_assembly_task.metrics import MetricParams, compute_metrics

    sig, T_asm, _ = synthetic.synthetic_run()
    cfg = load_config()
    ok = compute_metrics("ok", sig, T_asm, JointLimits.from_config(cfg), MetricParams.from_config(cfg))
    tight = compute_metrics("tight", sig, T_asm, JointLimits.from_config(cfg),
                            MetricParams.from_config(cfg.updated({"evaluation.max_align_mm": 0.5 * ok.align_err_mm})))
    assert ok.success and not tight.success
    assert any("alignment" in n for n in tight.notes)
