"""The whole stack in lockstep (franka_sim, controller, gripper_node, scripted operator, recorder):
the default task, timed.

Figures: the controller's compute per 1 kHz tick (p50, p99) [us]; the real-time factor of the whole
stack in lockstep (sim time over wall time while the controller runs); the retarget latency [ms],
from a motion-capture frame's arrival at the controller to the trajectory retargeted from it being
active (p50, p95, max, in wall time).
"""

from __future__ import annotations

import json
import tempfile
from dataclasses import replace
from pathlib import Path

from hri_assembly_task.config import package_path
from hri_assembly_task.evaluation.runner import LaunchSpec, run_experiment


def run() -> dict[str, float]:
    with tempfile.TemporaryDirectory() as tmp:
        stats_path = Path(tmp) / "controller_stats.json"
        spec = replace(LaunchSpec.from_config(), timeout_s=600.0, extra_args=(f"controller_stats:={stats_path}",))
        result = run_experiment(spec, package_path("config", "scenarios.yaml"), "default", Path(tmp) / "run.bag",
                                Path(tmp) / "logs")
        if not stats_path.is_file():
            raise RuntimeError(f"bench_stack: no controller statistics ({result.message})")
        s = json.loads(stats_path.read_text(encoding="utf-8"))
    res = {
        "control_tick_p50_us": round(s["tick_p50_us"], 1),
        "control_tick_p99_us": round(s["tick_p99_us"], 1),
        "rtf_lockstep": round(s["rtf"], 3),
        "retarget_latency_ms": round(s["retarget_latency_p50_ms"], 3),
        "retarget_latency_p95_ms": round(s["retarget_latency_p95_ms"], 3),
        "retarget_latency_max_ms": round(s["retarget_latency_max_ms"], 3),
        "retargets": int(s["retargets"]),
        "stack_sim_s": round(s["sim_s"], 3),
    }
    print(
        f"stack (default task, lockstep): controller tick p50 {res['control_tick_p50_us']} us, p99 "
        f"{res['control_tick_p99_us']} us; real-time factor {res['rtf_lockstep']}; retarget latency p50 "
        f"{res['retarget_latency_ms']} ms, p95 {res['retarget_latency_p95_ms']} ms, max "
        f"{res['retarget_latency_max_ms']} ms over {res['retargets']} retargets"
    )
    return res


if __name__ == "__main__":
    run()
