"""Issue #15 item 3, randomized scenes: the generator (evaluation/random_scenes.py) is deterministic
per seed, keeps every scene within config/random_scenes.yaml's ranges and reachable, writes a file
the experiments loader reads; a sweep resumes (evaluation/random_results.py, scripts/run_experiments
--random) and its report counts what metrics.csv holds."""

import csv
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from hri_assembly_task.config import ConfigError, JointLimits, load_config
from hri_assembly_task.evaluation import random_results
from hri_assembly_task.evaluation.random_scenes import (
    RandomScenesConfig, RandomScenesError, ReachabilityCheck, draw_scenes, load_random_config, scenes_text)
from hri_assembly_task.evaluation.report import CSV_COLUMNS
from hri_assembly_task.metrics import ExperimentMetrics
from hri_assembly_task.task import load_scenarios, scenario_from_dict

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "run_experiments"
FIXTURE = ROOT / "test" / "unit" / "fixtures" / "run_contract.launch"
CONFIG = load_config()
LIMITS = JointLimits.from_config(CONFIG)
RC = load_random_config()
N = 24


@pytest.fixture(scope="module")
def check():
    return ReachabilityCheck(CONFIG)


@pytest.fixture(scope="module")
def drawn(check):
    return draw_scenes(RC, 5, N, CONFIG, check)


@pytest.fixture(scope="module")
def loaded(drawn, tmp_path_factory):
    path = tmp_path_factory.mktemp("random") / "scenes.yaml"
    path.write_text(scenes_text(drawn, 5))
    return load_scenarios(path, LIMITS.q_min, LIMITS.q_max)


def yaw_deg(R):
    return float(np.degrees(np.arctan2(R[1, 0], R[0, 0])))


def tilt_deg(sc):
    """The person's profile's angle from its nominal presentation: x_h down (HumV_RobH), z_h up (HumH_RobV)."""
    R = sc.human_profile.rotation
    axis, want = (R[:, 2], [0, 0, 1.0]) if sc.spec.robot_holds_vertical else (R[:, 0], [0, 0, -1.0])
    return float(np.degrees(np.arccos(np.clip(axis @ np.array(want), -1.0, 1.0))))


class TestDeterministic:
    def test_same_seed_same_file(self, drawn, check):
        """The same seed: the same text, byte for byte; the first scenes of a smaller N are the same scenes."""
        again = draw_scenes(RC, 5, N, CONFIG, check)
        assert scenes_text(again, 5) == scenes_text(drawn, 5)
        assert draw_scenes(RC, 5, 3, CONFIG, check) == drawn[:3]

    def test_other_seed_other_scenes(self, drawn, check):
        other = draw_scenes(RC, 6, 3, CONFIG, check)
        assert [e["robot_start"] for e in other] != [e["robot_start"] for e in drawn[:3]]
        assert [e["name"] for e in other] == ["rnd_s6_000", "rnd_s6_001", "rnd_s6_002"]


class TestWithinRanges:
    def test_round_trip(self, drawn, loaded):
        """The file is an experiments file: every entry loads, as drawn (group random)."""
        assert [s.name for s in loaded] == [e["name"] for e in drawn]
        for e, sc in zip(drawn, loaded):
            assert (sc.spec.task, sc.spec.assignment, sc.spec.hand, sc.spec.table_side, sc.group) == \
                (e["task"], e["assignment"], e["hand"], e["table_side"], "random")
            assert sc.seed == e["seed"]
            assert np.allclose(sc.robot_start, e["robot_start"])
            assert np.allclose(sc.human_profile.translation, e["human_profile"]["position"])

    def test_every_scene_within_the_documented_ranges(self, drawn, loaded):
        for e, sc in zip(drawn, loaded):
            s = sc.spec
            assert s.assignment in RC.assignments and s.task in RC.tasks and s.hand in RC.hands
            assert s.table_side in RC.table_sides[s.assignment]
            assert s.t_percentage in RC.t_percentage if s.task == "T" else s.t_percentage == 0.0
            q_nominal = np.array(RC.robot_start.postures[e["posture"]])
            assert np.all(np.abs(sc.robot_start - q_nominal) <= RC.robot_start.joint_offset_rad + 1e-4), sc.name
            lo = RC.layout(s.assignment, s.table_side, s.hand)
            rp, hp = RC.robot_profile, RC.human_profile
            assert np.all(np.abs(sc.robot_profile.translation[:2] - lo.robot) <= np.array(rp.offset_m) + 1e-4), sc.name
            assert sc.robot_profile.translation[2] == pytest.approx(CONFIG.profiles.robot.height / 2)
            assert np.allclose(sc.robot_profile.rotation[:, 2], [0, 0, 1], atol=1e-5)   # lying flat
            assert yaw_deg(sc.robot_profile.rotation) in rp.yaw_deg
            assert np.all(np.abs(sc.human_profile.translation - lo.human) <= np.array(hp.offset_m) + 1e-4), sc.name
            assert tilt_deg(sc) in hp.tilt_deg, (sc.name, tilt_deg(sc))

    def test_covers_the_workspace(self, check):
        """Over 60 scenes: both assignments, L and T, both hands, the three sides, the six postures."""
        es = draw_scenes(RC, 11, 60, CONFIG, check)
        assert {e["assignment"] for e in es} == {"HumV_RobH", "HumH_RobV"}
        assert {e["task"] for e in es} == {"L", "T"} and {e["hand"] for e in es} == {"right", "left"}
        assert {e["table_side"] for e in es} == {"front", "side", "angle"}
        assert {e["posture"] for e in es} == set(RC.robot_start.postures)
        assert len({e["t_percentage"] for e in es if e["task"] == "T"}) > 5


class TestReachable:
    def test_every_scene_of_the_file_passes(self, loaded, check):
        """As read back from the file (rounded): the start and every state's goal inside the margin,
        within reach, passing the goal check."""
        for sc in loaded:
            assert check.reason(sc) is None, sc.name

    def test_out_of_reach_is_refused(self, drawn, check):
        """The check can fail: the person's profile 1.5 m away, or a start at a joint limit."""
        far = {**drawn[0], "human_profile": {**drawn[0]["human_profile"], "position": [1.5, 0.0, 0.3]}}
        far.pop("posture"), far.pop("draws")
        assert check.reason(scenario_from_dict(far)) is not None
        stuck = {**far, "human_profile": drawn[0]["human_profile"], "robot_start": [2.89, *drawn[0]["robot_start"][1:]]}
        assert "joint margin" in check.reason(scenario_from_dict(stuck))

    def test_hard_motions_planned(self, loaded, check):
        """The motion planner finds a way for every straight way of the drawn scenes that fails the check."""
        for sc in loaded[:12]:
            assert check.unplanned(check.motions.motions(sc)) is None, sc.name

    def test_unreachable_ranges_are_an_error(self, check):
        """Ranges with no reachable scene end in a clear error, not a smaller set."""
        data = RC.model_dump()
        data["max_draws"] = 3
        data["layouts"] = [{**lo, "human": [1.6, 0.0, 0.3]} for lo in data["layouts"]]
        with pytest.raises(RandomScenesError, match="no reachable scene in 3 draws"):
            draw_scenes(RandomScenesConfig.model_validate(data), 1, 1, CONFIG, check)


class TestConfigFile:
    def test_unknown_key_and_bad_range(self, tmp_path):
        text = (ROOT / "config" / "random_scenes.yaml").read_text()
        (tmp_path / "a.yaml").write_text(text.replace("  max_draws:", "  max_drawz:"))
        with pytest.raises(ConfigError, match="max_drawz"):
            load_random_config(tmp_path / "a.yaml")
        (tmp_path / "b.yaml").write_text(text.replace("tilt_deg: [0.0, 15.0]", "tilt_deg: [15.0, 0.0]"))
        with pytest.raises(ConfigError, match="tilt_deg"):
            load_random_config(tmp_path / "b.yaml")

    def test_a_missing_layout_is_refused(self, tmp_path):
        data = yaml.safe_load((ROOT / "config" / "random_scenes.yaml").read_text())
        data["random_scenes"]["layouts"] = [lo for lo in data["random_scenes"]["layouts"] if lo["table_side"] != "angle"]
        (tmp_path / "c.yaml").write_text(yaml.safe_dump(data))
        with pytest.raises(ConfigError, match="none for HumH_RobV, angle"):
            load_random_config(tmp_path / "c.yaml")


def metrics(name, success=True, state="DONE", duration=10.0, rmse=0.001, force=5.0, violations=0, alert=""):
    return ExperimentMetrics(name, success, state, duration, rmse, 0.001, 1.0, 0.5, 0.1, force, violations,
                             extra={"profile": "realistic", "final_alert": alert})


class TestResume:
    def test_merge_and_done(self, tmp_path):
        """A new row is added in the scenes' order, the old ones kept as they were; done_names finds them."""
        path = tmp_path / "metrics.csv"
        order = ["rnd_s1_000", "rnd_s1_001", "rnd_s1_002"]
        random_results.write_merged_csv(path, [], [metrics("rnd_s1_002", duration=7.0)], order)
        old = random_results.read_csv_rows(path)
        random_results.write_merged_csv(path, old, [metrics("rnd_s1_000", False, "SAFE_HOLD", alert="warning: x")], order)
        rows = random_results.read_csv_rows(path)
        assert [r["name"] for r in rows] == ["rnd_s1_000", "rnd_s1_002"]
        assert list(rows[0])[:len(CSV_COLUMNS)] == list(CSV_COLUMNS)
        assert rows[1]["duration_s"] == "7.0" and rows[0]["final_alert"] == "warning: x"
        assert random_results.done_names(path, order) == {"rnd_s1_000", "rnd_s1_002"}

    def test_commit_per_row(self, tmp_path, drawn):
        """A sweep resumed at another commit names each row's commit; a row evaluated again keeps its
        own; the report counts the scenes per commit."""
        d = tmp_path / "random"
        order = ["rnd_s1_000", "rnd_s1_001"]
        random_results.write_merged_csv(d / "metrics.csv", [], [metrics("rnd_s1_000")], order, "aaa1111")
        old = random_results.read_csv_rows(d / "metrics.csv")
        random_results.write_merged_csv(d / "metrics.csv", old, [metrics("rnd_s1_001")], order, "bbb2222")
        old = random_results.read_csv_rows(d / "metrics.csv")
        assert [r["commit"] for r in old] == ["aaa1111", "bbb2222"]
        random_results.write_merged_csv(d / "metrics.csv", old, [metrics("rnd_s1_000", duration=9.0)], order)
        rows = random_results.read_csv_rows(d / "metrics.csv")
        assert [r["commit"] for r in rows] == ["aaa1111", "bbb2222"] and rows[0]["duration_s"] == "9.0"
        (d / "scenes.yaml").write_text(scenes_text(drawn[:2], 5))
        assert "| scenes run per commit (a resumed sweep) | aaa1111: 1, bbb2222: 1 |" in random_results.section(d)

    def test_other_scenes_under_the_same_names_refused(self, tmp_path, drawn, check):
        (tmp_path / "scenes.yaml").write_text(scenes_text(drawn[:2], 5))
        random_results.check_scenes(tmp_path / "scenes.yaml", scenes_text(drawn, 5))   # a larger N: fine
        renamed = [{**e, "name": d["name"]} for e, d in zip(draw_scenes(RC, 6, 2, CONFIG, check), drawn)]
        with pytest.raises(random_results.SweepError, match="drawn otherwise"):
            random_results.check_scenes(tmp_path / "scenes.yaml", scenes_text(renamed, 5))

    def test_script_refuses_another_seed(self, tmp_path):
        """run_experiments --random into a directory of another seed's scenes of the same names: exit code 2."""
        out = tmp_path / "out"
        out.mkdir()
        other = yaml.safe_load(scenes_text(draw_scenes(RC, 9, 1, CONFIG), 9))
        other["experiments"][0]["name"] = "rnd_s1_000"
        (out / "scenes.yaml").write_text(yaml.safe_dump(other))
        r = subprocess.run([sys.executable, str(SCRIPT), "--random", "1", "--seed", "1", "--out", str(out)],
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 2 and "drawn otherwise" in r.stderr, r.stdout + r.stderr

    @pytest.mark.skipif(shutil.which("roslaunch") is None, reason="roslaunch not on PATH (source env.sh)")
    def test_script_skips_the_scenes_done(self, tmp_path):
        """Through a launch with the contract's arguments: of two scenes, the one with a row already is
        not run again, its row stays as it was, the other's is added."""
        out = tmp_path / "out"
        random_results.write_merged_csv(out / "metrics.csv", [], [metrics("rnd_s1_000", duration=3.25)], ["rnd_s1_000"])
        r = subprocess.run([sys.executable, str(SCRIPT), "--random", "2", "--seed", "1", "--out", str(out),
                            "--launch", str(FIXTURE)], capture_output=True, text=True, timeout=240)
        assert "resuming: 1 of 2 scenes already" in r.stdout, r.stdout + r.stderr
        assert "[1/1] rnd_s1_001" in r.stdout and "rnd_s1_000:" not in r.stdout
        with open(out / "metrics.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        assert [x["name"] for x in rows] == ["rnd_s1_000", "rnd_s1_001"]
        assert rows[0]["duration_s"] == "3.25" and rows[1]["final_state"] == "NO_DATA"
        assert (out / "scenes.yaml").read_text() == scenes_text(draw_scenes(RC, 1, 2, CONFIG), 1)


class TestReport:
    def test_counts(self):
        """Success rate, causes counted, violations, the largest force, p50 / p90 / max of the successes."""
        rows = [{"name": f"r{i}", "success": "true", "final_state": "DONE", "duration_s": str(10.0 + i),
                 "ee_rmse_m": str(0.001 * (i + 1)), "max_contact_force_n": str(5.0 + i), "limit_violations": "0",
                 "final_alert": "", "tau_j_over_limit": str(i % 2), "duration_settled": "true" if i else "false"}
                for i in range(10)]
        rows += [{"name": "f1", "success": "false", "final_state": "SAFE_HOLD", "duration_s": "nan", "ee_rmse_m": "nan",
                  "max_contact_force_n": "150.5", "limit_violations": "2", "final_alert": "warning: hand"},
                 {"name": "f2", "success": "false", "final_state": "SAFE_HOLD", "duration_s": "40", "ee_rmse_m": "0.1",
                  "max_contact_force_n": "nan", "limit_violations": "1", "final_alert": "warning: hand"},
                 {"name": "f3", "success": "false", "final_state": "ERROR", "duration_s": "nan", "ee_rmse_m": "nan",
                  "max_contact_force_n": "1", "limit_violations": "nan", "final_alert": ""}]
        s = random_results.summarize(rows, 20)
        assert (s.planned, s.run, s.succeeded) == (20, 13, 10)
        assert s.causes == [("SAFE_HOLD — warning: hand", ["f1", "f2"]), ("ERROR — no alert", ["f3"])]
        assert (s.limit_violations, s.violating_runs) == (3, 2)
        assert s.max_contact_n == 150.5
        assert (s.tau_j_over_limit, s.unsettled) == (5, 1)
        assert s.duration_s == pytest.approx((14.5, 18.1, 19.0))
        assert s.ee_rmse_mm == pytest.approx((5.5, 9.1, 10.0))

    def test_section(self, tmp_path, drawn):
        """Without a sweep the section says so; with one, its figures."""
        assert "No randomized sweep" in random_results.section(tmp_path / "random")
        d = tmp_path / "random"
        d.mkdir()
        (d / "scenes.yaml").write_text(scenes_text(drawn[:4], 5))
        random_results.write_merged_csv(d / "metrics.csv", [], [metrics("a"), metrics("b", False, "ERROR", alert="error: x | y")],
                                        ["a", "b"])
        text = random_results.section(d)
        assert "| scenes run of the scenes drawn | 2 of 4 |" in text and "| succeeded | 1 of 2 (50 %) |" in text
        assert "| ERROR — error: x / y | 1 | b |" in text and "provenance not recorded" in text
