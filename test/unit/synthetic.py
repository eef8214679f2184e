"""A synthetic but realistic run with known metrics, for the evaluation's tests (pure numpy)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from hri_assembly_task.metrics import RunSignals

DT = 0.001  # [s] the 1 kHz control rate


def synthetic_run() -> tuple[RunSignals, np.ndarray, dict]:
    """2 s at 1 kHz: IDLE, APPROACH (moving 0.2-0.8 s), ASSEMBLY from 1.0 s, RELEASE at 1.5 s (the window ends),
    RETREAT moving fast and far from the reference, DONE at 1.9 s. Ground truth at 100 Hz: 1 mm off the assembly
    until 1.5 s, 100 mm after; the profiles' contact peaks at 12 N, the arm is bumped with 30 N during the retreat."""
    n = 2000
    t = np.arange(n) * DT
    state = np.array(["IDLE"] * n, dtype=object)
    for t0, s in ((0.1, "APPROACH"), (1.0, "ASSEMBLY"), (1.5, "RELEASE"), (1.6, "RETREAT"), (1.9, "DONE")):
        state[t >= t0 - 1e-12] = s
    dq = np.zeros((n, 7))
    dq[200:800, 0] = 0.1
    dq[1600:1900, 1] = 0.3
    q = np.zeros((n, 7))
    q[:, 3] = -1.5
    q[:, 5] = 1.5
    q_d = q.copy()
    q_d[:, 6] += 0.007  # 7 mrad on J7 only: joint RMSE 1 mrad
    q_d[1500:, 0] += 0.5  # far off after the window: must not count
    ee_p = np.tile([0.4, 0.0, 0.3], (n, 1))
    ee_p_d = ee_p + [0.002, 0.0, 0.0]
    ee_p_d[1500:] += [0.05, 0, 0]
    tau = np.zeros((n, 7))
    tau[:, 1] = 14.0
    tau[1500:, 1] = 80.0
    tau_meas = tau.copy()
    tau_meas[:, 3] = -7.0

    T_h = pin.SE3(pin.utils.rotate("y", np.pi / 2) @ pin.utils.rotate("z", np.pi), np.array([0.6, 0.05, 0.3]))
    T_asm = np.array([[0.0, 0, -1, 0.165], [0, -1, 0, 0], [-1, 0, 0, 0.175], [0, 0, 0, 1]])
    gt_t = np.arange(0, 2.0, 0.01)
    near = (T_h.homogeneous @ T_asm) @ pin.SE3(np.eye(3), np.array([0.0, 0.001, 0.0])).homogeneous
    far = (T_h.homogeneous @ T_asm) @ pin.SE3(np.eye(3), np.array([0.0, 0.1, 0.0])).homogeneous
    gt_r = np.array([near if ti < 1.5 - 1e-9 else far for ti in gt_t])
    gt_h = np.array([T_h.homogeneous] * len(gt_t))
    pf = np.zeros(len(gt_t))
    pf[120] = 12.0
    af = np.zeros(len(gt_t))
    af[170] = 30.0
    sig = RunSignals(
        t=t, state=list(state), q=q, q_d=q_d, dq=dq, dq_d=dq.copy(), tau_cmd=tau, tau_measured=tau_meas,
        ee_p=ee_p, ee_p_d=ee_p_d, wrench=np.zeros((n, 6)),
        status_t=np.array([0.0, 0.1, 1.0, 1.5, 1.6, 1.9]),
        status_state=["IDLE", "APPROACH", "ASSEMBLY", "RELEASE", "RETREAT", "DONE"],
        gt_t=gt_t, gt_T_robot=gt_r, gt_T_human=gt_h, gt_profile_force_max=pf, gt_arm_force_max=af,
        fext_t=t.copy(), fext=np.tile([3.0, 4.0, 0.0, 0.1, 0.0, 0.0], (n, 1)),
    )
    expected = dict(duration=0.806 - 0.2, ee_rmse=0.002, joint_rmse=0.001, tau_rms=2.0, align_mm=1.0,
                    max_contact=30.0, t_window_end=1.5)
    return sig, T_asm, expected
