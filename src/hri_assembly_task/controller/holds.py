"""HoldSupervisor: the causes of a SAFE_HOLD (thesis 3.4), their reasons, and when a feasibility
hold is checked again.

A hold has one or more causes (controller.alerts' HOLD_*), each with its reason; it remembers the
state it interrupted and resumes into it (ASSEMBLY into ALIGNMENT, which takes up contact again)
once every cause has cleared. A feasibility hold's goal is planned again at most every
recheck_period, once a tracked profile has moved since the last check (or at the operator's
Resume). After a contact, the robot backs off once, along the approach's reverse. The Controller
makes the transitions; this part keeps the book.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np
import pinocchio as pin

from ..config import Config
from ..fsm import State
from ..motion_planning.person_request import PersonRequest
from .alerts import hold_text

#: The state a hold resumes into: contact is taken up again through ALIGNMENT's guarded move.
RESUME_STATE = {State.ASSEMBLY: State.ALIGNMENT}


@dataclass(frozen=True)
class SupervisionParams:
    """The ``safety.supervision`` section (units in the YAML)."""

    recheck_period: float
    recheck_position: float
    recheck_angle: float
    path_samples: int
    ssm_period: float
    ssm_replan_after: float
    ssm_crawl_scale: float
    contact_force_max_age: float
    held_profile_debounce_frames: int
    pull_force: float
    pull_window: float
    recovery_timeout: float

    @classmethod
    def from_config(cls, cfg: Config) -> "SupervisionParams":
        s = cfg.safety.supervision.model_dump()
        s["recheck_angle"] = float(np.radians(float(s.pop("recheck_angle_deg"))))
        ints = ("path_samples", "held_profile_debounce_frames")
        return cls(**{k: (int(v) if k in ints else float(v)) for k, v in s.items()})


class HoldSupervisor:
    """The book of the current safe hold."""

    def __init__(self, params: SupervisionParams) -> None:
        self.params = params
        self.causes: dict[str, str] = {}
        self.held_from: State | None = None
        self.last_check = -np.inf                    # [s] the last feasibility check (or its planning)
        self.checked_poses: dict[str, pin.SE3] = {}  # what that check saw of the tracked profiles
        self.force_recheck = False
        self.back_off: np.ndarray | None = None      # the approach to back off from, once stopped
        self.backed_off = False
        self.asked_at: float | None = None           # [s] the person was last asked (motion_planning.person_request)
        self.request: PersonRequest | None = None    # what they were asked
        self.request_version = 0                     # counts changes of ``request`` (the node publishes each)
        self.resume_announced = False                # "resuming once the arm has stopped" said for this hold
        self.escape_pending = False                  # SSM held the motion by the hand: first away from it

    def clear(self) -> None:
        """No hold (a new task, an ERROR, a reset)."""
        self.causes.clear()
        self.held_from = None
        self.back_off, self.backed_off = None, False
        self.asked_at = None
        self.resume_announced = False
        self.escape_pending = False
        self.set_request(None)

    def begin(self, state: State) -> None:
        """A hold of ``state`` begins (its causes are added before)."""
        self.held_from = state
        self.asked_at, self.resume_announced = None, False
        self.set_request(None)

    def set_request(self, request: PersonRequest | None) -> None:
        if request is not None or self.request is not None:
            self.request = request
            self.request_version += 1

    def ask_due(self, now: float, since: float, ask_after: float) -> bool:
        """Ask the person (again)? ``ask_after`` [s] into the hold (which began at ``since``), and
        once more that long after a recheck the person's move (since the last request) did not clear."""
        if self.asked_at is None:
            return now - since >= ask_after
        return self.last_check > self.asked_at and now - self.last_check >= ask_after

    def add(self, cause: str, reason: str) -> bool:
        """Record ``cause``; True when its reason is new."""
        changed = self.causes.get(cause) != reason
        self.causes[cause] = reason
        self.resume_announced = False
        return changed

    def release(self, cause: str) -> bool:
        """``cause`` has cleared; True if it was held for."""
        return self.causes.pop(cause, None) is not None

    @property
    def resume_state(self) -> State:
        assert self.held_from is not None
        return RESUME_STATE.get(self.held_from, self.held_from)

    def text(self) -> str:
        """The alert: the causes, and what the person is asked to do (if asked)."""
        assert self.held_from is not None
        text = hold_text(self.held_from, self.causes)
        if self.request is not None:
            text += (" To go on: " if self.request.found else " ") + self.request.text + "."
        return text

    def checked(self, now: float, poses: dict[str, pin.SE3]) -> None:
        """A check (or the planning it belongs to) ran at ``now`` [s] on these profile poses."""
        self.last_check = now
        self.checked_poses = poses

    def recheck_due(self, now: float, latest: Mapping[str, tuple[float, pin.SE3]]) -> bool:
        """Check again? At Resume, or once recheck_period has passed and a profile the last check
        saw has moved by recheck_position / recheck_angle since (``latest``: body -> (stamp, pose))."""
        if self.force_recheck:
            return True
        p = self.params
        if now - self.last_check < p.recheck_period - 1e-9:
            return False
        for body, seen in self.checked_poses.items():
            entry = latest.get(body)
            if entry is not None:
                d = seen.actInv(entry[1])
                if (np.linalg.norm(d.translation) > p.recheck_position
                        or np.linalg.norm(pin.log3(d.rotation)) > p.recheck_angle):
                    return True
        return False
