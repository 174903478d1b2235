"""gaitstudy report RUN --against OTHER on two runs of a constructed study: the jobs that landed in
another optimum and the decision that flips with them are found, and nothing else is."""

import json

import numpy as np
import pandas as pd
from synthetic import make_study
from typer.testing import CliRunner

from gaitstudy.cli import app
from gaitstudy.report.against import against, differing_jobs
from gaitstudy.report.results import load_study
from gaitstudy.report.tables import select

SUBJECTS = (0, 1, 2, 3, 4)
OUTCOME = "peak_jcf_hip_l_bw"


def runs(tmp_path):
    """Two identical runs of one study (every job solved)."""
    return [make_study(tmp_path / tag, subjects=SUBJECTS, failed=(), missing=()) for tag in ("run", "other")]


def land_fle1_in_another_optimum(study) -> None:
    """In ``study``, every TTA/FLE1 job's hip contact force becomes its REF value (+-0.01 BW) and its
    objective grows by 0.01: the FLE1 - REF post-hoc difference (0.3 BW in the other run) vanishes."""
    table = pd.read_csv(study.path / "summary.csv")
    rng = np.random.default_rng(3)
    for s in SUBJECTS:
        ref = json.loads((study.path / "jobs" / study.ids[(s, "TTA/REF")] / "summary.json").read_text())
        job_id = study.ids[(s, "TTA/FLE1")]
        path = study.path / "jobs" / job_id / "summary.json"
        summary = json.loads(path.read_text())
        summary["outcomes"][OUTCOME] = ref["outcomes"][OUTCOME] + 0.01 * rng.standard_normal()
        summary["objective"] += 0.01
        path.write_text(json.dumps(summary))
        row = table["job_id"] == job_id
        table.loc[row, OUTCOME] = summary["outcomes"][OUTCOME]
        table.loc[row, "objective"] = summary["objective"]
    table.to_csv(study.path / "summary.csv", index=False)


def test_the_jobs_in_another_optimum_and_the_flipped_decision_are_listed(tmp_path):
    run, other = runs(tmp_path)
    land_fle1_in_another_optimum(other)
    result = CliRunner().invoke(app, ["report", str(run.path), "--against", str(other.path),
                                      "--outcome", OUTCOME])
    assert result.exit_code == 0, result.output
    assert f"posthoc {OUTCOME} TTA/FLE1: True -> False" in result.output
    assert "5 job(s) differ; 1 of 3 decisions flip" in result.output
    tables = run.path / "report" / "tables"
    jobs = pd.read_csv(tables / "against_jobs.csv")
    assert set(jobs["condition"]) == {"TTA/FLE1"} and sorted(jobs["subject"]) == list(SUBJECTS)
    assert np.allclose(jobs["difference"], 0.01)
    decisions = pd.read_csv(tables / "against_decisions.csv")
    flipped = decisions[decisions["flipped"]]
    assert list(zip(flipped["test"], flipped["condition"])) == [("posthoc", "TTA/FLE1")]
    assert "## Against" in (run.path / "report" / "report.md").read_text()


def test_two_equal_runs_differ_in_nothing(tmp_path):
    run, other = runs(tmp_path)
    analysis = select(load_study(run.path))
    compared = against(load_study(run.path), analysis, load_study(other.path))
    assert compared.matched == 15 and compared.jobs.empty and compared.flips.empty
    assert len(compared.decisions) == len(analysis.outcomes) * 3  # ANOVA + two post-hoc each


def test_a_failed_or_missing_job_is_listed_and_a_tiny_difference_is_not(tmp_path):
    run = make_study(tmp_path / "run", subjects=SUBJECTS, failed=(), missing=())
    other = make_study(tmp_path / "other", subjects=SUBJECTS, failed=((1, "EXT1"),), missing=((2, "REF"),))
    jobs, matched = differing_jobs(load_study(run.path), load_study(other.path), [OUTCOME])
    states = {(r.condition, r.subject): (r.state, r.state_other) for r in jobs.itertuples()}
    assert states == {("TTA/EXT1", 1): ("ok", "failed"), ("TTA/REF", 2): ("ok", "missing")}
    jobs, _ = differing_jobs(load_study(run.path), load_study(run.path), [OUTCOME], objective_rtol=0.0)
    assert jobs.empty


def test_a_run_of_another_study_is_refused_with_exit_2(tmp_path):
    run = make_study(tmp_path / "run", subjects=SUBJECTS, failed=(), missing=())
    other = make_study(tmp_path / "other", name="pareto", subjects=SUBJECTS, failed=(), missing=())
    result = CliRunner().invoke(app, ["report", str(run.path), "--against", str(other.path)])
    assert result.exit_code == 2 and "not of 'alignment'" in result.output
    assert not (run.path / "report").exists()
