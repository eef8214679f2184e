"""The task's states and their order (thesis 3.4 and 5.2).

APPROACH, PRE_GRASP, GRASP, LIFT, REORIENTATION (only when the robot holds the vertical profile),
ALIGNMENT and ASSEMBLY are the thesis' sequence. After ASSEMBLY the operator says the screws are in;
the gripper opens (RELEASE), the robot backs away (RETREAT) and the task is DONE. ERROR is entered,
as in the thesis, when IK or a trajectory cannot be initialised or a critical failure occurs, and is
left only by the operator's reset. SAFE_HOLD is the hold of the thesis' 3.4: the robot stands still,
remembering the state it left, and goes back to it on resume.
"""

from __future__ import annotations

from enum import Enum

from .task import TaskSpec


class State(str, Enum):
    """Controller states; the values are TaskInfo's STATE_* strings."""

    IDLE = "IDLE"
    APPROACH = "APPROACH"
    PRE_GRASP = "PRE_GRASP"
    GRASP = "GRASP"
    LIFT = "LIFT"
    REORIENTATION = "REORIENTATION"
    ALIGNMENT = "ALIGNMENT"
    ASSEMBLY = "ASSEMBLY"
    RELEASE = "RELEASE"
    RETREAT = "RETREAT"
    DONE = "DONE"
    SAFE_HOLD = "SAFE_HOLD"
    ERROR = "ERROR"


#: States in which the robot works with the person on purpose (reduced speed, contact allowed):
#: power and force limiting (ISO/TS 15066); RETREAT backs out of the assembly the person holds.
COLLABORATIVE_STATES = frozenset({State.ALIGNMENT, State.ASSEMBLY, State.RELEASE, State.RETREAT})
#: States in which the robot works on its own: speed and separation monitoring against the person's hand.
SSM_STATES = frozenset({State.APPROACH, State.PRE_GRASP, State.GRASP, State.LIFT, State.REORIENTATION})
#: States that move the arm along a planned segment (an offline Ruckig trajectory).
OFFLINE_MOTION_STATES = frozenset({State.APPROACH, State.PRE_GRASP, State.LIFT, State.REORIENTATION, State.RETREAT})
#: States the operator's Stop can interrupt.
ACTIVE_STATES = frozenset(
    {State.APPROACH, State.PRE_GRASP, State.GRASP, State.LIFT, State.REORIENTATION, State.ALIGNMENT,
     State.ASSEMBLY, State.RELEASE, State.RETREAT}
)


def sequence(spec: TaskSpec) -> list[State]:
    """The states a task runs through, in order (Algorithm 5: LIFT -> REORIENTATION only for HumH_RobV)."""
    seq = [State.APPROACH, State.PRE_GRASP, State.GRASP, State.LIFT]
    if spec.robot_holds_vertical:
        seq.append(State.REORIENTATION)
    seq += [State.ALIGNMENT, State.ASSEMBLY, State.RELEASE, State.RETREAT, State.DONE]
    return seq


def next_state(spec: TaskSpec, state: State) -> State:
    """The state that follows ``state`` in the task's sequence."""
    seq = sequence(spec)
    if state not in seq or state is State.DONE:
        raise ValueError(f"{state.value} has no successor in the sequence of {spec.assignment}")
    return seq[seq.index(state) + 1]


def progress(spec: TaskSpec | None, state: State) -> tuple[int, int]:
    """(step, steps): the 1-based position of ``state`` in the sequence and its length; 0 when outside it."""
    if spec is None:
        return 0, 0
    seq = sequence(spec)
    return (seq.index(state) + 1 if state in seq else 0), len(seq)
