"""Failed solves are results: recorded with their status, dependants follow on_guess_failure, the study
completes and the command exits with 1; a crash inside a task is a failed result too."""

import json
import textwrap

import pandas as pd
from typer.testing import CliRunner

from gaitstudy.cli import app
from gaitstudy.runner.job import run_job
from gaitstudy.runner.plan import load_plan

STUDY = """\
name: failing
task: gait
options:
  solver: {max_iter: 2}
  problem: {nodes: 16, weights: {tracking: 1, effort: 10}}
  start: {guess: winter, speeds: []}
subjects: {explicit: [{height_m: 1.8, mass_kg: 75}]}
factors:
  - name: model
    levels:
      - name: ABLE
      - name: TTA
        options: {model: {prosthesis: {side: right}}}
        guess: ABLE
on_guess_failure: {policy}
"""


def run_cli(tmp_path, policy):
    study = tmp_path / f"{policy}.yaml"
    study.write_text(STUDY.replace("{policy}", policy))
    result = CliRunner().invoke(app, ["run", str(study), "--out", str(tmp_path / "out")])
    return result, pd.read_csv(tmp_path / "out" / "failing" / "summary.csv")


def test_failed_guess_skips_dependants(tmp_path):
    result, summary = run_cli(tmp_path, "skip")
    assert result.exit_code == 1, result.output
    assert list(summary.condition) == ["ABLE", "TTA"]
    assert summary.status[0] == "Maximum_Iterations_Exceeded" and not summary.success[0]
    assert summary.status[1].startswith("skipped: guess job") and not summary.success[1]
    assert "0 solved, 1 failed, 1 skipped" in result.output
    log = (tmp_path / "out" / "failing" / "log.txt").read_text().splitlines()
    assert len(log) == 2 and "skipped" in log[1]


def test_failed_guess_falls_back_to_own_start(tmp_path):
    result, summary = run_cli(tmp_path, "fallback")
    assert result.exit_code == 1
    assert list(summary.status) == ["Maximum_Iterations_Exceeded"] * 2
    tta = json.loads((tmp_path / "out" / "failing" / "jobs" / summary.job_id[1] / "summary.json").read_text())
    assert tta["guess"]["used"] is False and "fallback" in tta["guess"]["note"]
    assert tta["attempts"][0]["detail"][0]["start"].startswith("winter")


def test_retry_policy_records_every_attempt(tmp_path):
    study = tmp_path / "retry.yaml"
    study.write_text(STUDY.replace("{policy}", "skip").replace("      - name: TTA\n        options: {model: {prosthesis: {side: right}}}\n        guess: ABLE\n", "")
                     + "retry: [{solver: {max_iter: 3}}, {solver: {max_iter: 4}}]\n")
    plan = load_plan(study, tmp_path / "out")
    summary, trajectory = run_job(plan.jobs[0].spec, None)
    assert [a["label"] for a in summary["attempts"]] == ["start", "retry 1", "retry 2"]
    assert [a["iterations"] for a in summary["attempts"]] == [2, 3, 4]
    assert summary["iterations"] == 9 and summary["chosen_attempt"] == 2 and not summary["success"]
    assert trajectory[:2] == b"PK"  # the last iterate is kept for inspection (npz = zip)


def test_a_retry_that_repeats_an_earlier_solve_is_skipped(tmp_path):
    """retry 1 equals the start; retry 3 differs from retry 2 only in start, which the TTA job, warm-started
    from its guess job, does not read: both are listed as skipped, not solved again."""
    study = tmp_path / "retry.yaml"
    study.write_text(STUDY.replace("{policy}", "skip") + "retry: [{solver: {max_iter: 2}}, {solver: {max_iter: 3}},\n"
                     "        {solver: {max_iter: 3}, start: {guess: standing}}]\n")
    able, tta = load_plan(study, tmp_path / "out").jobs
    able_summary, trajectory = run_job(able.spec, None)
    assert [a["label"] for a in able_summary["attempts"]] == ["start", "retry 2", "retry 3"]
    assert able_summary["attempts"][2]["detail"][0]["start"].startswith("standing")
    assert able_summary["skipped_retries"] == [{"label": "retry 1", "same_as": "start"}]
    tta_summary, _ = run_job(tta.spec, trajectory)
    assert [a["label"] for a in tta_summary["attempts"]] == ["start", "retry 2"]
    assert tta_summary["skipped_retries"] == [{"label": "retry 1", "same_as": "start"},
                                              {"label": "retry 3", "same_as": "retry 2"}]
    assert tta_summary["iterations"] == 2 + 3 and tta_summary["chosen_attempt"] == 1


def test_crash_inside_a_task_is_a_failed_result(tmp_path):
    study = tmp_path / "s.yaml"
    study.write_text(STUDY.replace("{policy}", "skip"))
    spec = load_plan(study, tmp_path).jobs[1].spec
    summary, trajectory = run_job(spec, b"this is not a trajectory file")
    assert summary["success"] is False and summary["status"].startswith("error: ")
    assert trajectory is None


def test_dry_run_writes_nothing(tmp_path):
    study = tmp_path / "s.yaml"
    study.write_text(STUDY.replace("{policy}", "skip"))
    result = CliRunner().invoke(app, ["run", str(study), "--out", str(tmp_path / "out"), "--dry-run"])
    assert result.exit_code == 0 and "pending" in result.output and "2 jobs" in result.output
    assert not (tmp_path / "out").exists()


def test_bad_study_exits_2_and_writes_nothing(tmp_path):
    study = tmp_path / "s.yaml"
    study.write_text(textwrap.dedent(STUDY.replace("{policy}", "skip")).replace("nodes: 16", "nodes: 1"))
    result = CliRunner().invoke(app, ["run", str(study), "--out", str(tmp_path / "out")])
    assert result.exit_code == 2
    assert "s.yaml:5: options.problem.nodes: Input should be greater than or equal to 4" in result.output
    assert not (tmp_path / "out").exists()


def test_a_dead_worker_is_a_failed_job_and_the_study_goes_on(tmp_path):
    from concurrent.futures.process import BrokenProcessPool

    from gaitstudy.runner.backends import SerialBackend
    from gaitstudy.runner.run import run_plan

    class DiesOnFirstJob(SerialBackend):
        died = False

        def wait_one(self, futures):
            future = next(iter(futures))
            if not self.died:
                self.died = True
                future.set_exception(BrokenProcessPool("worker killed by signal 9"))
                return future
            return super().wait_one(futures)

    study = tmp_path / "s.yaml"
    study.write_text(STUDY.replace("{policy}", "fallback"))
    plan = load_plan(study, tmp_path / "out")
    counts = run_plan(plan, executor=DiesOnFirstJob())
    assert counts.failed == 2 and counts.finished == 2
    table = pd.read_csv(plan.root / "summary.csv")
    assert table.status[0] == "error: worker failed: BrokenProcessPool: worker killed by signal 9"
    assert table.status[1] == "Maximum_Iterations_Exceeded"
