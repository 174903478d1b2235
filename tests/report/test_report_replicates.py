"""The termination table (Table VIII analogue) and the report of a study with replicates: replicates
described per cell, the analysis on the best successful replicate of each cell (never on replicates)."""

from __future__ import annotations

import pandas as pd
import pytest
from synthetic import make_replicated_study

from gaitstudy.report import tables
from gaitstudy.report.document import write_report
from gaitstudy.report.results import load_study

OK, ACCEPTABLE = "Solve_Succeeded", "Solved_To_Acceptable_Level"
MAXITER, RESTORATION = "Maximum_Iterations_Exceeded", "Restoration_Failed"
RESULTS = {
    (0, "effort", 1): (OK, 1.0), (0, "effort", 2): (OK, 1.005), (0, "effort", 3): (OK, 1.3),
    (0, "effort", 4): (OK, 1.02),
    (1, "effort", 1): (OK, 2.0), (1, "effort", 2): (MAXITER, 5.0), (1, "effort", 3): (OK, 2.01),
    (1, "effort", 4): (None, None),
    (0, "umberger", 1): (MAXITER, 9.0), (0, "umberger", 2): (RESTORATION, 8.0), (0, "umberger", 3): (ACCEPTABLE, 3.0),
    (0, "umberger", 4): (OK, 3.02),
    (1, "umberger", 1): (MAXITER, 7.0), (1, "umberger", 2): (MAXITER, 6.0), (1, "umberger", 3): (MAXITER, 6.5),
    (1, "umberger", 4): (OK, 4.5),
}
BEST = {(0, "effort"): 1, (1, "effort"): 1, (0, "umberger"): 3, (1, "umberger"): 4}


@pytest.fixture()
def replicated(tmp_path):
    return make_replicated_study(tmp_path, RESULTS)


def test_termination_table_counts_status_per_condition(replicated):
    table = tables.termination_table(load_study(replicated.path)).set_index("status")
    assert list(table.columns) == ["effort", "umberger", "total"]
    truth = replicated.truth.dropna(subset=["status"])
    expected = pd.crosstab(truth["status"], truth["condition"])
    assert sorted(table.index) == sorted(expected.index) == sorted({OK, ACCEPTABLE, MAXITER, RESTORATION})
    for status in expected.index:
        for condition in ("effort", "umberger"):
            assert table.at[status, condition] == expected.at[status, condition]
    assert table.loc[OK].tolist() == [6, 2, 8]
    assert table.loc[MAXITER].tolist() == [1, 4, 5]
    assert table["total"].sum() == 15  # the missing job is not counted


def test_termination_table_names_the_retry_a_status_comes_from(tmp_path):
    results = {(0, "umberger", 1): (OK, 3.0), (0, "umberger", 2): (OK, 3.1), (0, "umberger", 3): (MAXITER, 9.0),
               (0, "umberger", 4): (OK, 3.2)}
    retried = {(0, "umberger", 2): MAXITER, (0, "umberger", 3): MAXITER}
    table = tables.termination_table(load_study(make_replicated_study(tmp_path, results, retried=retried).path))
    counts = dict(zip(table["status"], table["umberger"]))
    assert counts == {OK: 2, f"{OK} (retry 1)": 1, f"{MAXITER} (retry 1)": 1}


def test_termination_table_of_a_study_without_replicates(study):
    table = tables.termination_table(load_study(study.path)).set_index("status")
    assert list(table.columns) == ["TTA/REF", "TTA/FLE1", "TTA/EXT1", "total"]
    assert table.loc["Solve_Succeeded"].tolist() == [5, 4, 4, 13]
    assert table.loc["Maximum_Iterations_Exceeded"].tolist() == [0, 1, 0, 1]


def test_replicate_table_describes_every_cell(replicated):
    results = load_study(replicated.path)
    assert results.replicated and results.table["replicate"].dtype == "Int64"
    assert "replicate" not in results.outcome_columns
    table = tables.replicate_table(results)
    assert table[["subject", "condition"]].values.tolist() == [[0, "effort"], [1, "effort"], [0, "umberger"],
                                                               [1, "umberger"]]
    assert table["replicates"].tolist() == [4, 4, 4, 4]
    assert table["successful"].tolist() == [4, 2, 2, 1]
    assert table["best_objective"].tolist() == [1.0, 2.0, 3.0, 4.5]
    assert table["within_1pct"].tolist() == [2, 2, 2, 1]
    assert table["best_job_id"].tolist() == [replicated.ids[(s, c, r)] for (s, c), r in BEST.items()]


def test_analysis_uses_the_best_replicate_of_each_cell(replicated):
    results = load_study(replicated.path)
    analysis = tables.select(results)
    assert sorted(analysis.rows["job_id"]) == sorted(replicated.ids[(s, c, r)] for (s, c), r in BEST.items())
    assert analysis.rows.groupby("condition")["subject"].nunique().tolist() == [2, 2]
    descriptives = tables.descriptive_table(analysis).set_index("outcome")
    assert descriptives.at["peak_jcf_hip_l_bw", "effort n"] == 2
    expected = (4.0 + 0.01) / 2 + (4.1 + 0.01) / 2
    assert descriptives.at["peak_jcf_hip_l_bw", "effort mean"] == pytest.approx(expected)


def test_report_of_a_replicated_study(replicated):
    report = write_report(replicated.path)
    text = report.read_text()
    for table in ("termination", "replicates"):
        assert f"](tables/{table}.csv)" in text and (report.parent / "tables" / f"{table}.csv").is_file()
    assert "## Replicates" in text and "never over replicates" in text
    anova = pd.read_csv(report.parent / "tables" / "anova.csv")
    assert anova["n_subjects"].tolist() == [2]
    counts = pd.read_csv(report.parent / "tables" / "job_counts.csv").set_index("condition")
    assert counts["jobs"].tolist() == [4 + 4, 4 + 4] and counts["analysed"].tolist() == [2, 2]
    replicates = pd.read_csv(report.parent / "tables" / "replicates.csv")
    assert replicates["within_1pct"].tolist() == [2, 2, 2, 1]


def test_report_without_replicates_has_no_replicate_section(reported):
    _, report = reported
    text = report.read_text()
    assert "](tables/termination.csv)" in text and "## Replicates" not in text


def test_skips_count_as_one_status_in_the_termination_table(tmp_path):
    results = {(0, "effort", 1): (OK, 1.0), (0, "effort", 2): ("skipped: guess job 0123456789ab failed", None),
               (0, "effort", 3): ("skipped: guess job ba9876543210 failed", None),
               (0, "umberger", 1): (OK, 2.0), (0, "umberger", 2): (OK, 2.1),
               (0, "umberger", 3): ("skipped: guess job 0123456789ab failed", None)}
    table = tables.termination_table(load_study(make_replicated_study(tmp_path, results).path))
    table = table.set_index("status")
    assert table.loc["skipped: guess job failed"].tolist() == [2, 1, 3]
    assert table.loc[OK].tolist() == [1, 2, 3]
