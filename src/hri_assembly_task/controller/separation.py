"""SeparationSupervision: speed and separation monitoring in the robot's solo states (ISO/TS 15066
5.5.4; safety.ssm).

Every cycle (the motion-capture rate) it sets the running segment's time scale from the separation
between the robot and the person's hand, down to a stop on the path, and tells the Controller when
the regime changes (clear, slowed, stopped) so the operator reads why the robot waits.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np
import pinocchio as pin

from ..kinematics import KinematicsSolver
from ..safety.ssm import SpeedSeparationMonitor
from ..task import ProfileGeometry


@dataclass(frozen=True)
class RegimeChange:
    """The SSM regime changed to ``regime`` ("clear", "slowed", "stopped") for ``reason``."""

    regime: str
    previous: str
    reason: str


class SeparationSupervision:
    def __init__(self, kinematics: KinematicsSolver, config: Mapping[str, Any], robot_geom: ProfileGeometry,
                 human_geom: ProfileGeometry) -> None:
        self.monitor = SpeedSeparationMonitor(kinematics, config, robot_geom, human_geom)
        self.regime = "clear"
        self.scale = 1.0
        self.closest = ""
        self.distance = float("inf")     # [m] the last update's separation (inf: no hand)
        p = self.monitor.params
        #: [m] S_p(0) + hysteresis: nearer than this the arm is where no planned way goes (motion_planning)
        self.near_distance = p.protective_distance(0.0, 0.0) + p.hysteresis

    def reset(self) -> None:
        self.monitor.reset()
        self.regime = "clear"
        self.scale = 1.0
        self.closest = ""
        self.distance = float("inf")

    def off(self) -> None:
        """Outside the solo states: full speed, SSM forgotten."""
        if self.regime != "clear":
            self.reset()
        self.scale = 1.0

    def update(self, hand: np.ndarray | None, q: np.ndarray, dq_nominal: np.ndarray, now: float,
               held: pin.SE3 | None) -> RegimeChange | None:
        """One SSM update: ``hand`` the tracked hand's position (None: not seen), q the measured
        joints, dq_nominal the segment's velocity at its planned speed; sets :attr:`scale`."""
        st = self.monitor.update(hand, q, dq_nominal, now, held)
        self.scale, self.distance = st.scale, st.distance
        regime = "stopped" if st.stopped or st.scale <= 0.0 else ("slowed" if st.scale < 1.0 else "clear")
        # A stop is announced again when what it is for changes (the hand seen at last, another
        # part nearest), so the alert never keeps an old reason.
        if regime == self.regime and (regime != "stopped" or st.closest == self.closest):
            return None
        change = RegimeChange(regime, self.regime, st.reason)
        self.regime, self.closest = regime, st.closest
        return change
