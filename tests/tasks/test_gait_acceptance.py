"""``accept:`` of the gait task: a solve IPOPT calls optimal that misses a criterion is a failed result
('rejected: <criterion>', with value, limit and signal), so the study's retry changes run next and the
report counts it; the criteria are checked against an independent computation from the stored
trajectory."""

import numpy as np
import pytest

from gaitstudy.ocp.solution import Solution
from gaitstudy.ocp.tracking import winter_data
from gaitstudy.outcomes import tracked_signals
from gaitstudy.runner.job import run_job
from gaitstudy.runner.plan import load_plan

STUDY = """\
name: accepting
task: gait
options:
  problem: {nodes: 16, weights: {tracking: 1, effort: 10}}
  start: {guess: winter, speeds: []}
subjects: {explicit: [{height_m: 1.8, mass_kg: 75}]}
factors:
  - name: check
    levels:
      - {name: SD, options: {accept: {min_within_sd: 1.0}}}
      - {name: OBJ, options: {accept: {max_objective: 0.0}}}
retry: [{accept: {min_within_sd: null, max_objective: null}}]
"""


@pytest.fixture(scope="module")
def jobs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("accept")
    (folder / "s.yaml").write_text(STUDY)
    out = {}
    for job in load_plan(folder / "s.yaml", folder / "out").jobs:
        summary, trajectory = run_job(job.spec, None)
        (folder / f"{job.condition}.npz").write_bytes(trajectory)
        out[job.condition] = summary, Solution.load(folder / f"{job.condition}.npz")
    return out


def test_a_rejected_solve_is_retried_and_every_attempt_is_recorded(jobs):
    for condition, criterion in (("SD", "min_within_sd"), ("OBJ", "max_objective")):
        summary, _ = jobs[condition]
        first, retry = summary["attempts"]
        assert first["status"] == f"rejected: {criterion}" and first["success"] is False
        assert first["detail"][0]["chain"][-1]["status"] == "Solve_Succeeded"  # IPOPT's own verdict is kept
        assert first["detail"][0]["rejected"]["criterion"] == criterion
        assert retry["label"] == "retry 1" and retry["status"] == "Solve_Succeeded"
        assert "rejected" not in retry["detail"][0]
        assert summary["success"] is True and summary["chosen_attempt"] == 1 and summary["outcomes"]


def test_the_rejection_record_matches_the_solution(jobs):
    summary, sol = jobs["SD"]
    record = summary["attempts"][0]["detail"][0]["rejected"]
    data = winter_data(sol.phases)  # same start, same deterministic solve: the retry's trajectory
    fraction = (np.abs(tracked_signals(sol) - data.mean.T) <= data.sd.T).mean(axis=1)
    assert record["value"] == pytest.approx(fraction.min()) and record["value"] < 1.0
    assert record["limit"] == 1.0
    assert summary["outcomes"][f"within_sd_{record['signal']}"] == pytest.approx(fraction.min())
    objective = jobs["OBJ"][0]["attempts"][0]["detail"][0]["rejected"]
    assert objective["value"] == pytest.approx(jobs["OBJ"][0]["objective"]) and objective["value"] > 0


def test_without_a_retry_the_job_fails_with_the_rejection_as_status(tmp_path):
    study = tmp_path / "s.yaml"
    study.write_text(STUDY.replace("retry: [{accept: {min_within_sd: null, max_objective: null}}]\n", ""))
    job = next(j for j in load_plan(study, tmp_path / "out").jobs if j.condition == "SD")
    summary, trajectory = run_job(job.spec, None)
    assert summary["status"] == "rejected: min_within_sd" and summary["success"] is False
    assert summary["outcomes"] == {} and trajectory[:2] == b"PK"  # kept for inspection
