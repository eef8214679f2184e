"""The controller's method as one strategy object: ``ours`` or the thesis' own (issue #15 item 2).

``thesis`` makes the thesis' planning choices (5.2, Listings A.1-A.6, B.2) in the same controller,
the same simulator and under the same safety layer:

- every motion a joint-space Ruckig segment to an inverse kinematics goal, stretched to the fixed
  duration the thesis' Controller gives it (config ``method.thesis.segment_durations``), where ours
  moves on straight end-effector lines (PRE-GRASP, LIFT, REORIENTATION) at time-optimal speeds;
- no collision-free planned ways (controller.planned_ways) when the straight way fails its check:
  the check still refuses it (a hold, then the run's own fate), nothing finds another way;
- REORIENTATION to the strictly vertical pose of Algorithm 6 (subtasks.vertical_pose, ours too),
  as a joint segment;
- ALIGNMENT straight to Eq. 5.3's assembled pose, retargeted at 1 Hz from the current desired state
  (q_d, dq_d, ddq_d) with a new fixed-duration segment each time, from the latest motion-capture
  frame as it came (controller.thesis_alignment); none of ours: no stand-off and guarded insertion,
  no wait for a still profile, no filter, no re-measured grasp, no operator adjustment;
- plain damped least squares IK (B.3, Listing B.2): the solver without the null-space posture
  terms, the analytic seeds, the random restarts and the error-dependent damping
  (:func:`configured`);
- no speed and separation monitoring (the thesis had none).

What stays: Table 4.1's limits (the trajectory's and the feasibility check's joint margin), the
torque limits and the robot's reflexes (robot side), the feasibility check of every goal and path
(in ALIGNMENT and ASSEMBLY without the held profile against the person's, the contact it aims at),
power and force limiting, motion-capture supervision, the tool speed cap near the person.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping

from .config import Config, as_config
from .fsm import State

#: The thesis method's IK: Listing B.2's loop alone (kinematics.KinematicsSolver without our additions).
THESIS_IK: dict[str, Any] = {
    "kinematics.ik.null_space_gain": 0.0,
    "kinematics.ik.manipulability_gain": 0.0,
    "kinematics.ik.posture_iterations": 0,
    "kinematics.ik.restarts": 0,
    "kinematics.ik.error_damping": 0.0,
    "kinematics.analytic_ik.enabled": False,
}


def configured(config: Config | Mapping[str, Any]) -> Config:
    """``config`` with its method's overlay applied: for ``thesis`` the plain DLS IK
    (:data:`THESIS_IK`); for ``ours`` unchanged. Applying it twice gives the same configuration."""
    cfg = as_config(config)
    return cfg.updated(THESIS_IK) if cfg.method.name == "thesis" else cfg


@dataclass(frozen=True)
class Method:
    """What the controller's parts ask of the method (module docstring).

    Attributes:
        name: ``ours`` or ``thesis``.
        ssm: speed and separation monitoring on (and the hand in the planning scene).
        planned_ways: a collision-free planned way when the straight way fails its check.
        straight_segments: PRE-GRASP, LIFT, REORIENTATION, RETREAT on straight end-effector lines.
        durations: the fixed duration of each state's segment [s]; a state not in it is time-optimal.
        retarget_period: ALIGNMENT's retarget period [s] (thesis: 1 s; ours: every frame, 0).
        settled_velocity: thesis ALIGNMENT ends once every desired joint velocity is below this [rad/s].
    """

    name: str
    ssm: bool = True
    planned_ways: bool = True
    straight_segments: bool = True
    durations: Mapping[State, float] = field(default_factory=dict)
    retarget_period: float = 0.0
    settled_velocity: float = 0.0

    @property
    def thesis(self) -> bool:
        return self.name == "thesis"

    def duration(self, state: State) -> float | None:
        """The fixed duration of ``state``'s segment [s], or None (time-optimal)."""
        return self.durations.get(state)

    @classmethod
    def from_config(cls, config: Config | Mapping[str, Any]) -> "Method":
        m = as_config(config).method   # its name is ours or thesis (the schema refuses others)
        if m.name == "ours":
            return cls("ours")
        d = m.thesis.segment_durations
        durations = {State.APPROACH: d.approach, State.PRE_GRASP: d.pre_grasp, State.LIFT: d.lift,
                     State.REORIENTATION: d.reorientation, State.ALIGNMENT: d.alignment, State.RETREAT: d.retreat}
        return cls("thesis", ssm=False, planned_ways=False, straight_segments=False, durations=durations,
                   retarget_period=float(m.thesis.retarget_period), settled_velocity=float(m.thesis.settled_velocity))
