"""Sphericity corrections, effect sizes, normality checks, degenerate outcomes and the mean ± SD rule,
against published values (tests/report/data/README.md) and independent computations from the
definitions (numpy formulas other than the ones statistics.py uses, or other libraries)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats
from statsmodels.stats.anova import AnovaRM

from gaitstudy.report import statistics as st

DATA = Path(__file__).parent / "data"
CONDITIONS = ["deg0NA", "deg4NA", "deg8NA", "deg0NP", "deg4NP", "deg8NP"]


@pytest.fixture()
def reacttime() -> pd.DataFrame:
    return pd.read_csv(DATA / "reacttime.csv")


def _long(y: np.ndarray) -> pd.DataFrame:
    n, k = y.shape
    return pd.DataFrame({"subject": np.repeat(np.arange(n), k), "condition": np.tile([f"c{j}" for j in range(k)], n),
                         "y": y.ravel()})


def _box_epsilons(y: np.ndarray) -> tuple[float, float, float]:
    """GG, HF and Mauchly's W from the double-centred covariance (Box 1954), not from contrasts."""
    n, k = y.shape
    s = np.cov(y, rowvar=False)
    centred = s - s.mean(axis=0) - s.mean(axis=1)[:, None] + s.mean()
    gg = np.trace(centred) ** 2 / ((k - 1) * (centred ** 2).sum())
    hf = (n * (k - 1) * gg - 2) / ((k - 1) * (n - 1 - (k - 1) * gg))
    lam = np.sort(np.linalg.eigvalsh(centred))[1:]  # the zero eigenvalue of the unit vector dropped
    return gg, min(hf, 1.0), np.prod(lam) / lam.mean() ** (k - 1)


def test_reacttime_matches_r_documentation(reacttime):
    assert reacttime.shape == (60, 3) and reacttime["reaction_time_ms"].sum() == 34140  # the typed-in checksum
    sph = st.sphericity(reacttime, "reaction_time_ms", "subject", "condition")
    assert round(sph["mauchly_w"], 6) == 0.031084 and round(sph["mauchly_p"], 5) == 0.04765
    assert round(sph["eps_gg"], 4) == 0.4855 and round(sph["eps_hf"], 4) == 0.6778
    assert sph["mauchly_df"] == 14
    res = st.repeated_measures_anova(reacttime, "reaction_time_ms", "subject", "condition")
    assert round(res["F"], 3) == 38.028 and (res["df_num"], res["df_den"]) == (5, 45)
    assert res["p"] == pytest.approx(4.4711e-15, rel=1e-4)
    assert res["p_gg"] == pytest.approx(2.532e-08, rel=1e-3)
    assert res["p_hf"] == pytest.approx(7.393e-11, rel=1e-3)
    # Mauchly rejects at 0.05, so the Greenhouse-Geisser p decides
    assert res["sphericity_rejected"] and res["correction_used"] == "Greenhouse-Geisser"
    assert res["p_used"] == res["p_gg"]
    assert res["df_num_gg"] == pytest.approx(5 * res["eps_gg"]) and res["df_den_gg"] == pytest.approx(45 * res["eps_gg"])


def test_bushtucker_sphericity_matches_field():
    df = pd.read_csv(DATA / "bushtucker.csv")
    res = st.repeated_measures_anova(df, "retch", "participant", "animal")
    # Field et al.: W = .136, chi2(5) = 11.41, p = .047; GG .533 (p .063), HF .666 (p .048); ges .327
    assert round(res["mauchly_w"], 3) == 0.136 and round(res["mauchly_chi2"], 2) == 11.41
    assert res["mauchly_df"] == 5 and round(res["mauchly_p"], 3) == 0.047
    assert round(res["eps_gg"], 3) == 0.533 and round(res["p_gg"], 3) == 0.063
    assert round(res["eps_hf"], 3) == 0.666 and round(res["p_hf"], 3) == 0.048
    assert round(res["eta2_generalized"], 3) == 0.327
    assert res["eta2_partial"] == pytest.approx(83.125 / (83.125 + 153.375), rel=1e-12)


def test_sphericity_and_effect_sizes_against_definitions():
    # 12 subjects x 4 conditions, one condition much noisier (the case)
    rng = np.random.default_rng(11)
    y = 10 + rng.normal(0, 1, (12, 1)) + rng.normal(0, 0.3, (12, 4)) + [0, 0.2, 0.4, 0]
    y[:, 3] += rng.normal(0, 2.0, 12)
    df = _long(y)
    res = st.repeated_measures_anova(df, "y")
    gg, hf, w = _box_epsilons(y)
    assert res["eps_gg"] == pytest.approx(gg, rel=1e-10)
    assert res["eps_hf"] == pytest.approx(hf, rel=1e-10)
    assert res["mauchly_w"] == pytest.approx(w, rel=1e-8)
    # F and p against statsmodels' AnovaRM, effect sizes from a pandas sums-of-squares decomposition
    table = AnovaRM(df, "y", "subject", within=["condition"]).fit().anova_table.loc["condition"]
    assert res["F"] == pytest.approx(table["F Value"], rel=1e-10)
    assert res["p"] == pytest.approx(table["Pr > F"], rel=1e-8)
    grand = df["y"].mean()
    ss_total = ((df["y"] - grand) ** 2).sum()
    ss_cond = (df.groupby("condition")["y"].transform("mean") - grand).pow(2).sum()
    ss_subj = (df.groupby("subject")["y"].transform("mean") - grand).pow(2).sum()
    ss_err = ss_total - ss_cond - ss_subj
    assert res["eta2_partial"] == pytest.approx(ss_cond / (ss_cond + ss_err), rel=1e-10)
    assert res["eta2_generalized"] == pytest.approx(ss_cond / ss_total, rel=1e-10)
    df_gg = (3 * gg, 33 * gg)
    assert res["p_gg"] == pytest.approx(stats.f.sf(table["F Value"], *df_gg), rel=1e-8)


def test_posthoc_effect_sizes_against_scipy_and_hand_work():
    df = pd.read_csv(DATA / "bushtucker.csv")
    res = st.posthoc_vs_reference(df, "retch", "participant", "animal", reference="Stick Insect").set_index("condition")
    fish = res.loc["Fish Eye"]
    # hand-worked: d = (-7,-7,-3,-4,-3,-1,-3,-4), mean -4, SS 30, sd sqrt(30/7)
    sd = np.sqrt(30 / 7)
    assert fish["d_z"] == pytest.approx(-4 / sd, rel=1e-12)
    assert fish["percent_change"] == pytest.approx(100 * -4 / 8.125, rel=1e-12)
    wide = df.pivot(index="participant", columns="animal", values="retch")
    for c in ("Kangaroo Testicle", "Fish Eye", "Witchetty Grub"):
        ci = stats.ttest_rel(wide[c], wide["Stick Insect"]).confidence_interval(0.95)
        assert (res.loc[c, "ci_low"], res.loc[c, "ci_high"]) == pytest.approx((ci.low, ci.high), rel=1e-10)
    assert fish["ci_low"] == pytest.approx(-4 - stats.t.ppf(0.975, 7) * sd / np.sqrt(8), rel=1e-12)
    # normal differences: no Wilcoxon beside
    assert res["normal"].all() and res["wilcoxon_p"].isna().all()


def test_normality_failure_gives_wilcoxon_and_friedman():
    rng = np.random.default_rng(5)
    base = rng.normal(50, 5, 10)
    shift = np.r_[np.full(9, 1.0) + rng.normal(0, 0.05, 9), 30.0]  # one outlying difference
    y = np.column_stack([base, base + shift, base + rng.normal(0, 1, 10)])
    df = _long(y)
    post = st.posthoc_vs_reference(df, "y", reference="c0").set_index("condition")
    assert stats.shapiro(shift).pvalue < 0.05
    assert not post.loc["c1", "normal"]
    assert post.loc["c1", "wilcoxon_p"] == pytest.approx(stats.wilcoxon(y[:, 1], y[:, 0]).pvalue, rel=1e-12)
    assert post.loc["c1", "shapiro_p"] == pytest.approx(stats.shapiro(shift).pvalue, rel=1e-12)
    anova = st.repeated_measures_anova(df, "y")
    resid = y - y.mean(axis=1, keepdims=True) - y.mean(axis=0) + y.mean()
    assert anova["shapiro_p"] == pytest.approx(stats.shapiro(resid.ravel()).pvalue, rel=1e-10)
    assert not anova["normal"]
    assert anova["friedman_p"] == pytest.approx(stats.friedmanchisquare(*y.T).pvalue, rel=1e-12)


def test_degenerate_outcomes_give_nan_with_a_reason():
    subjects = np.arange(6)
    # constant within every subject (a subject descriptor such as body mass)
    const = _long(np.repeat((60.0 + 5 * subjects)[:, None], 3, axis=1))
    res = st.repeated_measures_anova(const, "y")
    assert np.isnan(res["F"]) and np.isnan(res["p_used"]) and "constant within every subject" in res["note"]
    # zero error variance: the same shift for everyone, up to rounding (AnovaRM gives F ~ 1e29 here)
    exact = _long(0.1 * subjects[:, None] + np.array([0.0, 0.3, 0.7]) + 1.1)
    huge = AnovaRM(exact, "y", "subject", within=["condition"]).fit().anova_table.loc["condition", "F Value"]
    assert not huge < 1e20
    res = st.repeated_measures_anova(exact, "y")
    assert np.isnan(res["F"]) and np.isnan(res["eta2_partial"]) and "zero error variance" in res["note"]
    post = st.posthoc_vs_reference(exact, "y", reference="c0")
    assert post["t"].isna().all() and post["d_z"].isna().all()
    assert post["mean_diff"].to_numpy() == pytest.approx([0.3, 0.7])  # the difference is still reported
    assert post["note"].str.contains("same difference for every subject").all()
    # a small but real effect (noise 1e-7 on values ~1, far above the 1e-9 tolerance) is tested
    rng = np.random.default_rng(2)
    small = _long(1.0 + 1e-6 * np.array([0.0, 1.0, 2.0]) + 1e-7 * rng.standard_normal((6, 3)))
    res = st.repeated_measures_anova(small, "y")
    assert res["note"] == "" and np.isfinite(res["F"]) and res["p"] < 0.01


def test_sphericity_edge_cases():
    rng = np.random.default_rng(4)
    two = st.repeated_measures_anova(_long(rng.normal(size=(5, 2))), "y")
    assert (two["mauchly_w"], two["eps_gg"], two["eps_hf"]) == (1.0, 1.0, 1.0)
    assert two["correction_used"] == "none" and two["p_used"] == two["p"] and np.isnan(two["friedman_p"])
    # fewer subjects than conditions: Mauchly undefined, the conservative Greenhouse-Geisser p decides
    y = rng.normal(size=(3, 5))
    few = st.repeated_measures_anova(_long(y), "y")
    assert np.isnan(few["mauchly_w"]) and np.isnan(few["mauchly_p"])
    assert few["sphericity_rejected"] and few["p_used"] == few["p_gg"]
    assert few["eps_gg"] == pytest.approx(_box_epsilons(y)[0], rel=1e-10) and 1 / 4 <= few["eps_gg"] <= 1


def test_sphericity_of_constant_data_is_undefined_with_its_reason():
    """Constant data: C'SC = 0, so W, both epsilons and Mauchly's p are 0/0, not 1.0 (min(1, nan))."""
    for y in (np.full((6, 4), 2.5), np.tile([1.0, 1.0, 1.0], (5, 1)) + np.arange(5.0)[:, None]):
        res = st.sphericity(_long(y), "y")
        assert all(np.isnan(res[k]) for k in ("mauchly_w", "mauchly_p", "eps_gg", "eps_hf")), res
        assert "sphericity undefined" in res["note"]
    varied = st.sphericity(_long(np.random.default_rng(5).normal(size=(6, 4))), "y")
    assert varied["note"] == "" and 1 / 3 <= varied["eps_gg"] <= 1 and 0 < varied["mauchly_p"] <= 1


@pytest.mark.parametrize("mean, sd, text", [
    (0.75, 0.0712, "0.750 ± 0.071"),      # the example
    (0.75, 0.071, "0.750 ± 0.071"),
    (31.72, 0.5449, "31.72 ± 0.54"),
    (4567.8, 123.4, "4570 ± 120"),        # SD 2 figures in the tens: mean to tens
    (0.1234, 0.0996, "0.12 ± 0.10"),      # 0.0996 rounds to 0.10: two places, not three
    (-0.0004, 0.012, "0.000 ± 0.012"),   # no '-0.000'

    (-0.0001, 0.0996, "0.00 ± 0.10"),
    (2.0, 0.0, "2.000 ± 0.000"),          # no spread: 4 significant figures
    (1.325, float("nan"), "1.325"),       # a single value
    (float("nan"), float("nan"), ""),
])
def test_mean_sd_text(mean, sd, text):
    assert st.mean_sd_text(mean, sd) == text
