"""`make report`: the README's results sections, written from results/ (issue #15 item 4).

Every measured figure in README.md sits between a pair of markers,
``<!-- report:NAME -->`` ... ``<!-- /report:NAME -->``, and is written there by :func:`render` from the
files the measuring commands leave in results/:

- ``experiments``: results/experiments/ (``make experiments``): table.md's Table 5.1 beside the
  thesis' Table 6.1, and a summary per group of config/experiments.yaml from metrics.csv;
- ``robustness``: the same of results/robustness/ (``make experiments GROUP=robustness,ask_person
  OUT=results/robustness``, issue #13's scenes);
- ``random``: results/random/ (``make experiments SET=random N=... SEED=...``, issue #15's randomized
  scenes): how many of the drawn scenes ran, success, failure causes, limit violations, the largest
  contact force, duration and RMSE p50 / p90 / max (random_results.section); it says so when there
  is no sweep yet;
- ``bench``: results/bench.json (``make bench``), every figure with what it measures;
- ``run``: results/run.log (``make run``), its RESULT line.

Each section names where its figures come from (the commit and the machine of the run, from the
``provenance`` the measuring command wrote), so a figure is never older than it says. ``--check``
exits 1 when the README differs from what the results give (test/unit/test_readme_report.py runs
it on the committed results).
"""

from __future__ import annotations

import argparse
import csv
import itertools
import json
import math
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

import yaml

from . import random_results
from .provenance import describe as describe_provenance
from .report import mean_sd

MARKER = re.compile(r"(<!-- report:(?P<name>[a-z_]+) -->\n)(?P<body>.*?)(<!-- /report:(?P=name) -->)", re.S)


class ReportError(Exception):
    """A results file missing or malformed, or a README marker missing: the message names which."""


# What each bench.json figure measures (bench/*.py print the same); units are in the key's suffix.
BENCH_LABELS: dict[str, str] = {
    "control_tick_p50_us": "control tick (the controller's compute per sample, whole stack) p50",
    "control_tick_p99_us": "control tick p99",
    "supervision_cycle_p99_us": "supervision cycle (whole Controller cycle, whole stack) p99",
    "robot_loop_p99_us": "franka_sim's 1 kHz robot-side loop p99",
    "rtf_lockstep": "real-time factor of the whole stack in lockstep",
    "retarget_latency_ms": "retarget latency (frame arrival to the first setpoint using it) p50",
    "realtime_missed_setpoints": "missed setpoints in a real-time whole-stack run",
    "realtime_stream_dry_holds": "stream-ran-dry holds in a real-time whole-stack run",
    "ik_success_rate": "IK success rate (random reachable targets)",
    "ik_median_ms": "IK median",
    "ik_p95_ms": "IK p95",
    "plan_collision_free_p50_ms": "collision-free plan on the robustness scenes' hard motions p50",
    "plan_collision_free_p95_ms": "collision-free plan p95",
}


@dataclass(frozen=True)
class Row:
    """One line of metrics.csv, as the report needs it."""

    name: str
    success: bool
    final_state: str
    duration_s: float
    ee_rmse_m: float
    max_contact_force_n: float
    limit_violations: float
    fault_expected: str
    run: str = ""          # "profile / method" (metrics.csv's columns; "" in results older than them)
    tau_j_over_limit: float = math.nan   # NaN in results older than the column
    duration_settled: str = ""           # "true" / "false"; "" in results older than the column
    align_err_mm: float = math.nan
    align_err_deg: float = math.nan

    def outcome(self) -> str:
        """The final state, and for a run that got there but missed the alignment, by how much."""
        state = self.final_state or "–"
        if state == "DONE" and not self.success and math.isfinite(self.align_err_mm):
            return f"{state}, aligned {self.align_err_mm:.1f} mm / {self.align_err_deg:.1f}°"
        return state

    @classmethod
    def from_csv(cls, d: Mapping[str, str]) -> "Row":
        try:
            return cls(d["name"], d["success"] == "true", d["final_state"], float(d["duration_s"]),
                       float(d["ee_rmse_m"]), float(d["max_contact_force_n"]), float(d["limit_violations"]),
                       d.get("fault_expected", ""), " / ".join(d[k] for k in ("profile", "method") if d.get(k)),
                       float(d.get("tau_j_over_limit") or "nan"), d.get("duration_settled", ""),
                       float(d.get("align_err_mm") or "nan"), float(d.get("align_err_deg") or "nan"))
        except (KeyError, ValueError) as e:
            raise ReportError(f"metrics.csv: row {d.get('name', '?')}: {e!r}") from e


def _mean_sd(xs: Sequence[float]) -> str:
    """report.mean_sd as "m ± sd" to 0.1 (a single value: ± 0.0); "–" without a finite value."""
    m, sd, n = mean_sd(xs)
    return "–" if n == 0 else f"{m:.1f} ± {(sd if n > 1 else 0.0):.1f}"


def _count(xs: Iterable[float]) -> str:
    """The sum of the finite values of ``xs``; "–" when none is (results older than the column)."""
    v = [x for x in xs if math.isfinite(x)]
    return str(int(sum(v))) if v else "–"


def read_rows(path: Path) -> list[Row]:
    if not path.is_file():
        raise ReportError(f"{path}: no such file (run `make experiments` first)")
    with path.open(encoding="utf-8") as f:
        return [Row.from_csv(d) for d in csv.DictReader(f)]


def groups_of(experiments: Path) -> dict[str, str]:
    """Experiment name -> its group in the experiments file (``other`` for an entry without one)."""
    entries = yaml.safe_load(experiments.read_text(encoding="utf-8"))["experiments"]
    return {e["name"]: e.get("group", "other") for e in entries}


def _table_61(table_md: str, heading: str = "## Table 5.1 experiments beside the thesis' Table 6.1",
              caption: str = "") -> str:
    """table.md's first table under ``heading`` (its lines starting with '|'), after ``caption`` or
    the rest of the heading's line (a profile / method) as the table's caption."""
    part = table_md.split(heading, 1)
    if len(part) < 2:
        return ""
    rest, _, body = part[1].partition("\n")
    caption = caption or (f"{heading.lstrip('# ')}{rest}:" if rest.strip() else "")
    table = list(itertools.takewhile(lambda ln: ln.startswith("|"),
                                     itertools.dropwhile(lambda ln: not ln.startswith("|"), body.splitlines())))
    return "\n".join(([caption, ""] if caption and table else []) + table)


def experiments_section(results: Path, experiments: Path, subdir: str = "experiments",
                        command: str = "make experiments") -> str:
    """Table 5.1 beside Table 6.1 (from table.md) and a row per group (from metrics.csv) of ``results/subdir``."""
    out_dir = results / subdir
    rows = read_rows(out_dir / "metrics.csv")
    table = (out_dir / "table.md").read_text(encoding="utf-8") if (out_dir / "table.md").is_file() else ""
    groups = groups_of(experiments)
    lines = [describe_provenance(out_dir / "provenance.json", command), ""]
    side = _table_61(table, "## Profiles and methods side by side",
                     "Each experiment run with several profiles / methods (σ_min: the smallest singular value of panda_ee's "
                     "Jacobian, its minimum along the path; joint margin: the smallest distance to Table 4.1's position "
                     "limits; hri_assembly_task.evaluation.path_margins):")
    for t in (_table_61(table), side):
        if t:
            lines += [t, ""]
    lines += ["| group | runs | succeeded | duration [s] | ee RMSE [mm] | max contact [N] | limit violations "
              "| τ_J beyond limit | not succeeded |",
              "|---|---|---|---|---|---|---|---|---|"]
    by_group: dict[str, list[Row]] = {}
    for r in rows:   # a group per profile / method when there are several
        g = groups.get(r.name, "other")
        by_group.setdefault(g + (f" ({r.run})" if len({x.run for x in rows}) > 1 else ""), []).append(r)
    for g, rs in by_group.items():
        # a fault case succeeds when it reacted as its entry expects (it may end in ERROR)
        ok = [r for r in rs if (r.fault_expected == "true" if r.fault_expected in ("true", "false") else r.success)]
        bad = [f"{r.name} ({r.outcome()})" for r in rs if r not in ok]
        lines.append(f"| {g} | {len(rs)} | {len(ok)} | {_mean_sd([r.duration_s for r in ok])} "
                     f"| {_mean_sd([1000 * r.ee_rmse_m for r in ok])} "
                     f"| {max((r.max_contact_force_n for r in rs if math.isfinite(r.max_contact_force_n)), default=math.nan):.1f} "
                     f"| {int(sum(r.limit_violations for r in rs if math.isfinite(r.limit_violations)))} "
                     f"| {_count(r.tau_j_over_limit for r in rs)} "
                     f"| {', '.join(bad) or '–'} |")
    unsettled = [r.name + (f" ({r.run})" if r.run else "") for r in rows if r.success and r.duration_settled == "false"]
    lines.append("")
    lines.append("Means ± SD over the runs that succeeded (for `faults`: reacted as their entry expects); "
                 "durations include the planning time the run paid (the controller's `planning_time` mode). "
                 "Limit violations: episodes of a joint beyond Table 4.1's position, velocity or commanded-torque "
                 "limits; τ_J beyond limit: episodes of the measured joint torque beyond the torque limits, which "
                 "a contact impulse gives with nothing commanded (hri_assembly_task.metrics). "
                 + (f"Durations of successful runs that end at RELEASE because the joints never came to rest "
                    f"(the arm compliant against a trembling hand): {', '.join(unsettled)}." if unsettled else
                    "Every successful run's duration ends with the joints at rest."))
    return "\n".join(lines) + "\n"


def bench_section(results: Path, _experiments: Path) -> str:
    path = results / "bench.json"
    if not path.is_file():
        raise ReportError(f"{path}: no such file (run `make bench` first)")
    data: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    lines = [f"`make bench` on {data.get('machine', 'an unnamed machine')}"
             + (f", commit {data['commit']}" if "commit" in data else "")
             + (f", load average {data['load_average']} while measured" if "load_average" in data else "") + ":", "",
             "| figure | value |", "|---|---|"]
    keys = [k for k in BENCH_LABELS if k in data] + sorted(k for k in data if k not in BENCH_LABELS
                                                          and k not in ("machine", "commit", "load_average", "date"))
    for k in keys:
        v = data[k]
        text = f"{v:.4g}" if isinstance(v, float) else json.dumps(v)
        lines.append(f"| {BENCH_LABELS.get(k, k)} (`{k}`) | {text} |")
    return "\n".join(lines) + "\n"


def run_section(results: Path, _experiments: Path) -> str:
    path = results / "run.log"
    if not path.is_file():
        raise ReportError(f"{path}: no such file (run `make run` first)")
    found = [ln.strip() for ln in path.read_text(encoding="utf-8", errors="replace").splitlines() if "RESULT " in ln]
    if not found:
        raise ReportError(f"{path}: no RESULT line (the run did not finish)")
    return f"The last `make run` (`results/run.log`):\n\n```\n{found[-1][found[-1].index('RESULT '):]}\n```\n"


def robustness_section(results: Path, experiments: Path) -> str:
    return experiments_section(results, experiments, "robustness",
                               "make experiments GROUP=robustness,ask_person OUT=results/robustness")


def random_section(results: Path, _experiments: Path) -> str:
    return random_results.section(results / "random")


SECTIONS: dict[str, Callable[[Path, Path], str]] = {
    "experiments": experiments_section, "robustness": robustness_section, "bench": bench_section, "run": run_section,
    "random": random_section,
}


def render(readme: str, results: Path, experiments: Path, strict: bool = True) -> str:
    """``readme`` with every marked section rewritten from ``results``; ReportError for an unknown
    section name, and (``strict``) for a section whose results are missing; not strict, such a
    section is left as it is, with a warning on stderr."""
    def one(m: re.Match) -> str:
        name = m.group("name")
        if name not in SECTIONS:
            raise ReportError(f"README: unknown report section {name!r} (known: {', '.join(SECTIONS)})")
        try:
            return m.group(1) + SECTIONS[name](results, experiments) + m.group(4)
        except ReportError as e:
            if strict:
                raise
            print(f"report: section {name} left as it was: {e}", file=sys.stderr)
            return m.group(0)
    out, n = MARKER.subn(one, readme)
    if n == 0:
        raise ReportError("README: no <!-- report:NAME --> ... <!-- /report:NAME --> markers")
    return out


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--readme", type=Path, default=Path("README.md"))
    p.add_argument("--results", type=Path, default=Path("results"))
    p.add_argument("--experiments", type=Path, default=Path("config/experiments.yaml"))
    p.add_argument("--check", action="store_true", help="exit 1 if the README differs from the results")
    args = p.parse_args(argv)
    try:
        old = args.readme.read_text(encoding="utf-8")
        new = render(old, args.results, args.experiments, strict=args.check)
    except (ReportError, OSError) as e:
        print(f"report: {e}", file=sys.stderr)
        return 2
    if args.check:
        if new != old:
            print(f"report: {args.readme} differs from what {args.results} gives: run `make report`", file=sys.stderr)
            return 1
        return 0
    args.readme.write_text(new, encoding="utf-8")
    print(f"report: wrote {len(MARKER.findall(new))} sections of {args.readme} from {args.results}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
