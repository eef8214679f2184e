"""evaluation/provenance.py: the commit a measurement names."""

import subprocess

from hri_assembly_task.evaluation import provenance


def _git(d, *args):
    subprocess.run(["git", "-C", str(d), *args], check=True, capture_output=True)


def test_commit_is_dirty_for_code_not_for_results(tmp_path):
    """A checkout whose results/ a run rewrites is not dirty; one with a changed source file is; outside a
    checkout: unknown."""
    d = tmp_path / "repo"
    (d / "results").mkdir(parents=True)
    (d / "src.py").write_text("x = 1\n")
    (d / "results" / "metrics.csv").write_text("name\n")
    _git(d, "init", "-q")
    _git(d, "add", ".")
    _git(d, "-c", "user.email=t@t", "-c", "user.name=t", "commit", "-q", "-m", "c")
    clean = provenance.commit(d)
    assert clean and not clean.endswith("-dirty") and clean != "unknown"
    (d / "results" / "metrics.csv").write_text("name\nexp1\n")
    assert provenance.commit(d) == clean
    (d / "src.py").write_text("x = 2\n")
    assert provenance.commit(d) == clean + "-dirty"
    assert provenance.commit(tmp_path / "nowhere") == "unknown"
