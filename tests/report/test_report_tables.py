"""Study tables against independent pandas/numpy computations on the data the fixture wrote."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats
from synthetic import OUTCOMES, make_pareto_study, make_study

from gaitstudy.report import tables
from gaitstudy.report.results import ReportError, load_study

TESTED = ["peak_jcf_hip_l_bw", "metabolic_rate_umberger_w_per_kg", "asymmetry_n2m2s"]
CONDITIONS = ["TTA/REF", "TTA/FLE1", "TTA/EXT1"]


def _complete(study) -> pd.DataFrame:
    """Truth rows of the subjects the fixture left complete (3: a failed job, 4: a missing job)."""
    t = study.truth
    return t[(t["state"] == "ok") & t["subject"].isin([0, 1, 2])]


def _wide(rows: pd.DataFrame, outcome: str) -> pd.DataFrame:
    return rows.pivot(index="subject", columns="condition", values=outcome)[CONDITIONS]


def test_selection_excludes_incomplete_subjects_with_reasons(study):
    res = load_study(study.path)
    analysis = tables.select(res)
    assert sorted(analysis.rows["subject"].unique()) == [0, 1, 2]
    assert analysis.conditions == CONDITIONS and analysis.reference == "TTA/REF"
    reasons = {e["subject"]: e["reason"] for e in analysis.excluded}
    assert set(reasons) == {3, 4}
    assert reasons[3] == f"TTA/FLE1: job {study.ids[(3, 'TTA/FLE1')]} failed (Maximum_Iterations_Exceeded)"
    assert reasons[4] == f"TTA/EXT1: job {study.ids[(4, 'TTA/EXT1')]} missing"
    # default family: the primary set, one metabolic outcome (not the rate next to the cost of transport)
    assert analysis.outcomes == ["peak_jcf_hip_l_bw", "cost_of_transport_umberger_j_per_kg_m", "asymmetry_n2m2s"]
    assert analysis.family_source == "default primary set"
    assert (analysis.alpha, analysis.correction) == (0.05, "bonferroni")
    # every outcome is described, the family first
    assert analysis.described[:3] == analysis.outcomes
    assert set(analysis.described) == set(OUTCOMES)


def test_selection_without_summary_csv_still_excludes_the_missing_subject(study):
    (study.path / "summary.csv").unlink()
    analysis = tables.select(load_study(study.path), TESTED)
    reasons = {e["subject"]: e["reason"] for e in analysis.excluded}
    assert set(reasons) == {3, 4}
    assert reasons[4] == "TTA/EXT1: no result (job missing)"


def test_condition_without_successful_job_is_dropped_not_every_subject(tmp_path):
    built = make_study(tmp_path, subjects=(0, 1, 2), failed=tuple((s, "EXT1") for s in (0, 1, 2)), missing=())
    analysis = tables.select(load_study(built.path), TESTED)
    assert analysis.dropped_conditions == ["TTA/EXT1"]
    assert analysis.conditions == ["TTA/REF", "TTA/FLE1"] and analysis.excluded == []
    assert sorted(analysis.rows["subject"].unique()) == [0, 1, 2]


def test_unknown_or_text_outcome_is_bad_input(study):
    res = load_study(study.path)
    with pytest.raises(ReportError, match=r"summary.csv: no outcome column\(s\) \['peak_force'\]"):
        tables.select(res, ["peak_force"])
    with pytest.raises(ReportError, match=r"\['alignment'\] are not numeric"):
        tables.select(res, ["alignment"])


def test_descriptives_match_pandas(study):
    analysis = tables.select(load_study(study.path), TESTED)
    tab = tables.descriptive_table(analysis).set_index("outcome")
    rows = _complete(study)
    for outcome in TESTED:
        g = rows.groupby("condition")[outcome]
        for c in CONDITIONS:
            assert tab.at[outcome, f"{c} mean"] == pytest.approx(g.mean()[c], rel=1e-12)
            assert tab.at[outcome, f"{c} sd"] == pytest.approx(g.std(ddof=1)[c], rel=1e-12)
            assert tab.at[outcome, f"{c} n"] == 3
    assert tab.at["peak_jcf_hip_l_bw", "unit"] == "BW"
    assert tab.at["metabolic_rate_umberger_w_per_kg", "unit"] == "W/kg"


def test_job_counts(study):
    res = load_study(study.path)
    counts = tables.job_counts_table(res, tables.select(res, TESTED)).set_index("condition")
    assert counts.loc["TTA/REF"].tolist() == [5, 5, 0, 0, 3]
    assert counts.loc["TTA/FLE1"].tolist() == [5, 4, 1, 0, 3]
    assert counts.loc["TTA/EXT1"].tolist() == [5, 4, 0, 1, 3]
    (study.path / "summary.csv").unlink()
    res = load_study(study.path)
    counts = tables.job_counts_table(res, tables.select(res, TESTED)).set_index("condition")
    assert counts.loc["TTA/EXT1"].tolist() == [4, 4, 0, 0, 3]
    assert counts.loc["(unknown: no spec)"].tolist() == [1, 0, 0, 1, 0]


def _hand_anova(wide: pd.DataFrame) -> tuple[float, float]:
    n, a = wide.shape
    y = wide.to_numpy()
    grand = y.mean()
    ss_cond = n * ((y.mean(axis=0) - grand) ** 2).sum()
    ss_subj = a * ((y.mean(axis=1) - grand) ** 2).sum()
    ss_err = ((y - grand) ** 2).sum() - ss_cond - ss_subj
    df1, df2 = a - 1, (a - 1) * (n - 1)
    f = (ss_cond / df1) / (ss_err / df2)
    return f, stats.f.sf(f, df1, df2)


def test_anova_and_posthoc_match_hand_computation(study):
    analysis = tables.select(load_study(study.path), TESTED)
    tests = tables.hypothesis_tests(analysis)
    anova = tests.anova.set_index("outcome")
    rows = _complete(study)
    for outcome in TESTED:
        f, p = _hand_anova(_wide(rows, outcome))
        assert anova.at[outcome, "F"] == pytest.approx(f, rel=1e-9)
        assert anova.at[outcome, "p"] == pytest.approx(p, rel=1e-6)
        assert (anova.at[outcome, "df_num"], anova.at[outcome, "df_den"]) == (2, 4)
        p_used = anova.at[outcome, "p_gg"] if anova.at[outcome, "sphericity_rejected"] else p
        assert anova.at[outcome, "p_used"] == pytest.approx(p_used, rel=1e-12)
        assert anova.at[outcome, "p_adjusted"] == pytest.approx(min(1.0, 3 * p_used), rel=1e-12)  # Bonferroni, m = 3
        assert anova.at[outcome, "significant"] == (3 * p_used < 0.05)
    # the fixture's condition effect on the contact force is large, the metabolic rate has none
    assert anova.at["peak_jcf_hip_l_bw", "significant"]
    assert not anova.at["metabolic_rate_umberger_w_per_kg", "significant"]

    post = tests.posthoc.set_index(["outcome", "condition"])
    assert len(post) == 6 and set(post["reference"]) == {"TTA/REF"}
    for outcome in TESTED:
        wide = _wide(rows, outcome)
        for c in ("TTA/FLE1", "TTA/EXT1"):
            d = wide[c] - wide["TTA/REF"]
            t = d.mean() / (d.std(ddof=1) / math.sqrt(3))
            p = 2 * stats.t.sf(abs(t), 2)
            row = post.loc[(outcome, c)]
            assert row["t"] == pytest.approx(t, rel=1e-9)
            assert row["p"] == pytest.approx(p, rel=1e-9)
            assert row["mean_diff"] == pytest.approx(d.mean(), rel=1e-12)
            assert row["p_adjusted"] == pytest.approx(min(1.0, 6 * p), rel=1e-9)  # m (a - 1) = 6 comparisons
            assert row["significant"] == (6 * p < 0.05)
            assert row["flagged"] == (6 * p < 0.05 and anova.at[outcome, "significant"])
    assert post.loc[("peak_jcf_hip_l_bw", "TTA/EXT1"), "flagged"]
    assert not post.loc[("metabolic_rate_umberger_w_per_kg", "TTA/EXT1"), "flagged"]


def test_outcomes_without_within_subject_variation_are_not_tested(study):
    analysis = tables.select(load_study(study.path), ["peak_jcf_hip_l_bw", "mass_kg"])
    tests = tables.hypothesis_tests(analysis)
    anova = tests.anova.set_index("outcome")
    assert anova.index.tolist() == ["peak_jcf_hip_l_bw", "mass_kg"]
    assert np.isnan(anova.at["mass_kg", "F"]) and np.isnan(anova.at["mass_kg", "p_adjusted"])
    assert "constant within every subject" in anova.at["mass_kg", "note"]
    assert any(n.startswith("mass_kg: constant within every subject") for n in tests.notes)
    # the degenerate outcome is no test: m = 1, no correction
    assert anova.at["peak_jcf_hip_l_bw", "p_adjusted"] == anova.at["peak_jcf_hip_l_bw", "p_used"]


def test_descriptive_markdown_bolds_flagged_cells(study):
    analysis = tables.select(load_study(study.path), TESTED)
    tests = tables.hypothesis_tests(analysis)
    lines = {line.split(" | ")[0].strip("| "): line for line in tables.descriptive_markdown(
        analysis, tests.posthoc).splitlines()}
    cells = [c.strip() for c in lines["peak_jcf_hip_l_bw"].strip("|").split("|")]
    assert cells[2].startswith("4.") and not cells[2].startswith("**")  # reference never bold
    assert cells[3].startswith("**") and cells[4].startswith("**")
    assert "**" not in lines["metabolic_rate_umberger_w_per_kg"]


def test_rm_correlation_matches_within_subject_centering(study):
    res = load_study(study.path)
    x, y = "peak_jcf_hip_l_bw", "asymmetry_n2m2s"
    out = tables.correlation_table(res, tables.select(res), x, y).iloc[0]
    ok = _complete(study)  # the same complete subjects as the other tables
    xc = ok[x] - ok.groupby("subject")[x].transform("mean")
    yc = ok[y] - ok.groupby("subject")[y].transform("mean")
    r = (xc * yc).sum() / math.sqrt((xc ** 2).sum() * (yc ** 2).sum())
    df = len(ok) - ok["subject"].nunique() - 1
    assert out["method"] == "repeated-measures correlation"
    assert out["r"] == pytest.approx(r, rel=1e-9) and out["df"] == df == 5
    t = r * math.sqrt(df / (1 - r * r))
    assert out["p"] == pytest.approx(2 * stats.t.sf(abs(t), df), rel=1e-6)
    assert out["slope"] == pytest.approx((xc * yc).sum() / (xc ** 2).sum(), rel=1e-9)
    assert (out["n_obs"], out["n_subjects"], out["subjects"]) == (9, 3, "0, 1, 2")
    with pytest.raises(ReportError, match="no column 'nope'"):
        tables.correlation_table(res, tables.select(res), x, "nope")


def test_pearson_with_one_value_per_subject(tmp_path):
    built = make_study(tmp_path, levels=(), subjects=tuple(range(6)), failed=(), missing=())
    res = load_study(built.path)
    assert res.conditions() == ["default"] and res.factors == []
    x, y = "peak_jcf_hip_l_bw", "metabolic_rate_umberger_w_per_kg"
    out = tables.correlation_table(res, tables.select(res), x, y).iloc[0]
    assert out["method"] == "Pearson"
    assert out["r"] == pytest.approx(np.corrcoef(built.truth[x], built.truth[y])[0, 1], rel=1e-9)
    assert (out["n_obs"], out["df"]) == (6, 4)
    tests = tables.hypothesis_tests(tables.select(res, [x]))
    assert tests.anova.empty and "need at least 2" in tests.notes[0]


def test_pareto_front_per_subject(tmp_path):
    built = make_pareto_study(tmp_path)
    res = load_study(built.path)
    assert tables.swept_weights(res) == ["weight_effort"]
    front = tables.pareto_table(res)
    assert front.columns.tolist() == ["subject", "weight_effort", "term_tracking", "term_effort", "objective",
                                      "dominated", "job_id"]
    assert front["subject"].tolist() == [0] * 5 + [1] * 5
    assert front["weight_effort"].tolist() == [0.1, 1.0, 10.0, 30.0, 100.0] * 2  # ordered by weight
    for _, group in front.groupby("subject"):
        pts = group[["term_tracking", "term_effort"]].to_numpy()
        brute = [any((pts[j] <= pts[i]).all() and (pts[j] < pts[i]).any() for j in range(len(pts)) if j != i)
                 for i in range(len(pts))]
        assert group["dominated"].tolist() == brute
    assert front.loc[front["dominated"], "weight_effort"].tolist() == [30.0, 30.0]
    truth = built.truth.set_index("job_id")
    np.testing.assert_allclose(front["term_effort"], truth.loc[front["job_id"], "term_effort"])
    assert tables.pareto_table(load_study(make_study(tmp_path / "b").path)) is None


@pytest.mark.parametrize("name, unit", [
    ("peak_jcf_knee_r_bw", "BW"), ("metabolic_rate_bhargava_w_per_kg", "W/kg"),
    ("cost_of_transport_kim_j_per_kg_m", "J/(kg m)"), ("duration_s", "s"), ("asymmetry_n2m2s", "N² m² s"),
    ("within_sd_GRF_y_l", "fraction"), ("within_sd_duration", "0 or 1"), ("speed_m_per_s", "m/s"),
    ("peak_knee_abduction_nm_per_bw_m", "N m/(BW m)"), ("peak_hip_moment_nm", "N m"), ("height_m", "m"),
    ("mass_kg", "kg"), ("stance_fraction", "fraction"), ("term_effort", ""),
    ("peak_hip_force_l_n_per_kg", "N/kg"), ("peak_knee_abduction_moment_r_nm_per_kg_m", "N m/(kg m)"),
])
def test_units_from_name_suffixes(name, unit):
    assert tables.outcome_unit(name) == unit


def test_definitions_state_normalisation():
    defs = tables.definitions_table(["peak_jcf_knee_r_bw", "cost_of_transport_umberger_j_per_kg_m",
                                     "peak_knee_abduction_nm_per_bw_m", "within_sd_knee_angle_l"])
    text = dict(zip(defs["outcome"], defs["definition"]))
    assert text["peak_jcf_knee_r_bw"] == "peak knee joint contact force, right leg, in body weights"
    assert "per kg body mass and metre" in text["cost_of_transport_umberger_j_per_kg_m"]
    assert "body weight m g and body height" in text["peak_knee_abduction_nm_per_bw_m"]
    assert "1 SD of Winter's mean: knee_angle_l" in text["within_sd_knee_angle_l"]


def test_markdown_and_write_table(tmp_path):
    df = pd.DataFrame({"a": [1, 2], "b": [0.000123456, np.nan], "c": ["x|y", True]})
    text = tables.markdown(df)
    assert text.splitlines() == ["| a | b | c |", "| --- | --- | --- |", "| 1 | 0.0001235 | x\\|y |",
                                 "| 2 |  | yes |"]
    csv_path, md_path = tables.write_table(df, tmp_path / "t", "demo")
    assert md_path.read_text() == text + "\n"
    back = pd.read_csv(csv_path)
    assert back["b"].iloc[0] == 0.000123456  # full precision in the CSV


def test_posthoc_difference_is_flagged_only_after_a_significant_anova():
    # A differs from REF by a tiny but perfectly consistent amount (paired t huge); B and C are
    # noise, so the pooled ANOVA error is large and the ANOVA is not significant.
    rng = np.random.default_rng(3)
    rows = []
    for s in range(6):
        base = 10.0 + s
        for c, y in (("REF", base), ("A", base + 0.1 + 1e-4 * rng.standard_normal()),
                     ("B", base + 5 * rng.standard_normal()), ("C", base + 5 * rng.standard_normal())):
            rows.append({"subject": s, "condition": c, "y": y})
    df = pd.DataFrame(rows)
    analysis = tables.Analysis(rows=df, outcomes=["y"], conditions=["REF", "A", "B", "C"], reference="REF",
                               repeated=True)
    tests = tables.hypothesis_tests(analysis)
    _, p = _hand_anova(df.pivot(index="subject", columns="condition", values="y")[["REF", "A", "B", "C"]])
    assert tests.anova["p"].iloc[0] == pytest.approx(p, rel=1e-6) and p > 0.05
    a = tests.posthoc.set_index("condition").loc["A"]
    assert a["significant"] and a["p"] < 1e-6
    assert not a["anova_significant"] and not a["flagged"]


@pytest.mark.parametrize("name, unit, words", [
    ("peak_hip_flexion_r_deg", "deg", "peak hip flexion angle, right side"),
    ("peak_knee_flexor_moment_l_nm_per_kg", "N m/kg", "peak knee flexor moment, left side, per kg"),
    ("peak_ankle_plantarflexor_moment_r_nm_per_kg_m", "N m/(kg m)", "per kg and m height"),
    ("stance_fraction_l", "fraction", "in contact"),
    ("cadence_r_steps_per_min", "steps/min", "60 / step time, right side"),
    ("step_length_l_m", "m", "heel-to-heel"),
    ("cocontraction_vas_ham_r_pct", "%", "eq 6.34"),
    ("prosthetic_ankle_work_returned_j_per_kg", "J/kg", "work returned by the prosthetic ankle"),
    ("asymmetry_rms_nm", "N m", "RMS"),
    ("swing_clearance_m_min", "m", "heel or toe height over the middle half of a swing; lowest over"),
    ("swing_clearance_l_m_sd", "m", "swing, left side; SD over the walk's intervals"),
    ("cocontraction_vas_ham_r_pct_mean", "%", "(eq 6.34) over the first 40 % of the right cycle; mean over"),
    ("cycle_duration_s_max", "s", "highest over"),
    ("scuff_fraction", "fraction", "below -1 mm"),
    ("gain_d", "", "derivative gain Kd"),
    ("peak_hip_external_rotation_l_deg", "deg", "peak hip external rotation angle, left side: the smallest"),
    ("peak_hip_adduction_r_deg", "deg", "the largest angle"),
    ("peak_knee_force_l_n_per_kg", "N/kg", "peak resultant knee intersegmental force, left leg, per kg"),
    ("peak_knee_abduction_moment_r_nm_per_kg_m", "N m/(kg m)", "peak knee abduction moment, right side, per kg and m"),
    ("peak_grf_medial_r_bw", "BW", "peak medial ground reaction force on the right foot"),
    ("tracking_rms_pelvis_list_deg", "deg", "RMS difference of pelvis_list from the 3D tracking reference"),
])
def test_every_gait_outcome_family_has_a_unit_and_a_definition(name, unit, words):
    from gaitstudy.report.tables import outcome_definition, outcome_unit
    assert outcome_unit(name) == unit
    assert words in outcome_definition(name)
