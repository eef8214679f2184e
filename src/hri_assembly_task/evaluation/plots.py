"""The five panels of the thesis' Figure 6.2 for one experiment (matplotlib, Agg backend).

(a) end-effector position, desired vs measured, x y z [m]; (b) joint positions q vs q_d [rad];
(c) joint velocities dq vs dq_d [rad/s]; (d) commanded vs measured joint torques [Nm] (the commanded
one gravity-free, as the robot takes it; the measured one tau_J, gravity included); (e) the
estimated external wrench at the end-effector, forces [N] and torques [Nm]. Desired / commanded
dashed, measured solid; the phase boundaries (state changes) as dashed vertical lines labelled by
the state entered. Time from the first telemetry sample [s].
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402

from ..metrics import RunSignals  # noqa: E402

MAX_POINTS = 4000  # samples per line drawn; a 30 s run at 1 kHz is decimated ~8x for the picture only
JOINT_COLORS = plt.get_cmap("tab10").colors[:7]
AXIS_COLORS = ("tab:red", "tab:green", "tab:blue")


def _stride(n: int) -> int:
    return max(1, int(np.ceil(n / MAX_POINTS)))


def _pairs(ax: plt.Axes, t: np.ndarray, meas: np.ndarray, des: np.ndarray, labels: list[str], colors) -> None:
    for j, lab in enumerate(labels):
        ax.plot(t, meas[:, j], color=colors[j], lw=0.9, label=lab)
        ax.plot(t, des[:, j], color=colors[j], lw=0.9, ls="--")


def plot_run(
    sig: RunSignals, path: str | os.PathLike[str], title: str = "", duration_window: tuple[float, float] | None = None
) -> Path:
    """Write the Figure 6.2 panels of ``sig`` to ``path`` (PNG) and return the path.

    ``duration_window``: (first motion, settled) [s, on the signals' clock], shaded on panel (c):
    the thesis' duration metric.
    """
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    t0 = float(sig.t[0])
    k = _stride(len(sig.t))
    t = sig.t[::k] - t0
    joints = [f"J{j + 1}" for j in range(7)]

    fig, axes = plt.subplots(5, 1, figsize=(12, 16), sharex=True, constrained_layout=True)
    a, b, c, d, e = axes
    _pairs(a, t, sig.ee_p[::k], sig.ee_p_d[::k], ["x", "y", "z"], AXIS_COLORS)
    a.set_ylabel("position [m]")
    a.set_title("(a) end-effector position: measured (solid) vs desired (dashed)", loc="left", fontsize=10)
    _pairs(b, t, sig.q[::k], sig.q_d[::k], joints, JOINT_COLORS)
    b.set_ylabel("q [rad]")
    b.set_title("(b) joint positions q (solid) vs q_d (dashed)", loc="left", fontsize=10)
    _pairs(c, t, sig.dq[::k], sig.dq_d[::k], joints, JOINT_COLORS)
    c.set_ylabel("dq [rad/s]")
    c.set_title("(c) joint velocities dq (solid) vs dq_d (dashed)", loc="left", fontsize=10)
    _pairs(d, t, sig.tau_measured[::k], sig.tau_cmd[::k], joints, JOINT_COLORS)
    d.set_ylabel("torque [Nm]")
    d.set_title("(d) joint torques: measured tau_J (solid) vs commanded, gravity-free (dashed)", loc="left", fontsize=10)

    if len(sig.fext):
        kf = _stride(len(sig.fext_t))
        tw, wr, src = sig.fext_t[::kf] - t0, sig.fext[::kf], "F_ext"
    else:
        tw, wr, src = t, sig.wrench[::k], "Data.wrench_ext"
    for j, lab in enumerate(("Fx", "Fy", "Fz")):
        e.plot(tw, wr[:, j], color=AXIS_COLORS[j], lw=0.9, label=lab)
    e.set_ylabel("force [N]")
    e2 = e.twinx()
    for j, lab in enumerate(("Tx", "Ty", "Tz")):
        e2.plot(tw, wr[:, 3 + j], color=AXIS_COLORS[j], lw=0.9, ls=":", label=lab)
    e2.set_ylabel("torque [Nm]")
    e.set_title(f"(e) external wrench at the end-effector ({src}): forces (solid), torques (dotted)", loc="left", fontsize=10)
    e.set_xlabel("time [s]")

    for ax in axes:
        ax.grid(True, lw=0.3)
    # Legends outside the axes, so they never hide a trace or a phase label.
    for ax in (a, b, c, d):
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    h1, l1 = e.get_legend_handles_labels()
    h2, l2 = e2.get_legend_handles_labels()
    e.legend(h1 + h2, l1 + l2, loc="upper left", bbox_to_anchor=(1.08, 1.0), fontsize=8)

    for ts, state in sig.transitions():
        x = ts - t0
        for ax in axes:
            ax.axvline(x, color="0.35", ls="--", lw=0.8)
        a.annotate(state, xy=(x, 1.0), xycoords=("data", "axes fraction"), xytext=(2, -2),
                   textcoords="offset points", rotation=90, va="top", ha="left", fontsize=7, color="0.2")
    if duration_window is not None and all(np.isfinite(duration_window)):
        c.axvspan(duration_window[0] - t0, duration_window[1] - t0, color="tab:green", alpha=0.08,
                  label="duration (thesis 6.3)")
        c.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    if title:
        fig.suptitle(title)
    fig.savefig(out, dpi=90)
    plt.close(fig)
    return out
