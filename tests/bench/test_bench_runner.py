"""The bounds of ``gaitstudy bench runner`` (gaitstudy.bench.runner)."""

import yaml

from gaitstudy.bench.runner import independent_study, least_makespan
from gaitstudy.runner.plan import load_plan


def test_least_makespan_tries_every_split_over_two_workers():
    assert least_makespan([3.0]) == 3.0
    assert least_makespan([3.9, 2.4, 3.1, 3.1]) == 6.3  # 3.9 + 2.4 against 3.1 + 3.1 (6.2)
    assert least_makespan([5.0, 4.0, 3.0, 3.0, 3.0]) == 9.0  # longest first to the less loaded: 10
    assert least_makespan([1.0] * 12) == 6.0


def test_independent_studies_have_one_job_per_subject(tmp_path):
    for count in (4, 12):
        path = independent_study(tmp_path, count)
        heights = [s["height_m"] for s in yaml.safe_load(path.read_text())["subjects"]["explicit"]]
        assert heights == [round(1.78 + 0.01 * k, 2) for k in range(count)]
        plan = load_plan(path, tmp_path / "out")
        assert len(plan.jobs) == count and all(j.guess is None for j in plan.jobs)
