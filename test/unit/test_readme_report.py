"""make report (evaluation/readme.py): the README's results sections written from results/, and the
README as committed equal to what its committed results give."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from hri_assembly_task.evaluation import provenance
from hri_assembly_task.evaluation.readme import ReportError, render
from hri_assembly_task.evaluation.report import CSV_COLUMNS

ROOT = Path(__file__).resolve().parents[2]

EXPERIMENTS = """experiments:
  - {name: exp1, group: table_5_1}
  - {name: exp2, group: table_5_1}
  - {name: fault_x, group: faults}
  - {name: rob_a, group: robustness}
  - {name: rob_b, group: robustness}
"""
TABLE = """# Experiment metrics

## Table 5.1 experiments beside the thesis' Table 6.1

| Exp | Duration [s] |
|---|---|
| exp1 | 10.000 |
| Mean ± SD | 10.000 |

## All metrics
"""


def write_results(d: Path) -> Path:
    (d / "experiments").mkdir(parents=True)
    rows = [  # name, success, final, duration, ee_rmse, joint, tau, mm, deg, force, violations; fault_expected,
        # tau_j_over_limit, duration_settled
        ("exp1", "true", "DONE", 10.0, 0.001, 0, 0, 0, 0, 12.5, 0, "nan", 1, "true"),   # metrics.csv's missing value
        ("exp2", "true", "DONE", 12.0, 0.003, 0, 0, 0, 0, 8.0, 0, "", 2, "false"),
        ("fault_x", "false", "ERROR", 3.0, 0.002, 0, 0, 0, 0, 250.0, 0, "true", 0, "true"),
        ("rob_a", "false", "SAFE_HOLD", "nan", "nan", 0, 0, 0, 0, "nan", 2, "", "nan", "nan"),
        ("rob_b", "false", "DONE", 20.0, 0.002, 0, 0, 16.94, 2.54, 5.0, 0, "", 0, "true"),
    ]
    lines = [",".join(CSV_COLUMNS + ("fault_expected", "tau_j_over_limit", "duration_settled"))] + [
        ",".join(map(str, r)) for r in rows]
    (d / "experiments" / "metrics.csv").write_text("\n".join(lines) + "\n")
    (d / "experiments" / "table.md").write_text(TABLE)
    provenance.write(d / "experiments" / "provenance.json", {"planning time": "measured"})
    (d / "bench.json").write_text(json.dumps({"machine": "CPU X, 2 cores", "commit": "abc123", "load_average": 1.5,
                                              "ik_p95_ms": 1.25, "rtf_lockstep": 2.5, "zz_other": 7}))
    (d / "run.log").write_text("... noise\n[INFO] RESULT success=true duration=11.1 s\n")
    (d / "experiments.yaml").write_text(EXPERIMENTS)
    return d


README = "# x\n<!-- report:experiments -->\nold\n<!-- /report:experiments -->\ntext\n<!-- report:bench -->\n" \
         "<!-- /report:bench -->\n<!-- report:run -->\nstale\n<!-- /report:run -->\n"


def test_sections_from_results(tmp_path):
    d = write_results(tmp_path)
    out = render(README, d, d / "experiments.yaml")
    assert "old" not in out and "stale" not in out and "text\n" in out
    assert "| exp1 | 10.000 |" in out                                   # table.md's Table 5.1
    assert "| table_5_1 | 2 | 2 | 11.0 ± 1.4 | 2.0 ± 1.4 | 12.5 | 0 | 3 | – |" in out
    assert "| faults | 1 | 1 |" in out                                   # reacted as expected, though ERROR
    assert "| robustness | 2 | 0 | – | – | 5.0 | 2 | 0 | rob_a (SAFE_HOLD), rob_b (DONE, aligned 16.9 mm / 2.5°) |" in out
    assert "end at RELEASE because the joints never came to rest (the arm compliant against a trembling hand): exp2." in out
    assert "at commit " in out and "planning time measured" in out
    assert "| IK p95 (`ik_p95_ms`) | 1.25 |" in out and "(`zz_other`) | 7 |" in out
    assert out.index("ik_p95_ms") < out.index("zz_other") and "load average 1.5" in out
    assert "RESULT success=true duration=11.1 s" in out
    assert render(out, d, d / "experiments.yaml") == out                 # idempotent


def test_missing_results_named(tmp_path):
    d = write_results(tmp_path)
    (d / "bench.json").unlink()
    with pytest.raises(ReportError, match="bench.json: no such file"):
        render(README, d, d / "experiments.yaml")
    kept = render(README, d, d / "experiments.yaml", strict=False)        # make bench / experiments: the rest
    assert "<!-- report:bench -->\n<!-- /report:bench -->" in kept and "stale" not in kept
    with pytest.raises(ReportError, match="unknown report section 'nope'"):
        render("<!-- report:nope -->\n<!-- /report:nope -->", d, d / "experiments.yaml")
    with pytest.raises(ReportError, match="no <!-- report"):
        render("# no markers", d, d / "experiments.yaml")


def test_readme_equals_its_committed_results():
    """The README's results sections are what `make report` writes from the committed results/."""
    r = subprocess.run([sys.executable, "-m", "hri_assembly_task.evaluation.readme", "--check",
                        "--readme", str(ROOT / "README.md"), "--results", str(ROOT / "results"),
                        "--experiments", str(ROOT / "config" / "experiments.yaml")],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
