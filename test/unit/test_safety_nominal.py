"""Every scene of config/scenarios.yaml (franka_sim's start scenes) runs to DONE in closed loop with
the whole safety layer on and no safe hold: no false positive of the feasibility check, the
motion-capture monitor, PFL or SSM (whose slow-downs are allowed), within Table 4.1. The person is
franka_sim's (human_rest, presentation, tremor, drift). The experiments of config/experiments.yaml
do the same on MuJoCo (test_mujoco_task.py). The same checks catch the true faults of
test_controller_safety.py (a profile across the path, an unreachable person, a push, a hand on the
way, lost or corrupt motion capture)."""

import numpy as np
import pytest

from closed_loop import scenario_loop
from hri_assembly_task.config import JointLimits
from hri_assembly_task.controller import Controller
from hri_assembly_task.task import load_scenarios
from test_controller import check_limits

NOMINAL = [s for s in load_scenarios("config/scenarios.yaml") if not s.faults]


@pytest.mark.parametrize("scenario", NOMINAL, ids=[s.name for s in NOMINAL])
def test_nominal_runs_without_a_hold(config, scenario):
    """DONE through the thesis' states, never SAFE_HOLD or ERROR, limits kept."""
    c = Controller(config)
    loop = scenario_loop(c, scenario)
    loop.run_for(0.01)
    c.command("start", scenario.spec)
    assert loop.run_until("ASSEMBLY", 50.0), (loop.states, c.alert)
    loop.run_for(0.5)
    c.command("assembly_done")
    assert loop.run_until("DONE", 10.0), (loop.states, c.alert)
    assert "SAFE_HOLD" not in loop.states and "ERROR" not in loop.states, loop.states
    check_limits(loop, JointLimits.from_config(config))
    assert np.all(np.isfinite(np.array(loop.log["tau"])))
