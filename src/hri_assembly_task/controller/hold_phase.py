"""HoldPhase: SAFE_HOLD (thesis 3.4) as the Controller runs it: entering it for a cause, each cycle
in it (backing off from a contact, seeing whether each cause has cleared, planning a failed check
again, asking the person for help), and resuming the interrupted state once no cause is left and
the hold's stop has ended (the resumed state plans its motion from rest). HoldSupervisor
(holds.py) keeps the book.

A feasibility or planning hold of ALIGNMENT / ASSEMBLY waits for the person's profile, which only
the person can move: ``motion_planning.person_request.ask_after`` into it (and again as long after
a move that did not clear it), a planning job finds the least change of the profile's pose that
clears it (motion_planning.person_request), and the alert asks for it in words; the request is
also the controller's ``holds.request`` (the node publishes it on /hri_assembly_task/person_request).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..fsm import ACTIVE_STATES, State
from ..motion_planning.person_request import PersonRequest
from ..task import presentation_instruction
from .alerts import HOLD_CONTACT, HOLD_FEASIBILITY, HOLD_MOCAP, HOLD_PERSON, HOLD_PLANNING
from .motion import PersonQuery
from .signals import ALERT_INFO, ALERT_WARN
from .watchers import NEEDED_BODIES

if TYPE_CHECKING:
    from .coordinator import Controller


class HoldPhase:
    """SAFE_HOLD's transitions and cycle."""

    def __init__(self, controller: "Controller") -> None:
        self.c = controller
        self.request_params = controller.cfg.motion_planning.person_request
        self.ask_after = float(self.request_params.ask_after)

    def hold_for(self, cause: str, reason: str) -> None:
        """Hold still for ``cause`` (alerts.HOLD_*), saying why; more causes may add up."""
        c = self.c
        if c.state not in ACTIVE_STATES and c.state is not State.SAFE_HOLD:
            return
        changed = c.holds.add(cause, reason)
        if c.state in ACTIVE_STATES:
            c.holds.begin(c.state)
            c.stand_still()
            c.enter(State.SAFE_HOLD)
            c.holds.last_check = c.now
            changed = True
        if changed:
            c.set_alert(c.holds.text(), ALERT_WARN)

    def release(self, cause: str) -> None:
        """``cause`` has cleared: resume the state the hold came from once no cause is left."""
        c = self.c
        had = c.holds.release(cause)
        if c.state is not State.SAFE_HOLD or c.holds.held_from is None:
            return
        if c.holds.causes:
            if had:
                c.set_alert(c.holds.text(), ALERT_WARN)
            return
        self._resume_when_still(cause)

    def _resume_when_still(self, cleared: str = "") -> None:
        """Resume the held state once the hold's stop has ended; until then SAFE_HOLD stays, with no
        cause left, and :meth:`step` tries again each cycle."""
        c = self.c
        if not c.traj.done:
            if not c.holds.resume_announced:
                c.holds.resume_announced = True
                c.set_alert(f"SAFE_HOLD in {c.holds.held_from.value}: {cleared or 'the hold'}: cleared; "
                            "resuming once the arm has stopped.", ALERT_INFO)
            return
        state = c.holds.resume_state
        c.holds.clear()
        c.enter(state, resume=True)

    def step(self) -> None:
        """In SAFE_HOLD: back off from a contact, and see whether each cause has cleared."""
        c, h = self.c, self.c.holds
        held = h.held_from
        assert held is not None
        if not h.causes:
            self._resume_when_still()
            return
        if HOLD_CONTACT in h.causes and h.back_off is not None and not h.backed_off and c.idle:
            c.solo.plan_back_off(held)
        if HOLD_MOCAP in h.causes and all(c.mocap.seen(b, c.now) for b in NEEDED_BODIES.get(held, ())):
            self.release(HOLD_MOCAP)
        if HOLD_PERSON in h.causes and c.alignment.ready_to_plan():
            self.release(HOLD_PERSON)
        if h.escape_pending:
            if c.idle:
                c.solo.plan_escape()
            return
        # A failed check again once something moved; an abandoned plan again after a while anyway.
        retry = HOLD_PLANNING in h.causes and c.now - h.last_check >= c.sup.recheck_period
        if (HOLD_FEASIBILITY in h.causes or HOLD_PLANNING in h.causes) and c.idle \
                and (retry or h.recheck_due(c.now, c.mocap.latest)):
            self._recheck(held)
        if self._person_can_help(held) and c.idle and h.ask_due(c.now, c.state_since, self.ask_after):
            self._ask_person(held)

    def _person_can_help(self, held: State) -> bool:
        """The hold waits for the person's profile: ALIGNMENT's goal or way failed, and the
        profile is seen and held still (so the request starts from where it will stay)."""
        c, h = self.c, self.c.holds
        # Not the thesis' method (hri_assembly_task.method): it has no planned ways, and its refused
        # alignment is an ERROR (Listing A.6), so no such hold waits for the person.
        return (c.method.planned_ways and held in (State.ALIGNMENT, State.ASSEMBLY)
                and bool({HOLD_FEASIBILITY, HOLD_PLANNING} & set(h.causes))
                and HOLD_MOCAP not in h.causes and c.mocap.human_filtered is not None
                and c.alignment.ready_to_plan())

    def _ask_person(self, held: State) -> None:
        """Find the least change of the person's profile that clears the hold (a planning job), then
        ask for it (module docstring)."""
        c, h = self.c, self.c.holds
        assert c.spec is not None and c.grasp is not None and c.mocap.human_filtered is not None
        req = PersonQuery(c.alignment.request(c.mocap.human_filtered[1], c.alignment.standoff),
                          presentation_instruction(c.spec))
        h.asked_at = c.now

        def done(r: PersonRequest) -> None:
            if c.state is not State.SAFE_HOLD or h.held_from is not held or not h.causes:
                return
            h.set_request(r)
            c.events.append((c.now, f"asked the person ({r.tried} changes tried): {r.text}"))
            c.set_alert(h.text(), ALERT_WARN)

        c.submit("finding what the person could change", "person_request", "person_request", req, done)

    def _recheck(self, held: State) -> None:
        """Plan the held state's motion again; its job resumes the state when the check passes.
        Toward the person's profile only once they hold it still (a profile being carried back
        into place is not yet where it will be)."""
        c = self.c
        if held in (State.ALIGNMENT, State.ASSEMBLY) and not c.alignment.ready_to_plan():
            return
        c.holds.force_recheck = False
        c.holds.last_check = c.now
        c.holds.release(HOLD_PLANNING)
        if held in (State.ALIGNMENT, State.ASSEMBLY):
            c.alignment.plan()
        elif not c.solo.replan(held):
            self.release(HOLD_FEASIBILITY)
