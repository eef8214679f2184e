"""The randomized scenes' results directory (issue #15 item 3): resuming a sweep, and its report.

``results/random/`` holds ``scenes.yaml`` (the drawn scenes, random_scenes.scenes_text),
``metrics.csv`` (report.write_metrics_csv's columns, one row per scene run so far, written again
after every scene so an interrupted sweep keeps what it ran), ``provenance.json`` and the figures.
A rerun with the same SEED skips the scenes whose rows are there; a larger N extends the same
sweep (scene i of a seed never depends on N); other scenes under the same names (another SEED's
or other ranges') are refused, never mixed in.
"""

from __future__ import annotations

import csv
import math
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import yaml

from ..metrics import ExperimentMetrics
from .provenance import describe as describe_provenance
from .report import CSV_COLUMNS, _cell

class SweepError(ValueError):
    """A results directory that holds other scenes under the same names."""


COMMAND = "make experiments SET=random"   # provenance.json adds its N and SEED


def check_scenes(path: Path, new_text: str) -> None:
    """SweepError when ``path`` holds a scene of the same name as one of ``new_text`` but
    drawn otherwise (another seed's, other ranges'): its results are not the new scene's."""
    if not path.is_file():
        return
    old = {e["name"]: e for e in (yaml.safe_load(path.read_text(encoding="utf-8")) or {}).get("experiments") or []}
    new = {e["name"]: e for e in yaml.safe_load(new_text)["experiments"]}
    differ = sorted(n for n in old.keys() & new.keys() if old[n] != new[n])
    if differ:
        raise SweepError(f"{path}: {', '.join(differ[:3])}{' ...' if len(differ) > 3 else ''} were drawn "
                                "otherwise (another SEED, or config/random_scenes.yaml changed): move that "
                                "directory away or choose another OUT=")


def read_csv_rows(path: Path) -> list[dict[str, str]]:
    """metrics.csv's rows as they are ([] without the file)."""
    if not path.is_file():
        return []
    with path.open(encoding="utf-8", newline="") as f:
        return list(csv.DictReader(f))


def done_names(path: Path, names: Sequence[str]) -> set[str]:
    """The scenes of ``names`` that have a row in metrics.csv ``path`` (a resumed sweep skips them)."""
    return {r["name"] for r in read_csv_rows(path)} & set(names)


def write_merged_csv(path: Path, old: Sequence[Mapping[str, str]], new: Sequence[ExperimentMetrics],
                     order: Sequence[str], commit: str | None = None) -> Path:
    """metrics.csv of the rows already there and the new ones (a new row replaces an old one of its
    name), in ``order`` (the scenes file's; rows of names not in it after them): CSV_COLUMNS, then
    every extra column any row has, sorted. ``commit``: the new rows' ``commit`` column (a resumed
    sweep may span commits; provenance.json names only the last)."""
    rows: dict[str, dict[str, str]] = {r["name"]: dict(r) for r in old}
    for m in new:
        ran_at = commit or rows.get(m.name, {}).get("commit")
        rows[m.name] = {**{c: _cell(getattr(m, c)) for c in CSV_COLUMNS}, **{k: _cell(v) for k, v in m.extra.items()},
                        **({"commit": ran_at} if ran_at else {})}
    extra = sorted({k for r in rows.values() for k in r} - set(CSV_COLUMNS))
    rank = {n: i for i, n in enumerate(order)}
    names = sorted(rows, key=lambda n: (rank.get(n, len(rank)), n))
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", encoding="utf-8", newline="") as f:
        w = csv.writer(f)
        w.writerow([*CSV_COLUMNS, *extra])
        for n in names:
            w.writerow([rows[n].get(c, "nan") or "nan" for c in (*CSV_COLUMNS, *extra)])
    return path


@dataclass(frozen=True)
class Summary:
    """The figures the report gives of a random sweep's metrics.csv."""

    planned: int
    run: int
    succeeded: int
    causes: list[tuple[str, list[str]]]    # "final state: alert" of the failures, with the scenes
    limit_violations: int
    violating_runs: int
    max_contact_n: float
    tau_j_over_limit: int                  # episodes of the measured tau_J beyond the limits (contact impulses)
    unsettled: int                         # successful runs whose duration ends at RELEASE, not at rest
    duration_s: tuple[float, float, float] # p50, p90, max over the successful runs (NaN without one)
    ee_rmse_mm: tuple[float, float, float]


def _number(r: Mapping[str, str], key: str) -> float:
    try:
        return float(r[key])
    except (KeyError, ValueError):
        return math.nan


def _distribution(xs: Sequence[float]) -> tuple[float, float, float]:
    v = np.array([x for x in xs if math.isfinite(x)])
    if v.size == 0:
        return math.nan, math.nan, math.nan
    return float(np.percentile(v, 50)), float(np.percentile(v, 90)), float(v.max())


def summarize(rows: Sequence[Mapping[str, str]], planned: int) -> Summary:
    """The counts and distributions of ``rows`` (metrics.csv of ``planned`` scenes)."""
    ok = [r for r in rows if r["success"] == "true"]
    causes: dict[str, list[str]] = {}
    for r in rows:
        if r["success"] != "true":
            causes.setdefault(f"{r['final_state'] or '–'} — {r.get('final_alert') or 'no alert'}", []).append(r["name"])
    lv = [_number(r, "limit_violations") for r in rows]
    return Summary(
        planned=planned, run=len(rows), succeeded=len(ok),
        causes=sorted(causes.items(), key=lambda kv: (-len(kv[1]), kv[0])),
        limit_violations=int(sum(v for v in lv if math.isfinite(v))),
        violating_runs=sum(1 for v in lv if math.isfinite(v) and v > 0),
        tau_j_over_limit=int(sum(v for v in (_number(r, "tau_j_over_limit") for r in rows) if math.isfinite(v))),
        unsettled=sum(1 for r in ok if r.get("duration_settled") == "false"),
        max_contact_n=max((x for x in (_number(r, "max_contact_force_n") for r in rows) if math.isfinite(x)), default=math.nan),
        duration_s=_distribution([_number(r, "duration_s") for r in ok]),
        ee_rmse_mm=_distribution([1000.0 * _number(r, "ee_rmse_m") for r in ok]),
    )


def _fmt(t: tuple[float, float, float], digits: int) -> str:
    return " / ".join("–" if not math.isfinite(x) else f"{x:.{digits}f}" for x in t)


def section(out_dir: Path) -> str:
    """The README's ``random`` section from ``out_dir`` (results/random); says so when nothing was run."""
    scenes, metrics = out_dir / "scenes.yaml", out_dir / "metrics.csv"
    if not metrics.is_file() or not scenes.is_file():
        return (f"No randomized sweep in `results/{out_dir.name}/` yet: `{COMMAND} N=100 SEED=1` runs one "
                "(2-3 min of wall time per scene on this loaded 2-core machine; resumable).\n")
    planned = len(yaml.safe_load(scenes.read_text(encoding="utf-8"))["experiments"])
    rows = read_csv_rows(metrics)
    s = summarize(rows, planned)
    rate = f"{100.0 * s.succeeded / s.run:.0f} %" if s.run else "–"
    commits = Counter(r.get("commit") or "not recorded" for r in rows)
    lines = [describe_provenance(out_dir / "provenance.json", COMMAND), "",
             "| figure | value |", "|---|---|",
             f"| scenes run of the scenes drawn | {s.run} of {s.planned} |",
             *([f"| scenes run per commit (a resumed sweep) | {', '.join(f'{c}: {n}' for c, n in commits.items())} |"]
               if len(commits) > 1 or "not recorded" not in commits else []),
             f"| succeeded | {s.succeeded} of {s.run} ({rate}) |",
             f"| limit violations (episodes; runs with one) | {s.limit_violations}; {s.violating_runs} |",
             f"| measured tau_J beyond the torque limits (episodes; contact impulses, nothing commanded) | {s.tau_j_over_limit} |",
             f"| largest contact force [N] | {'–' if not math.isfinite(s.max_contact_n) else f'{s.max_contact_n:.1f}'} |",
             f"| duration p50 / p90 / max [s] (succeeded) | {_fmt(s.duration_s, 1)} |",
             f"| durations ending at RELEASE, the joints never at rest (succeeded) | {s.unsettled} |",
             f"| end-effector RMSE p50 / p90 / max [mm] (succeeded) | {_fmt(s.ee_rmse_mm, 2)} |", ""]
    if s.causes:
        lines += ["| failures: final state — the controller's last alert | runs | scenes |", "|---|---|---|"]
        lines += [f"| {c.replace('|', '/')} | {len(ns)} | {', '.join(ns)} |" for c, ns in s.causes]
    else:
        lines.append("No failures." if s.run else "No scene run yet.")
    return "\n".join(lines) + "\n"
