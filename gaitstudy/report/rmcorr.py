"""Repeated-measures correlation (Bakdash & Marusich 2017; the R package rmcorr) as a result object.

The ANCOVA y ~ C(subject) + x (one common slope, an intercept per subject) is fitted by
:func:`statistics.rm_correlation`:

    r    = sign(slope) sqrt(SS_x / (SS_x + SS_residual)),  SS_x explained by x after the subject factor
    dof  = N - k - 1                                          (N observations, k subjects)
    p    two-tailed from t = r sqrt(dof / (1 - r^2)) on dof degrees of freedom (the F test of x)
    CI   = tanh(atanh(r) -/+ z_{(1+level)/2} / sqrt(dof - 1))

The CI is rmcorr's since version 0.5.4 (vignette "Confidence Interval Fix"): Fisher z with the
effective sample size dof + 2, i.e. standard error 1/sqrt(dof - 1); before 0.5.4 rmcorr used dof as
the sample size (SE 1/sqrt(dof - 3), wider).  As in R's lm, every subject is a level of the factor,
so a subject with a single observation costs one degree of freedom and adds nothing else.
The subject intercepts are those of the ANCOVA: mean(y_i) - slope mean(x_i).
"""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from . import statistics as st


@dataclass(frozen=True)
class RmCorr:
    """r with its CI, the common slope (y per x), p, dof = n - n_subjects - 1, the observations used
    (n), the subjects, the rows dropped for a missing x or y, and each subject's intercept."""

    r: float
    ci_low: float
    ci_high: float
    slope: float
    p: float
    dof: int
    n: int
    n_subjects: int
    n_dropped: int
    ci_level: float
    intercepts: dict

    def line(self, subject, x):
        """The fitted y of ``subject`` at x: intercept_subject + slope x."""
        return self.intercepts[subject] + self.slope * x


def rmcorr(df: pd.DataFrame, subject: str, x: str, y: str, ci_level: float = 0.95) -> RmCorr:
    """Repeated-measures correlation of columns x and y of ``df`` with subjects in column ``subject``
    (module docstring).  Rows with NaN in x or y are dropped and counted (n_dropped).  ValueError for
    missing columns, fewer than 2 subjects with at least 2 observations, or no within-subject
    variation."""
    for column in (subject, x, y):
        if column not in df:
            raise ValueError(f"rmcorr: no column {column!r}")
    data = df.dropna(subset=[x, y])
    counts = data.groupby(subject, sort=False).size()
    repeated = int((counts >= 2).sum())
    if repeated < 2:
        raise ValueError(f"rmcorr of {y!r} on {x!r}: {repeated} subject(s) with at least 2 complete "
                         f"observations ({len(data)} rows, {len(df) - len(data)} dropped for missing values); "
                         "need at least 2")
    res = st.rm_correlation(data, x, y, subject, ci_level)
    means = data.groupby(subject, sort=False)[[x, y]].mean()
    intercepts = {s: float(row[y] - res["slope"] * row[x]) for s, row in means.iterrows()}
    return RmCorr(r=res["r"], ci_low=res["ci_low"], ci_high=res["ci_high"], slope=res["slope"], p=res["p"],
                  dof=res["df"], n=res["n_obs"], n_subjects=res["n_subjects"], n_dropped=len(df) - len(data),
                  ci_level=res["ci_level"], intercepts=intercepts)
