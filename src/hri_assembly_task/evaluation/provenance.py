"""Where a measured figure comes from: the commit, the machine, its load, the date.

``make experiments`` (scripts/run_experiments) and ``make bench`` (bench/run_all.py) write it beside
their results; ``make report`` (evaluation/readme.py) names it above the figures it writes.
"""

from __future__ import annotations

import datetime
import json
import os
import platform
import subprocess
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[3]


def machine() -> str:
    """The CPU model, core count and kernel (from /proc/cpuinfo where there is one)."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def commit(root: Path = ROOT) -> str:
    """``git describe --always`` of the checkout at ``root``, ``-dirty`` when anything but results/
    differs from it (a run rewrites results/ as it goes: that is not a change of what ran);
    "unknown" outside one."""
    try:
        r = subprocess.run(["git", "-C", str(root), "describe", "--always"], capture_output=True,
                           text=True, timeout=10, check=False)
        changed = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no", "--",
                                  ".", ":(exclude)results"], capture_output=True, text=True, timeout=10, check=False)
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"
    name = r.stdout.strip()
    if not name:
        return "unknown"
    return name + ("-dirty" if changed.stdout.strip() else "")


def provenance() -> dict[str, Any]:
    """The commit, machine, 1-min load average and UTC date of a measurement starting now."""
    return {"commit": commit(), "machine": machine(), "load_average": round(os.getloadavg()[0], 1),
            "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")}


def write(path: Path, extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """Write :func:`provenance` (and ``extra``) as JSON to ``path``; the dict written."""
    data = {**provenance(), **(extra or {})}
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    return data


def describe(path: Path, command: str) -> str:
    """One sentence naming where the figures of ``command`` at ``path`` come from."""
    try:
        d = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return f"From the last `{command}` (its provenance not recorded)."
    extra = "".join(f", {k} {'; '.join(map(str, v)) if isinstance(v, list) else v}" for k, v in d.items()
                    if k not in ("commit", "machine", "load_average", "date"))
    return (f"From `{command}` at commit {d.get('commit', '?')} on {d.get('date', '?')}: {d.get('machine', '?')}, "
            f"load average {d.get('load_average', '?')} at the start{extra}.")
