"""The thesis' evaluation metrics (6.3, Table 6.1) and ours, from logged signals. Pure numpy.

Thesis 6.3 defines four metrics "over the full trajectory" of each experiment; we compute them
exactly so and add what the thesis could not measure on hardware (ground truth of the simulator):

- **duration** [s]: from the first non-zero motion to the time at which all joint velocities,
  after a 7-sample moving average, drop below 0.005 rad/s (:func:`motion_window`);
- **end-effector RMSE** [m]: desired vs measured end-effector position (:func:`ee_rmse`);
- **joint position RMSE** [rad]: q_d vs q, the RMSE of each joint, then the mean over the joints
  (:func:`joint_rmse`);
- **tau_RMS mean** [Nm]: the RMS over time of each joint's commanded torque, then the mean over the
  7 joints (:func:`tau_rms_mean`);
- success and final state (:func:`run_outcome`, the package's one success criterion, which the
  scripted operator uses too), the alignment error of the robot-held profile relative to the
  person's against the assembled relative pose (hri_assembly_task.alignment.alignment_error), the
  largest contact force between the profiles and on the arm, and the count of joint position /
  velocity / commanded-torque limit violations against Table 4.1 (:func:`limit_violations`; the
  measured tau_J beyond the torque limits, which a contact impulse gives without any command, is
  counted apart, ``tau_j_over_limit``).

A successful run whose joints are still moving when the window ends (the operator said "done"
while the arm, compliant in contact with a trembling person, still moved at >= 0.005 rad/s) has
no settling time; its duration is then taken to the window's end, and ``duration_settled`` says
which of the two a row's duration is.

The evaluated window (:func:`compute_metrics`) runs from the first logged sample to the moment the
run first enters one of ``window_end_states`` (RELEASE, RETREAT, DONE: the operator has said the
screws are in and the robot lets go), or to the last sample when it never gets there. The
thesis' recordings ended with the profiles in contact; our runs go on through release and retreat,
which would otherwise count as motion and tracking. The RMSEs and tau_RMS are taken over
[first motion, window end]: the trajectory the robot executes. Safety figures (forces, limit
violations) are taken over the whole recording.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from .alignment import alignment_error
from .config import Config, JointLimits, load_config


class MetricsError(ValueError):
    """Signals that cannot be evaluated (wrong shape, non-finite values, nothing logged)."""


# --------------------------------------------------------------------------- parameters


@dataclass(frozen=True)
class MetricParams:
    """Parameters of the metrics (config ``evaluation``).

    still_velocity [rad/s]: all joints below it = still (thesis 6.3: 0.005 rad/s);
    moving_average_samples: the trailing moving average applied to dq before the test (thesis: 7);
    onset_velocity [rad/s]: "first non-zero motion" = any joint's averaged |dq| reaches it;
    control_period [s]: the sample period the thesis logged at; slower telemetry is noted, since the
    moving average then spans more time;
    window_end_states: entering one of them ends the evaluated window;
    success_state, required_states, failure_states: what a successful run looks like;
    max_align_mm [mm], max_align_deg [deg]: ... and how well aligned it must end (issue #4);
    profile_symmetry_order: equivalent rotations of the robot-held profile about its own x axis.
    """

    still_velocity: float
    moving_average_samples: int
    onset_velocity: float
    control_period: float
    window_end_states: tuple[str, ...]
    success_state: str
    required_states: tuple[str, ...]
    failure_states: tuple[str, ...]
    profile_symmetry_order: int
    max_align_mm: float
    max_align_deg: float

    @classmethod
    def from_config(cls, cfg: Config | None = None) -> "MetricParams":
        """From the ``evaluation`` section of the configuration (the package's if None)."""
        ev = (load_config() if cfg is None else cfg).evaluation
        return cls(**dict(ev.duration), window_end_states=ev.window_end_states, success_state=ev.success_state,
                   required_states=ev.required_states, failure_states=ev.failure_states,
                   profile_symmetry_order=ev.profile_symmetry_order, max_align_mm=ev.max_align_mm,
                   max_align_deg=ev.max_align_deg)


# --------------------------------------------------------------------------- input checks


def _array(x: Any, name: str, cols: int | None = None) -> np.ndarray:
    """``x`` as a float array of shape (N,) or (N, cols) with finite values, or MetricsError."""
    arr = np.asarray(x, dtype=float)
    if cols is None:
        if arr.ndim != 1:
            raise MetricsError(f"{name}: expected shape (N,), got {arr.shape}")
    elif arr.ndim != 2 or arr.shape[1] != cols:
        raise MetricsError(f"{name}: expected shape (N, {cols}), got {arr.shape}")
    if arr.shape[0] == 0:
        raise MetricsError(f"{name}: no samples")
    bad = ~np.isfinite(arr)
    if bad.any():
        i = int(np.argwhere(bad)[0][0])
        raise MetricsError(f"{name}: non-finite value at sample {i}")
    return arr


def _same_length(**arrays: np.ndarray) -> None:
    lengths = {k: len(v) for k, v in arrays.items()}
    if len(set(lengths.values())) > 1:
        raise MetricsError(f"signals of different lengths: {lengths}")


# --------------------------------------------------------------------------- duration (thesis 6.3)


def moving_average(x: Any, samples: int) -> np.ndarray:
    """Trailing moving average over ``samples`` samples along axis 0 (same units as x).

    y[i] = mean(x[max(0, i - samples + 1) .. i]): causal, so a sample never depends on later
    ones; the first samples average over the samples there are.
    """
    arr = np.asarray(x, dtype=float)
    if samples < 1:
        raise MetricsError(f"moving_average: samples must be >= 1, got {samples}")
    c = np.cumsum(arr, axis=0)
    out = c.copy()
    out[samples:] = c[samples:] - c[:-samples]
    counts = np.minimum(np.arange(1, len(arr) + 1), samples).astype(float)
    return out / counts.reshape((-1,) + (1,) * (arr.ndim - 1))


@dataclass(frozen=True)
class MotionWindow:
    """When the robot first moved and when it came to rest [s]; indices into the signals.

    t_settled is NaN (settled False) when the velocities are still above the threshold at the end
    of the window; t_start is NaN when the robot never moved.
    """

    t_start: float
    t_settled: float
    i_start: int | None
    i_settled: int | None

    @property
    def moved(self) -> bool:
        return self.i_start is not None

    @property
    def settled(self) -> bool:
        return self.i_settled is not None

    @property
    def duration(self) -> float:
        """t_settled - t_start [s] (NaN if the robot never moved or never came to rest)."""
        return self.t_settled - self.t_start


def motion_window(
    t: Any,
    dq: Any,
    still_velocity: float = 0.005,
    samples: int = 7,
    onset_velocity: float = 0.005,
    i_end: int | None = None,
) -> MotionWindow:
    """Thesis 6.3's duration window: first motion to all joints still.

    v[i] = max_j |MA_samples(dq)[i, j]| [rad/s] (trailing moving average, :func:`moving_average`).
    First non-zero motion: the first sample with v >= onset_velocity (a measured velocity is never
    exactly zero, so "non-zero" needs a threshold above the noise). Still: v < still_velocity.
    "Drop below" is taken robustly: the settling time is the first sample of the last run of still
    samples that lasts to the end of the evaluated window (sample ``i_end``, the last sample by
    default); the robot stops between states (end of APPROACH, during GRASP), and those earlier
    stops do not end the task.
    """
    tt = _array(t, "t")
    v_all = _array(dq, "dq", 7)
    _same_length(t=tt, dq=v_all)
    last = len(tt) - 1 if i_end is None else int(i_end)
    if not 0 <= last < len(tt):
        raise MetricsError(f"motion_window: i_end {i_end} outside the {len(tt)} samples")
    v = np.max(np.abs(moving_average(v_all, samples)), axis=1)[: last + 1]
    moving = np.flatnonzero(v >= onset_velocity)
    if moving.size == 0:
        return MotionWindow(float("nan"), float("nan"), None, None)
    i0 = int(moving[0])
    not_still = np.flatnonzero(v[i0:] >= still_velocity) + i0
    k = int(not_still[-1])
    if k >= last:
        return MotionWindow(float(tt[i0]), float("nan"), i0, None)
    return MotionWindow(float(tt[i0]), float(tt[k + 1]), i0, k + 1)


# --------------------------------------------------------------------------- tracking and effort


def ee_rmse(p_d: Any, p: Any) -> float:
    """End-effector position RMSE [m]: sqrt(mean_t |p_d(t) - p(t)|^2), |.| the Euclidean norm.

    The error is the 3-D distance between the desired (FK of q_d) and the measured end-effector
    position at each sample; the thesis does not split it by axis.
    """
    a, b = _array(p_d, "ee_p_d", 3), _array(p, "ee_p", 3)
    _same_length(ee_p_d=a, ee_p=b)
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


def joint_rmse_per_joint(q_d: Any, q: Any) -> np.ndarray:
    """RMSE of each joint [rad]: sqrt(mean_t (q_d,j - q_j)^2), shape (7,)."""
    a, b = _array(q_d, "q_d", 7), _array(q, "q", 7)
    _same_length(q_d=a, q=b)
    return np.sqrt(np.mean((a - b) ** 2, axis=0))


def joint_rmse(q_d: Any, q: Any) -> float:
    """Joint position RMSE [rad], Table 6.1: the mean over the 7 joints of each joint's RMSE."""
    return float(np.mean(joint_rmse_per_joint(q_d, q)))


def tau_rms_per_joint(tau: Any) -> np.ndarray:
    """RMS over time of each joint's torque [Nm]: sqrt(mean_t tau_j^2), shape (7,)."""
    a = _array(tau, "tau", 7)
    return np.sqrt(np.mean(a**2, axis=0))


def tau_rms_mean(tau: Any) -> float:
    """"tau_RMS mean" of Table 6.1 [Nm]: the mean over the 7 joints of each joint's RMS torque.

    Our reading of the thesis: it quotes J2 alone at 35-46 Nm and the mean over joints at
    10.5-12.3 Nm, so tau_RMS is per joint and the table gives its mean over the joints (not the RMS
    of the torque vector's norm, which would exceed J2's value). Those magnitudes are those of a
    torque that carries gravity (a gravity-free impedance torque with the thesis' 0.0066 rad
    tracking error is a few Nm); :func:`compute_metrics` gives it for the commanded (gravity-free)
    torque, as the thesis names it, and for the measured tau_J (gravity included).
    """
    return float(np.mean(tau_rms_per_joint(tau)))


# --------------------------------------------------------------------------- limits (Table 4.1)


def count_episodes(mask: Any) -> int:
    """Number of maximal runs of True along axis 0, summed over the columns of a (N, k) mask.

    A limit exceeded for 30 consecutive samples on one joint is one episode.
    """
    m = np.asarray(mask, dtype=bool)
    if m.ndim == 1:
        m = m[:, None]
    if m.shape[0] == 0:
        return 0
    rising = m[0].astype(int).sum() + np.count_nonzero(m[1:] & ~m[:-1])
    return int(rising)


@dataclass(frozen=True)
class LimitViolations:
    """Limit violations per kind: ``q`` (outside [q_min, q_max]), ``dq`` (|dq| > dq_max),
    ``tau_cmd`` (|commanded torque| > tau_max), ``tau_measured`` (|measured joint torque tau_J,
    gravity included| > tau_max). ``episodes[kind]``: maximal runs of consecutive violating samples,
    counted per joint and summed over the joints; ``samples[kind]``: violating (sample, joint) pairs.
    """

    episodes: dict[str, int]
    samples: dict[str, int]

    #: the kinds the ``limit_violations`` column counts: what the robot does and is commanded
    #: (Table 4.1). ``tau_measured`` is a sensor reading that a contact impulse drives beyond the
    #: limits without any command (franka answers external torque with its collision reflexes,
    #: which franka_sim emulates); it is reported apart (``tau_j_over_limit``).
    COMMANDED: tuple[str, ...] = ("q", "dq", "tau_cmd")

    @property
    def total_episodes(self) -> int:
        """The ``limit_violations`` column: episodes of :attr:`COMMANDED` kinds, summed over the joints."""
        return int(sum(self.episodes.get(k, 0) for k in self.COMMANDED))

    @property
    def total_samples(self) -> int:
        return int(sum(self.samples.get(k, 0) for k in self.COMMANDED))


def limit_violations(
    q: Any, dq: Any, tau_cmd: Any, tau_measured: Any, limits: JointLimits, tolerance: float = 0.0
) -> LimitViolations:
    """Count the samples beyond Table 4.1's position, velocity and torque limits (``limits``).

    A value counts when it is beyond the limit by more than ``tolerance`` (in the signal's unit;
    0 = strictly beyond). Counting is by episodes (see :class:`LimitViolations`): a single excursion
    logged at 1 kHz would otherwise count once per millisecond.
    """
    Q, V = _array(q, "q", 7), _array(dq, "dq", 7)
    Tc, Tm = _array(tau_cmd, "tau_cmd", 7), _array(tau_measured, "tau_measured", 7)
    _same_length(q=Q, dq=V, tau_cmd=Tc, tau_measured=Tm)
    masks = {
        "q": (Q < limits.q_min - tolerance) | (Q > limits.q_max + tolerance),
        "dq": np.abs(V) > limits.dq_max + tolerance,
        "tau_cmd": np.abs(Tc) > limits.tau_max + tolerance,
        "tau_measured": np.abs(Tm) > limits.tau_max + tolerance,
    }
    return LimitViolations(
        episodes={k: count_episodes(m) for k, m in masks.items()},
        samples={k: int(np.count_nonzero(m)) for k, m in masks.items()},
    )


# --------------------------------------------------------------------------- states


def state_changes(t: Any, states: Sequence[str]) -> list[tuple[float, str]]:
    """(time [s], state) at every change of state, the first sample included; empty states skipped."""
    tt = np.asarray(t, dtype=float)
    if len(tt) != len(states):
        raise MetricsError(f"state_changes: {len(tt)} times for {len(states)} states")
    out: list[tuple[float, str]] = []
    for ti, s in zip(tt, states):
        if s and (not out or out[-1][1] != s):
            out.append((float(ti), str(s)))
    return out


@dataclass(frozen=True)
class Outcome:
    """Whether a run succeeded: success, the final state ("" when nothing was logged) and, for a
    run that did not, why (for the operator and the notes)."""

    success: bool
    final_state: str
    reason: str = ""


def run_outcome(visited: Sequence[str], align_mm: float, align_deg: float, params: MetricParams) -> Outcome:
    """The one success criterion of a run (the evaluation's metrics and the scripted operator).

    ``visited``: the states in the order they were entered; ``align_mm`` [mm], ``align_deg`` [deg]:
    the final alignment error (NaN when it was not measured: no ground truth). A run succeeds when
    it ends in ``success_state`` having visited every one of ``required_states`` and none of
    ``failure_states``, and, where measured, ends aligned within ``max_align_mm`` and
    ``max_align_deg`` (issue #4; all in config ``evaluation``).
    """
    final = visited[-1] if visited else ""
    if final != params.success_state:
        return Outcome(False, final, f"ended in {final or 'no state'}, not {params.success_state}")
    failed = [s for s in params.failure_states if s in visited]
    if failed:
        return Outcome(False, final, f"passed through {', '.join(failed)}")
    missed = [s for s in params.required_states if s not in visited]
    if missed:
        return Outcome(False, final, f"never in {', '.join(missed)}")
    if np.isfinite(align_mm) and not (align_mm <= params.max_align_mm and align_deg <= params.max_align_deg):
        return Outcome(False, final, f"alignment {align_mm:.2f} mm / {align_deg:.2f} deg beyond "
                                     f"{params.max_align_mm:g} mm / {params.max_align_deg:g} deg")
    return Outcome(True, final)


def duration_window(t: Any, dq: Any, params: MetricParams, i_end: int | None = None) -> MotionWindow:
    """The thesis' duration (6.3) of a run's joint velocities up to sample ``i_end``, with the
    configured thresholds (:func:`motion_window`); its ``duration`` [s] is the metric."""
    return motion_window(t, dq, params.still_velocity, params.moving_average_samples, params.onset_velocity, i_end)


# --------------------------------------------------------------------------- one run


@dataclass
class RunSignals:
    """The signals of one experiment (thesis 6.1) as arrays; times [s] on one clock (sim time).

    From the controller's telemetry (Data), one row per control sample: t, state, q, q_d, dq, dq_d
    [rad, rad/s], tau_cmd, tau_measured [Nm], ee_p, ee_p_d [m] (panda_ee in panda_link0), wrench
    (Data's wrench_ext [N, Nm]). From the status (TaskInfo): status_t, status_state. From the
    simulator's ground truth (SimGroundTruth): gt_t, gt_T_robot, gt_T_human (K, 4, 4) in
    panda_link0, gt_profile_force_max, gt_arm_force_max [N]. From F_ext (WrenchStamped): fext_t,
    fext (L, 6) [N, Nm]. Optional parts may be empty; ``missing`` lists the topics that were absent.
    """

    t: np.ndarray
    state: list[str]
    q: np.ndarray
    q_d: np.ndarray
    dq: np.ndarray
    dq_d: np.ndarray
    tau_cmd: np.ndarray
    tau_measured: np.ndarray
    ee_p: np.ndarray
    ee_p_d: np.ndarray
    wrench: np.ndarray
    status_t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    status_state: list[str] = field(default_factory=list)
    gt_t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    gt_T_robot: np.ndarray = field(default_factory=lambda: np.zeros((0, 4, 4)))
    gt_T_human: np.ndarray = field(default_factory=lambda: np.zeros((0, 4, 4)))
    gt_profile_force_max: np.ndarray = field(default_factory=lambda: np.zeros(0))
    gt_arm_force_max: np.ndarray = field(default_factory=lambda: np.zeros(0))
    fext_t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    fext: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))
    missing: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        self.t = _array(self.t, "t")
        if np.any(np.diff(self.t) < 0):
            raise MetricsError("t: sample times go backwards")
        n = len(self.t)
        for name, cols in (("q", 7), ("q_d", 7), ("dq", 7), ("dq_d", 7), ("tau_cmd", 7),
                           ("tau_measured", 7), ("ee_p", 3), ("ee_p_d", 3), ("wrench", 6)):
            arr = _array(getattr(self, name), name, cols)
            if len(arr) != n:
                raise MetricsError(f"{name}: {len(arr)} samples for {n} times")
            setattr(self, name, arr)
        if len(self.state) != n:
            raise MetricsError(f"state: {len(self.state)} samples for {n} times")
        if len(self.status_t) != len(self.status_state):
            raise MetricsError("status_t and status_state differ in length")
        k = len(self.gt_t)
        if not (len(self.gt_T_robot) == len(self.gt_T_human) == len(self.gt_profile_force_max)
                == len(self.gt_arm_force_max) == k):
            raise MetricsError("ground-truth arrays differ in length")
        if len(self.fext_t) != len(self.fext):
            raise MetricsError("fext_t and fext differ in length")

    def status_usable(self) -> bool:
        """The status topic was logged and its stamps overlap the telemetry's (the same clock)."""
        return bool(len(self.status_state)) and self.status_t[0] <= self.t[-1] and self.status_t[-1] >= self.t[0]

    def transitions(self) -> list[tuple[float, str]]:
        """State changes: from the status topic (TaskInfo) when usable, else from Data's state."""
        if self.status_usable():
            return state_changes(self.status_t, self.status_state)
        return state_changes(self.t, self.state)


@dataclass
class ExperimentMetrics:
    """The metrics of one experiment: the metrics.csv columns first, then the details.

    CSV columns: name, success, final_state, duration_s [s], ee_rmse_m [m], joint_rmse_rad [rad],
    tau_rms_nm [Nm] (commanded torque), align_err_mm [mm], align_err_deg [deg],
    max_contact_force_n [N] (the larger of the profile-profile and the arm contact maxima),
    limit_violations (episodes of the commanded kinds, :class:`LimitViolations`); ``extra`` starts with
    duration_settled (the duration ends at rest, else at the window's end) and tau_j_over_limit
    (episodes of the measured tau_J beyond the torque limits). NaN where a signal was missing;
    ``notes`` says why. ``extra`` holds further columns (e.g. the safety issue's fault_reaction,
    fault_recovered) that :func:`hri_assembly_task.evaluation.report.write_metrics_csv` appends.
    """

    name: str
    success: bool
    final_state: str
    duration_s: float
    ee_rmse_m: float
    joint_rmse_rad: float
    tau_rms_nm: float
    align_err_mm: float
    align_err_deg: float
    max_contact_force_n: float
    limit_violations: int | None
    tau_rms_measured_nm: float = float("nan")
    joint_rmse_per_joint_rad: np.ndarray = field(default_factory=lambda: np.full(7, np.nan))
    tau_rms_per_joint_nm: np.ndarray = field(default_factory=lambda: np.full(7, np.nan))
    tau_rms_measured_per_joint_nm: np.ndarray = field(default_factory=lambda: np.full(7, np.nan))
    max_profile_contact_force_n: float = float("nan")
    max_arm_contact_force_n: float = float("nan")
    max_ext_force_n: float = float("nan")
    limit_violations_by_kind: dict[str, int] = field(default_factory=dict)
    limit_violation_samples: int | None = None
    t_motion_start: float = float("nan")
    t_settled: float = float("nan")
    t_window_end: float = float("nan")
    phases: list[tuple[float, str]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    extra: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def not_evaluated(cls, name: str, reason: str, final_state: str = "NO_DATA") -> "ExperimentMetrics":
        """A run that produced nothing to evaluate: failed, NaN metrics, the reason in notes."""
        nan = float("nan")
        return cls(name, False, final_state, nan, nan, nan, nan, nan, nan, nan, None, notes=[reason],
                   extra={"duration_settled": None, "tau_j_over_limit": None})


def _window_end(sig: RunSignals, transitions: list[tuple[float, str]], params: MetricParams) -> tuple[float, int, bool]:
    """End of the evaluated window: (time [s], index of the last Data sample in it, ended by a state).

    When a state of ``window_end_states`` is entered at t_e the window is [first sample, t_e):
    samples at t_e already belong to that state. Otherwise it is the whole recording.
    """
    for ti, s in transitions:
        if s in params.window_end_states:
            return ti, max(int(np.searchsorted(sig.t, ti, side="left")) - 1, 0), True
    return float(sig.t[-1]), len(sig.t) - 1, False


def _nanmax(x: np.ndarray) -> float:
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    return float(np.max(x)) if x.size else float("nan")


def _telemetry_notes(sig: RunSignals, p: MetricParams) -> list[str]:
    """Notes on what the recording lacks: missing topics, slow telemetry, another clock."""
    notes = [f"topic {m} missing from the bag" for m in sig.missing]
    if len(sig.t) > 1:
        dt = float(np.median(np.diff(sig.t)))
        if dt > 1.5 * p.control_period:
            notes.append(f"telemetry every {1000 * dt:.1f} ms, not every {1000 * p.control_period:.1f} ms: the "
                         f"{p.moving_average_samples}-sample moving average spans {1000 * dt * p.moving_average_samples:.0f} ms")
    if len(sig.status_state) and not sig.status_usable():
        notes.append("the status' stamps do not overlap the telemetry's (another clock?): phases from Data's state")
    return notes


def _final_alignment(sig: RunSignals, T_assembled: Any | None, t_end: float, ended: bool, p: MetricParams,
                     notes: list[str]) -> tuple[float, float]:
    """The alignment error ([mm], [deg]) at the last ground-truth sample of the evaluated window;
    NaN, with a note, when it cannot be computed."""
    in_window = np.flatnonzero(sig.gt_t < t_end if ended else np.ones(len(sig.gt_t), dtype=bool))
    if T_assembled is None:
        notes.append("no assembled relative pose given: alignment error not computed")
    elif in_window.size == 0:
        notes.append("no ground truth in the evaluated window: alignment error not computed")
    else:
        k = int(in_window[-1])
        return alignment_error(sig.gt_T_robot[k], sig.gt_T_human[k], T_assembled, p.profile_symmetry_order)
    return float("nan"), float("nan")


def compute_metrics(
    name: str,
    sig: RunSignals,
    T_assembled: Any | None,
    limits: JointLimits,
    params: MetricParams | None = None,
) -> ExperimentMetrics:
    """All metrics of one run (see the module docstring for the windows).

    T_assembled: the robot-held profile's pose in the person's profile frame when assembled (4x4 or
    pin.SE3), or None to skip the alignment error. The alignment error is taken at the last
    ground-truth sample of the evaluated window: with the profiles in contact, before the robot
    lets go, or where a failed run ended. ``params``: the package configuration's by default.
    """
    p = params or MetricParams.from_config()
    notes = _telemetry_notes(sig, p)
    trans = sig.transitions()
    t_end, i_end, ended = _window_end(sig, trans, p)
    mw = duration_window(sig.t, sig.dq, p, i_end)
    if not mw.moved:
        notes.append("the robot never moved")
    elif not mw.settled:
        notes.append("the joint velocities had not settled by the end of the evaluated window")
    i0 = mw.i_start if mw.i_start is not None and mw.i_start <= i_end else 0
    w = slice(i0, i_end + 1)
    align_mm, align_deg = _final_alignment(sig, T_assembled, t_end, ended, p, notes)
    outcome = run_outcome([s for _, s in trans], align_mm, align_deg, p)
    if outcome.reason.startswith("alignment"):
        notes.append(outcome.reason)

    max_prof = _nanmax(sig.gt_profile_force_max)
    max_arm = _nanmax(sig.gt_arm_force_max)
    lv = limit_violations(sig.q, sig.dq, sig.tau_cmd, sig.tau_measured, limits)
    fext_f = sig.fext[:, :3] if len(sig.fext) else sig.wrench[:, :3]
    duration = mw.duration
    if outcome.success and mw.moved and not mw.settled:
        duration = t_end - mw.t_start
        notes.append(f"duration taken to the window's end ({duration:.3f} s): the joints never came to rest before it")
    return ExperimentMetrics(
        name=name,
        success=outcome.success,
        final_state=outcome.final_state,
        duration_s=duration,
        ee_rmse_m=ee_rmse(sig.ee_p_d[w], sig.ee_p[w]),
        joint_rmse_rad=joint_rmse(sig.q_d[w], sig.q[w]),
        tau_rms_nm=tau_rms_mean(sig.tau_cmd[w]),
        align_err_mm=align_mm,
        align_err_deg=align_deg,
        max_contact_force_n=_nanmax(np.array([max_prof, max_arm])),
        limit_violations=lv.total_episodes,
        tau_rms_measured_nm=tau_rms_mean(sig.tau_measured[w]),
        joint_rmse_per_joint_rad=joint_rmse_per_joint(sig.q_d[w], sig.q[w]),
        tau_rms_per_joint_nm=tau_rms_per_joint(sig.tau_cmd[w]),
        tau_rms_measured_per_joint_nm=tau_rms_per_joint(sig.tau_measured[w]),
        max_profile_contact_force_n=max_prof,
        max_arm_contact_force_n=max_arm,
        max_ext_force_n=_nanmax(np.linalg.norm(fext_f, axis=1)),
        limit_violations_by_kind=dict(lv.episodes),
        limit_violation_samples=lv.total_samples,
        t_motion_start=mw.t_start,
        t_settled=mw.t_settled,
        t_window_end=t_end,
        phases=trans,
        notes=notes,
        extra={"duration_settled": mw.settled, "tau_j_over_limit": lv.episodes["tau_measured"]},
    )
