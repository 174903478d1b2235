"""report.rmcorr against the published bland1995 results and an independent statsmodels ANCOVA."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import statsmodels.formula.api as smf

from gaitstudy.report.rmcorr import rmcorr

# Bland & Altman (1995) BMJ 310:446, the `bland1995` data set of the R package rmcorr: intramural pH
# and PaCO2 of 8 subjects, 47 observations (source and published values: tests/report/data/README.md).
BLAND = Path(__file__).parent / "data" / "bland1995.csv"


@pytest.fixture(scope="module")
def bland() -> pd.DataFrame:
    return pd.read_csv(BLAND)


def test_bland1995_published_values(bland):
    res = rmcorr(bland, "Subject", "PaCO2", "pH")
    # Bakdash & Marusich (2017): r_rm = -0.507, df = 38, p = 0.0008, 95 % CI (-0.71, -0.23);
    # rmcorr README: r = -0.5067697, p = 0.0008471081, 95 % CI [-0.7067146, -0.2318631].
    assert (res.n, res.n_subjects, res.dof, res.n_dropped) == (47, 8, 38, 0)
    assert res.r == pytest.approx(-0.5067697, abs=1e-7)
    assert res.p == pytest.approx(0.0008471081, abs=1e-10)
    assert (res.ci_low, res.ci_high) == pytest.approx((-0.7067146, -0.2318631), abs=1e-7)
    assert res.ci_level == 0.95


def test_slope_intercepts_and_p_match_statsmodels_ancova(bland):
    res = rmcorr(bland, "Subject", "PaCO2", "pH")
    fit = smf.ols("pH ~ C(Subject) + PaCO2", data=bland).fit()
    assert res.slope == pytest.approx(fit.params["PaCO2"], rel=1e-10)
    assert res.p == pytest.approx(fit.pvalues["PaCO2"], rel=1e-8)
    assert res.dof == int(fit.df_resid)
    subjects = sorted(bland["Subject"].unique())
    for s in subjects:
        offset = 0.0 if s == subjects[0] else fit.params[f"C(Subject)[T.{s}]"]
        assert res.intercepts[s] == pytest.approx(fit.params["Intercept"] + offset, rel=1e-10)
    np.testing.assert_allclose([res.line(s, x) for s, x in zip(bland["Subject"], bland["PaCO2"])],
                               fit.fittedvalues, rtol=1e-10)


def test_missing_values_are_dropped_and_counted(bland):
    holes = pd.concat([bland, pd.DataFrame({"Subject": [1, 2, 3], "pH": [np.nan, 7.0, np.nan],
                                            "PaCO2": [5.0, np.nan, np.nan]})], ignore_index=True)
    res = rmcorr(holes, "Subject", "PaCO2", "pH")
    assert res.n_dropped == 3 and res.n == 47
    assert res.r == pytest.approx(rmcorr(bland, "Subject", "PaCO2", "pH").r, abs=1e-12)


def test_dissertation_design_12_subjects_by_6_trials():
    rng = np.random.default_rng(5)
    subjects = np.repeat([f"S{i:02d}" for i in range(12)], 6)
    x = rng.normal(3.5, 1.0, 72)
    y = 1.5 * x + np.repeat(rng.normal(0, 2, 12), 6) + rng.normal(0, 0.1, 72)
    res = rmcorr(pd.DataFrame({"s": subjects, "x": x, "y": y}), "s", "x", "y")
    assert res.dof == 72 - 12 - 1
    assert res.slope == pytest.approx(1.5, abs=0.05) and res.r > 0.99
    assert res.ci_low < res.r < res.ci_high


def test_refusals(bland):
    one = bland[bland["Subject"] == 1]
    with pytest.raises(ValueError, match="1 subject.* with at least 2 complete observations"):
        rmcorr(one, "Subject", "PaCO2", "pH")
    # Two subjects, but one of them has a single complete observation.
    two = pd.concat([one, bland[bland["Subject"] == 2].iloc[:1]])
    with pytest.raises(ValueError, match="need at least 2"):
        rmcorr(two, "Subject", "PaCO2", "pH")
    nan_y = bland.assign(pH=np.where(bland["Subject"] == 1, bland["pH"], np.nan))
    with pytest.raises(ValueError, match=r"\d+ dropped for missing values"):
        rmcorr(nan_y, "Subject", "PaCO2", "pH")
    with pytest.raises(ValueError, match="no column 'CO2'"):
        rmcorr(bland, "Subject", "CO2", "pH")
