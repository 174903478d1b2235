"""Named starts (study ``starts``): every job is solved from each start, a start that repeats an
earlier solve is skipped, every optimum's objective and outcomes are recorded, the best is kept; bad
start lists are refused with their line."""

import json

import pytest
from typer.testing import CliRunner

from gaitstudy.cli import app
from gaitstudy.runner.plan import load_plan
from gaitstudy.runner.run import run_plan

STUDY = """\
name: starts
task: pendulum_swingup
options: {nodes: 40, episodes: 10, duration_s: 10.0, scheme: midpoint}
factors:
  - name: sigma
    path: sigma
    values: [0.0, 0.5]
    chain: true
starts:
  - {name: warm}
  - {name: swing, cold: true}
  - {name: random, cold: true, options: {initial_guess: random}}
"""


def summaries(root):
    found = {}
    for path in (root / "jobs").glob("*/summary.json"):
        summary = json.loads(path.read_text())
        found[summary["condition"]] = summary
    return found


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("starts")
    (tmp / "study.yaml").write_text(STUDY)
    plan = load_plan(tmp / "study.yaml", tmp / "out")
    counts = run_plan(plan)
    assert counts.succeeded == 2
    return plan, summaries(plan.root)


def test_a_job_without_a_guess_job_skips_the_cold_start_that_is_its_warm_one(solved):
    first = solved[1]["0"]
    assert [a["label"] for a in first["attempts"]] == ["warm", "random"]
    assert first["skipped_starts"] == [{"label": "swing", "same_as": "warm"}]


def test_every_start_is_recorded_with_its_outcomes_and_the_best_is_kept(solved):
    second = solved[1]["0.5"]
    attempts = second["attempts"]
    assert [a["label"] for a in attempts] == ["warm", "swing", "random"] and second["skipped_starts"] == []
    ok = [a for a in attempts if a["success"]]
    assert ok and all(a["outcomes"] for a in ok)
    best = min(ok, key=lambda a: a["objective"])
    assert second["objective"] == best["objective"] and attempts[second["chosen_attempt"]] is not None
    assert attempts[second["chosen_attempt"]]["label"] == best["label"]
    objectives = [a["objective"] for a in ok]
    assert second["start_spread"]["objective"] == pytest.approx(max(objectives) - min(objectives))
    name = next(iter(best["outcomes"]))
    values = [a["outcomes"][name] for a in ok]
    assert second["start_spread"][name] == pytest.approx(max(values) - min(values))


def test_the_starts_are_part_of_the_job_ids(solved, tmp_path):
    plan, _ = solved
    (tmp_path / "plain.yaml").write_text(STUDY.split("starts:")[0])
    plain = load_plan(tmp_path / "plain.yaml", tmp_path / "out")
    assert all("starts" not in job.spec for job in plain.jobs)
    assert {j.id for j in plain.jobs}.isdisjoint({j.id for j in plan.jobs})


@pytest.mark.parametrize("change, line, message", [
    ("  - {name: warm, cold: true}\n", 13, "starts.3.name: start name 'warm' is also starts.0"),
    ("multistart: {count: 2}\n", 10, "starts: give either 'starts' or 'multistart'"),
    ("  - {name: coarse, options: {nodes: 2}}\n", 13, "nodes"),
])
def test_bad_starts_exit_2_naming_field_and_line(tmp_path, change, line, message):
    path = tmp_path / "study.yaml"
    path.write_text(STUDY + change)
    result = CliRunner().invoke(app, ["validate", str(path)])
    assert result.exit_code == 2, result.output
    assert f"{path}:{line}:" in result.output and message in result.output, result.output
