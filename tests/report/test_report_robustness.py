"""The report's robustness section on a constructed study with two starts: where one condition's
optimum depends on the start its post-hoc decision is marked non-robust, the others stay robust."""

import json

import pandas as pd
from synthetic import make_study

from gaitstudy.report.document import write_report
from gaitstudy.report.results import load_study
from gaitstudy.report.robustness import robustness, start_values
from gaitstudy.report.tables import NOT_ROBUST, hypothesis_tests, select

SUBJECTS = (0, 1, 2, 3, 4)
OUTCOME = "peak_jcf_hip_l_bw"
STARTS = [{"name": "warm", "options": {}, "cold": False},
          {"name": "cold", "options": {"start": {"guess": "winter"}}, "cold": True}]


def with_starts(study, start_dependent: str | None) -> None:
    """Give every job the two starts: 'warm' found the stored optimum; 'cold' the same, except in
    condition ``start_dependent``, where it found the REF job's hip contact force (the effect vanishes).
    One REF job lists 'cold' as skipped (the same solve as 'warm')."""
    for (s, condition), job_id in study.ids.items():
        folder = study.path / "jobs" / job_id
        spec = json.loads((folder / "spec.json").read_text())
        summary = json.loads((folder / "summary.json").read_text())
        ref = json.loads((study.path / "jobs" / study.ids[(s, "TTA/REF")] / "summary.json").read_text())
        cold = dict(summary["outcomes"])
        if condition == start_dependent:
            cold[OUTCOME] = ref["outcomes"][OUTCOME] + 0.001 * (s - 2)
        attempts = [{"label": "warm", "success": True, "objective": summary["objective"],
                     "outcomes": summary["outcomes"]}]
        skipped = []
        if (s, condition) == (0, "TTA/REF"):
            skipped = [{"label": "cold", "same_as": "warm"}]
        else:
            attempts.append({"label": "cold", "success": True, "objective": summary["objective"] + 0.01,
                             "outcomes": cold})
        spec["starts"], summary["attempts"], summary["skipped_starts"] = STARTS, attempts, skipped
        (folder / "spec.json").write_text(json.dumps(spec))
        (folder / "summary.json").write_text(json.dumps(summary))


def analysed(study):
    results = load_study(study.path)
    analysis = select(results, [OUTCOME])
    return results, analysis, hypothesis_tests(analysis)


def test_a_start_dependent_decision_is_not_robust_and_marked_in_table_iv(tmp_path):
    study = make_study(tmp_path, subjects=SUBJECTS, failed=(), missing=())
    with_starts(study, "TTA/FLE1")
    robust = robustness(*analysed(study))
    rows = robust.decisions.set_index(["test", "condition"])
    assert robust.starts == ["warm", "cold"]
    assert rows.loc[("posthoc", "TTA/FLE1"), "decision"] and not rows.loc[("posthoc", "TTA/FLE1"), "cold"]
    assert not rows.loc[("posthoc", "TTA/FLE1"), "robust"] and rows.loc[("posthoc", "TTA/FLE1"), "agreement"] == 0.5
    assert rows.loc[("posthoc", "TTA/EXT1"), "robust"] and rows.loc[("anova", ""), "robust"]
    assert robust.not_robust == {("posthoc", OUTCOME, "TTA/FLE1")}
    spread = robust.spread.set_index("outcome").loc[OUTCOME]
    assert spread["jobs"] == 15 and spread["start_spread_max"] > 0.25  # FLE1's 0.3 BW moved
    text = write_report(study.path, outcomes=[OUTCOME]).read_text()
    assert "## Robustness across starts" in text and "2 of 3 decisions are robust" in text
    table_iv = (study.path / "report" / "tables" / "table_iv.md").read_text()
    header, row = [line for line in table_iv.splitlines() if line.startswith("| ") and "---" not in line][:2]
    marked = [h.strip() for h, cell in zip(header.split("|"), row.split("|")) if NOT_ROBUST in cell]
    assert marked == ["TTA/FLE1"]
    decisions = pd.read_csv(study.path / "report" / "tables" / "robustness_decisions.csv")
    assert list(decisions["robust"]) == [True, False, True]


def test_start_independent_decisions_are_all_robust(tmp_path):
    study = make_study(tmp_path, subjects=SUBJECTS, failed=(), missing=())
    with_starts(study, None)
    robust = robustness(*analysed(study))
    assert robust.decisions["robust"].all() and not robust.not_robust


def test_a_skipped_start_takes_the_values_of_the_start_it_repeats(tmp_path):
    study = make_study(tmp_path, subjects=SUBJECTS, failed=(), missing=())
    with_starts(study, None)
    results = load_study(study.path)
    summary = results.summaries[study.ids[(0, "TTA/REF")]]
    assert start_values(summary, "cold", [OUTCOME]) == start_values(summary, "warm", [OUTCOME])
    assert start_values(summary, "nope", [OUTCOME]) is None


def test_a_study_without_starts_has_no_robustness_section(tmp_path):
    study = make_study(tmp_path, subjects=SUBJECTS, failed=(), missing=())
    assert robustness(*analysed(study)) is None
    assert "## Robustness across starts" not in write_report(study.path).read_text()
