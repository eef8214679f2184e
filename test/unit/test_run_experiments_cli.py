"""scripts/run_experiments as a user runs it: bad files, --only, evaluating bags, a launch end to end, Ctrl-C."""

import csv
import json
import os
import queue
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import yaml
from synthetic import synthetic_run
from synthetic_bag import write_bag

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "run_experiments"
FIXTURE = ROOT / "test" / "unit" / "fixtures" / "run_contract.launch"
EXPERIMENTS = ROOT / "config" / "experiments.yaml"
needs_ros = pytest.mark.skipif(shutil.which("roslaunch") is None, reason="roslaunch not on PATH (source env.sh)")


def run(*args, timeout=120):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True, timeout=timeout)


def two_experiments(tmp_path: Path) -> Path:
    entries = yaml.safe_load(EXPERIMENTS.read_text())["experiments"][:2]
    path = tmp_path / "two.yaml"
    path.write_text(yaml.safe_dump({"experiments": entries}))
    return path


class TestArguments:
    def test_bad_entry_named(self, tmp_path):
        """A bad field in the second entry: exit code 2 and a message naming the entry and the field."""
        entries = yaml.safe_load(EXPERIMENTS.read_text())["experiments"][:2]
        entries[1]["name"] = "bad"
        entries[1]["task"] = "Z"
        path = tmp_path / "bad.yaml"
        path.write_text(yaml.safe_dump({"experiments": entries}))
        r = run("--experiments", path, "--out", tmp_path / "out")
        assert r.returncode == 2
        assert "experiments[1] (bad).task: input should be 'L' or 'T' (got 'Z')" in r.stderr

    def test_bad_configuration_named(self, tmp_path):
        """A misspelt key in a --config-dir: exit code 2 and a message naming the file and the key."""
        config = Path(shutil.copytree(ROOT / "config", tmp_path / "config"))
        text = (config / "evaluation.yaml").read_text().replace("  max_align_mm:", "  max_allign_mm:")
        (config / "evaluation.yaml").write_text(text)
        r = run("--experiments", EXPERIMENTS, "--out", tmp_path / "out", "--config-dir", config)
        assert r.returncode == 2
        assert f"{config}/evaluation.yaml: evaluation.max_allign_mm: unknown key (did you mean max_align_mm?)" in r.stderr

    def test_missing_file_and_unknown_name(self, tmp_path):
        """A missing file and an --only name that is not in the file both exit with 2 and say so."""
        r = run("--experiments", tmp_path / "none.yaml", "--out", tmp_path / "out")
        assert r.returncode == 2 and "none.yaml" in r.stderr
        r = run("--experiments", EXPERIMENTS, "--out", tmp_path / "out", "--only", "exp9")
        assert r.returncode == 2 and "no experiment named ['exp9']" in r.stderr

    def test_unknown_group(self, tmp_path):
        """A --group no entry has exits with 2 and says so (the robustness group exists)."""
        r = run("--experiments", EXPERIMENTS, "--out", tmp_path / "out", "--group", "robustnes")
        assert r.returncode == 2 and "no experiment of group ['robustnes']" in r.stderr


@needs_ros
def test_launch_file_missing(tmp_path):
    """Without the launch file nothing runs: exit code 2 and roslaunch's reason, not one failure per experiment."""
    r = run("--experiments", EXPERIMENTS, "--out", tmp_path / "out", "--launch", tmp_path / "none.launch")
    assert r.returncode == 2 and "cannot launch" in r.stderr and "none.launch" in r.stderr
    assert not (tmp_path / "out" / "metrics.csv").exists()


class TestEvaluateOnly:
    def test_outputs(self, tmp_path):
        """With a good bag for exp1 and none for exp2: metrics.csv (both rows), table.md, exp1.png, the table printed,
        exit code 1 because exp2 could not be evaluated."""
        out = tmp_path / "out"
        out.mkdir()
        write_bag(out / "exp1.bag", synthetic_run()[0])
        r = run("--experiments", two_experiments(tmp_path), "--out", out, "--evaluate-only", "--method", "ours")
        assert r.returncode == 1, r.stderr
        with open(out / "metrics.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        assert [(x["name"], x["success"], x["final_state"]) for x in rows] == [("exp1", "true", "DONE"), ("exp2", "false", "NO_DATA")]
        assert float(rows[0]["duration_s"]) == pytest.approx(0.606, abs=1e-6)
        assert float(rows[0]["align_err_mm"]) == pytest.approx(1.0, abs=1e-6)
        assert (out / "exp1.png").is_file() and not (out / "exp2.png").exists()
        table = (out / "table.md").read_text()
        assert "| Mean ± SD |" in table and "| exp1 | 0.606 |" in table and table.strip() in r.stdout
        assert "ASSEMBLY" in r.stdout and "no such bag" in r.stdout


    def test_combinations(self, tmp_path):
        """Without --profile / --method, each of evaluation.run.combinations on its groups: exp1 (table_5_1) as
        realistic / ours (exp1.bag), realistic / thesis and ideal / ours (exp1-<profile>-<method>.bag); metrics.csv
        tells them apart by its profile and method columns and has the path margins of each."""
        out = tmp_path / "out"
        out.mkdir()
        for stem in ("exp1", "exp1-realistic-thesis", "exp1-ideal-ours"):
            write_bag(out / f"{stem}.bag", synthetic_run()[0])
        r = run("--experiments", EXPERIMENTS, "--out", out, "--evaluate-only", "--only", "exp1")
        assert r.returncode == 0, r.stdout + r.stderr
        with open(out / "metrics.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        assert [(x["name"], x["profile"], x["method"]) for x in rows] == [
            ("exp1", "realistic", "ours"), ("exp1", "realistic", "thesis"), ("exp1", "ideal", "ours")]
        assert all(float(x["min_sigma_min"]) > 0.0 and float(x["min_joint_margin_rad"]) > 0.0 for x in rows)
        assert (out / "exp1-realistic-thesis.png").is_file() and "## Profiles and methods side by side" in r.stdout
        one = run("--experiments", EXPERIMENTS, "--out", out, "--evaluate-only", "--only", "exp1", "--method", "thesis")
        with open(out / "metrics.csv", newline="") as f:
            assert [(x["profile"], x["method"]) for x in csv.DictReader(f)] == [("realistic", "thesis")], one.stdout


class TestMerge:
    def test_refused_without_a_whole_run(self, tmp_path):
        """--merge into a directory without a whole run to keep is refused, naming what is missing; with --random too."""
        r = run("--experiments", one_experiment(tmp_path), "--out", tmp_path / "out", "--merge", "--method", "thesis")
        assert r.returncode == 2 and "holds no whole run" in r.stderr and "exp1.bag" in r.stderr, r.stderr
        r = run("--random", "2", "--seed", "1", "--out", tmp_path / "out", "--merge")
        assert r.returncode == 2 and "--merge is for a selection" in r.stderr

    @needs_ros
    def test_rerun_one_combination(self, tmp_path):
        """A whole run of exp1 (realistic / ours, realistic / thesis, ideal / ours) is there; --merge --method thesis
        runs exp1 as realistic / thesis again (through the contract launch: no telemetry, a failed row) and keeps
        the two others, evaluated again from their bags, in a bare run's order; provenance.json keeps its record
        and names the rerun."""
        out = tmp_path / "out"
        out.mkdir()
        for stem in ("exp1", "exp1-realistic-thesis", "exp1-ideal-ours"):
            write_bag(out / f"{stem}.bag", synthetic_run()[0])
        (out / "provenance.json").write_text('{"commit": "aaa1111", "runs": 3}\n')
        r = run("--experiments", one_experiment(tmp_path), "--out", out, "--merge", "--method", "thesis",
                "--launch", FIXTURE, timeout=180)
        assert r.returncode == 1, r.stdout + r.stderr
        with open(out / "metrics.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        assert [(x["name"], x["profile"], x["method"], x["success"]) for x in rows] == [
            ("exp1", "realistic", "ours", "true"), ("exp1", "realistic", "thesis", "false"),
            ("exp1", "ideal", "ours", "true")]
        prov = json.loads((out / "provenance.json").read_text())
        assert prov["commit"] == "aaa1111" and prov["runs"] == 3
        assert len(prov["reruns"]) == 1 and prov["reruns"][0].startswith("1 runs (realistic / thesis: exp1) at ")


def one_experiment(tmp_path: Path) -> Path:
    path = tmp_path / "one.yaml"
    path.write_text(yaml.safe_dump({"experiments": yaml.safe_load(EXPERIMENTS.read_text())["experiments"][:1]}))
    return path


@needs_ros
def _processes_of(out):
    """The pids of the processes (but this one) whose command line names ``out``."""
    left = subprocess.run(["pgrep", "-f", str(out)], capture_output=True, text=True).stdout.split()
    return [p for p in left if int(p) != os.getpid()]


class TestLaunch:
    def test_end_to_end_with_a_contract_launch(self, tmp_path):
        """Through a launch with the contract's arguments (the fixture records the status only): the states are
        printed as they come, the bag is kept, and its lack of telemetry is reported as a failed row, exit code 1."""
        out = tmp_path / "out"
        r = run("--experiments", EXPERIMENTS, "--out", out, "--only", "exp1", "--launch", FIXTURE, "--method", "ours",
                timeout=180)
        assert r.returncode == 1, r.stdout + r.stderr
        lines = r.stdout.splitlines()
        states = [ln.split()[-1] for ln in lines if " s wall  " in ln]
        assert states == ["IDLE", "APPROACH", "DONE"]
        assert (out / "exp1.bag").is_file() and (out / "logs" / "exp1" / "roslaunch.log").is_file()
        assert "no telemetry on /hri_assembly_task/data" in r.stdout

    def test_ctrl_c(self, tmp_path):
        """Ctrl-C during a run stops the launch and every process of it, writes what there is and exits with 130."""
        out = tmp_path / "out"
        # --timeout bounds the run should DONE never be seen; every wait below is bounded as well.
        proc = subprocess.Popen([sys.executable, str(SCRIPT), "--experiments", str(EXPERIMENTS), "--out", str(out),
                                 "--only", "exp1,exp2", "--launch", str(FIXTURE), "--launch-arg", "hang:=true", "--method", "ours",
                                 "--timeout", "90"],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        lines: queue.Queue = queue.Queue()
        threading.Thread(target=lambda: [lines.put(ln) for ln in proc.stdout] + [lines.put(None)], daemon=True).start()
        seen, deadline = [], time.monotonic() + 120
        try:
            while time.monotonic() < deadline:
                try:
                    line = lines.get(timeout=1.0)
                except queue.Empty:
                    continue
                if line is None:
                    break
                seen.append(line)
                if line.rstrip().endswith("DONE"):
                    break
            assert seen and seen[-1].rstrip().endswith("DONE"), "no DONE within 120 s:\n" + "".join(seen)
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=180)   # the launch's grace (20 s) per escalation step, on a loaded machine
            except subprocess.TimeoutExpired:
                proc.send_signal(signal.SIGUSR1)   # run_experiments dumps its threads' stacks (faulthandler)
                time.sleep(2.0)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
                # What the killed runner leaves: the launch and its nodes (they carry the out path).
                subprocess.run(["kill", "-9", *_processes_of(out)], check=False, capture_output=True)
        rest = []
        while (line := lines.get(timeout=10)) is not None:
            rest.append(line)
        rest = "".join(rest)
        assert proc.returncode == 130, "exit code " + str(proc.returncode) + ", output:\n" + "".join(seen) + rest
        assert "interrupted" in rest and (out / "metrics.csv").is_file() and "[2/2]" not in rest
        assert _processes_of(out) == []
