"""Statistics for batch gait-simulation studies.

All functions work on pandas DataFrames in tidy (long) form: one row per
(subject, condition) with one column per outcome, e.g.::

    subject  condition  hip_flexion  metabolic_cost
    S01      REF        31.2         2.35
    S01      FLE1       30.4         2.33
    ...

The tests reproduce the dissertation's methods (chapter IV: repeated-measures
ANOVA, then paired t-tests against the reference condition, with a family-wise
correction; chapter V: repeated-measures correlation of Bakdash & Marusich
2017) and add what a paper needs around them: Mauchly's test with
Greenhouse-Geisser and Huynh-Feldt corrections, effect sizes, confidence
intervals, normality checks with rank-based tests beside them, and Bonferroni
or Holm adjusted p-values.  This module imports no other ``gaitstudy``
subpackage.

Decision rules (constants below):
  * sphericity is rejected when Mauchly's p < SPHERICITY_ALPHA (0.05), or when
    Mauchly's test is undefined with 3 or more conditions (fewer subjects than
    conditions); then the Greenhouse-Geisser corrected p is the ANOVA's
    ``p_used``, else the uncorrected p;
  * normality fails when Shapiro-Wilk's p < NORMALITY_ALPHA (0.05); then the
    Friedman (omnibus) and Wilcoxon signed-rank (post-hoc) results are given
    beside the parametric ones (decisions stay with the parametric tests);
  * an outcome is degenerate when a standard deviation is at most
    DEGENERATE_RTOL (1e-9) times the largest absolute value of the data:
    rounding or solver-tolerance noise, not an effect.  Its statistics are NaN
    and ``note`` states the reason.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats
from statsmodels.stats.multitest import multipletests

__all__ = [
    "adjust_p",
    "mean_sd_text",
    "describe",
    "complete_subjects",
    "sphericity",
    "repeated_measures_anova",
    "posthoc_vs_reference",
    "rm_correlation",
    "pearson",
    "pareto_front",
]

MEAN_SD = "mean ± SD"
CORRECTIONS = ("bonferroni", "holm")
SPHERICITY_ALPHA = 0.05
NORMALITY_ALPHA = 0.05
DEGENERATE_RTOL = 1e-9


# ---------------------------------------------------------------------------
# validation helpers
# ---------------------------------------------------------------------------


def _require_frame(df: Any) -> None:
    if not isinstance(df, pd.DataFrame):
        raise ValueError(f"expected a pandas DataFrame, got {type(df).__name__}")


def _as_list(cols: str | Sequence[str], what: str) -> list[str]:
    if isinstance(cols, str):
        cols = [cols]
    cols = list(cols)
    if not cols:
        raise ValueError(f"{what}: at least one column name is required")
    if len(set(cols)) != len(cols):
        raise ValueError(f"{what}: duplicate column names in {cols!r}")
    return cols


def _require_columns(df: pd.DataFrame, cols: Sequence[str]) -> None:
    for c in cols:
        if c not in df.columns:
            raise ValueError(
                f"column {c!r} not found in DataFrame; available columns: "
                f"{[str(x) for x in df.columns]}"
            )


def _require_numeric(df: pd.DataFrame, cols: Sequence[str]) -> None:
    for c in cols:
        s = df[c]
        if pd.api.types.is_bool_dtype(s) or not pd.api.types.is_numeric_dtype(s):
            raise ValueError(f"column {c!r} must be numeric, got dtype {s.dtype}")


def _require_no_null_keys(df: pd.DataFrame, cols: Sequence[str]) -> None:
    for c in cols:
        n = int(df[c].isna().sum())
        if n:
            raise ValueError(f"column {c!r} has {n} missing value(s); ids must not be NaN")


def _levels(s: pd.Series) -> list[Any]:
    """Levels of a factor column: category order if categorical, else first appearance."""
    if isinstance(s.dtype, pd.CategoricalDtype):
        present = set(s.dropna().unique())
        return [c for c in s.cat.categories if c in present]
    return list(pd.unique(s.dropna()))


def _require_unique_pairs(df: pd.DataFrame, subject: str, condition: str) -> None:
    dup = df.duplicated([subject, condition], keep=False)
    if dup.any():
        first = df.loc[dup, [subject, condition]].iloc[0]
        raise ValueError(
            f"columns {subject!r}/{condition!r}: {int(dup.sum())} rows share a "
            f"(subject, condition) pair, e.g. ({first[subject]!r}, {first[condition]!r}); "
            "tidy data needs one row per subject and condition"
        )


def _check_alpha(alpha: float, name: str = "alpha") -> float:
    alpha = float(alpha)
    if not 0.0 < alpha < 1.0:
        raise ValueError(f"{name} must lie in (0, 1), got {alpha}")
    return alpha


def _wide_complete(
    df: pd.DataFrame, outcome: str, subject: str, condition: str
) -> pd.DataFrame:
    """Validated subjects x conditions matrix of ``outcome`` with no missing cells."""
    _require_frame(df)
    _require_columns(df, [subject, condition, outcome])
    _require_numeric(df, [outcome])
    _require_no_null_keys(df, [subject, condition])
    _require_unique_pairs(df, subject, condition)
    subjects = _levels(df[subject])
    conditions = _levels(df[condition])
    if len(subjects) < 2:
        raise ValueError(f"column {subject!r}: need at least 2 subjects, got {len(subjects)}")
    if len(conditions) < 2:
        raise ValueError(
            f"column {condition!r}: need at least 2 conditions, got {len(conditions)}"
        )
    wide = df.pivot(index=subject, columns=condition, values=outcome)
    wide = wide.reindex(index=subjects, columns=conditions)
    if wide.isna().to_numpy().any():
        missing = [
            f"{s!r}@{c!r}" for s in wide.index for c in wide.columns if pd.isna(wide.at[s, c])
        ]
        raise ValueError(
            f"column {outcome!r}: missing values for (subject@condition) "
            f"{', '.join(missing[:5])}{' ...' if len(missing) > 5 else ''}; "
            "filter with complete_subjects() first"
        )
    return wide.astype(float)


def _decimals(x: float, digits: int) -> int:
    """Decimal places that give |x| ``digits`` significant figures (negative: tens, hundreds, ...),
    one fewer when rounding carries into a new digit (0.0996 to 2 figures is 0.10, 2 places)."""
    x = abs(float(x))
    places = digits - 1 - int(np.floor(np.log10(x)))
    if abs(round(x, places)) >= 10.0 ** (digits - places):
        places -= 1
    return places


def _fixed(x: float, places: int) -> str:
    """``x`` rounded to ``places`` decimals (negative: to tens, ...), positional, no '-0'."""
    value = round(float(x), places) + 0.0
    return f"{value:.{max(places, 0)}f}"


def _fisher_ci(r: float, n_eff: float, level: float) -> tuple[float, float]:
    """Fisher-z CI: tanh(atanh(r) -/+ z_{(1+level)/2} / sqrt(n_eff - 3))."""
    if n_eff <= 3:
        return (float("nan"), float("nan"))
    z = np.arctanh(np.clip(r, -1 + 1e-15, 1 - 1e-15))
    half = stats.norm.ppf(0.5 + level / 2.0) / np.sqrt(n_eff - 3.0)
    return (float(np.tanh(z - half)), float(np.tanh(z + half)))


def _tiny(sd: float, values: np.ndarray) -> bool:
    """sd <= DEGENERATE_RTOL * max|values| (module docstring)."""
    return bool(sd <= DEGENERATE_RTOL * float(np.max(np.abs(values))))


def _contrasts(k: int) -> np.ndarray:
    """k x (k-1) orthonormal contrasts: an orthonormal basis of the complement of (1, ..., 1)."""
    q, _ = np.linalg.qr(np.column_stack([np.ones(k), np.eye(k)[:, : k - 1]]))
    return q[:, 1:]


def _shapiro(values: np.ndarray) -> tuple[float, float]:
    """Shapiro-Wilk (W, p); NaN for fewer than 3 values or no spread."""
    if len(values) < 3 or np.ptp(values) == 0:
        return (float("nan"), float("nan"))
    res = stats.shapiro(values)
    return (float(res.statistic), float(res.pvalue))


def _sphericity(y: np.ndarray) -> dict[str, Any]:
    """Mauchly's test and epsilons of an n x k matrix (see :func:`sphericity`)."""
    n, k = y.shape
    p = k - 1
    nan = float("nan")
    if k == 2:
        return {"mauchly_w": 1.0, "mauchly_chi2": nan, "mauchly_df": 0, "mauchly_p": nan,
                "eps_gg": 1.0, "eps_hf": 1.0, "note": ""}
    c = _contrasts(k)
    lam = np.clip(np.linalg.eigvalsh(c.T @ np.cov(y, rowvar=False, ddof=1) @ c), 0.0, None)
    if _tiny(float(np.sqrt(lam.max())), y):
        return {"mauchly_w": nan, "mauchly_chi2": nan, "mauchly_df": p * (p + 1) // 2 - 1,
                "mauchly_p": nan, "eps_gg": nan, "eps_hf": nan,
                "note": (f"no within-subject variation between conditions (SD of every contrast <= "
                         f"{DEGENERATE_RTOL:g} x max |value|): sphericity undefined")}
    eps_gg = float(lam.sum() ** 2 / (p * (lam**2).sum()))
    denominator = p * (n - 1 - p * eps_gg)
    eps_hf = min(1.0, (n * p * eps_gg - 2.0) / denominator) if denominator > 0 else 1.0
    out = {"mauchly_w": nan, "mauchly_chi2": nan, "mauchly_df": p * (p + 1) // 2 - 1,
           "mauchly_p": nan, "eps_gg": eps_gg, "eps_hf": float(eps_hf), "note": ""}
    if n - 1 >= p:
        w = float(np.prod(lam / lam.mean()))
        dof = n - 1
        rho = 1.0 - (2 * p * p + p + 2) / (6.0 * p * dof)
        w2 = (p + 2) * (p - 1) * (p - 2) * (2 * p**3 + 6 * p * p + 3 * k + 2) / (288.0 * (dof * p * rho) ** 2)
        with np.errstate(divide="ignore"):
            chi2 = float(-dof * rho * np.log(w))
        f = out["mauchly_df"]
        pr1, pr2 = stats.chi2.sf(chi2, f), stats.chi2.sf(chi2, f + 4)
        out.update(mauchly_w=w, mauchly_chi2=chi2, mauchly_p=float(min(1.0, pr1 + w2 * (pr2 - pr1))))
    return out


# ---------------------------------------------------------------------------
# public API
# ---------------------------------------------------------------------------


def adjust_p(pvalues: Sequence[float], method: str = "bonferroni") -> np.ndarray:
    """Family-wise adjusted p-values (statsmodels ``multipletests``).

    The family is the finite entries (m of them); NaN entries (tests not done) stay NaN.
    bonferroni: p~_i = min(1, m p_i).  holm (step-down): with p_(1) <= ... <= p_(m),
    p~_(i) = max_{j <= i} min(1, (m - j + 1) p_(j)).  Reject at level alpha where p~ < alpha.
    """
    if method not in CORRECTIONS:
        raise ValueError(f"correction must be one of {list(CORRECTIONS)}, got {method!r}")
    p = np.asarray(pvalues, dtype=float)
    out = np.full(p.shape, np.nan)
    finite = np.isfinite(p)
    if finite.any():
        out[finite] = multipletests(p[finite], method=method)[1]
    return out


def mean_sd_text(mean: float, sd: float, sd_digits: int = 2) -> str:
    """'mean ± SD' with the SD to ``sd_digits`` significant figures and the mean to the same decimal
    place: (0.75, 0.0712) -> '0.750 ± 0.071', (4567.8, 123.4) -> '4570 ± 120'.  Without a positive SD
    the mean gets 4 significant figures: (2, 0) -> '2.000 ± 0.000'; (1.325, NaN) (one value) ->
    '1.325'; a NaN mean gives ''."""
    if not np.isfinite(mean):
        return ""
    if np.isfinite(sd) and sd > 0:
        places = _decimals(sd, sd_digits)
    else:
        places = _decimals(mean, 4) if mean != 0 else 3
    if not np.isfinite(sd):
        return _fixed(mean, places)
    return f"{_fixed(mean, places)} ± {_fixed(sd, places)}"


def describe(
    df: pd.DataFrame,
    outcomes: str | Sequence[str],
    condition: str = "condition",
    *,
    sd_digits: int = 2,
) -> pd.DataFrame:
    """Mean, SD and count of each outcome per condition (layout of Table IV).

    Inputs: tidy ``df``; ``outcomes`` numeric column name(s); ``condition`` the
    factor column.  NaN values are skipped; SD is the sample SD (ddof = 1,
    NaN for n < 2).

    Output: one row per outcome (index ``"outcome"``); columns are a
    MultiIndex ``(condition, statistic)`` with statistic in
    ``("mean ± SD", "mean", "sd", "n")``.  The text column uses
    :func:`mean_sd_text` (SD to ``sd_digits`` significant figures, the mean to the same decimal
    place), e.g. ``"31.72 ± 0.54"``.
    Conditions keep their categorical order, else order of first appearance.
    ``table.xs("mean ± SD", axis=1, level="statistic")`` gives the printable
    table.
    """
    _require_frame(df)
    outcomes = _as_list(outcomes, "outcomes")
    _require_columns(df, [condition, *outcomes])
    _require_numeric(df, outcomes)
    _require_no_null_keys(df, [condition])
    conditions = _levels(df[condition])
    if not conditions:
        raise ValueError(f"column {condition!r} has no values")

    grouped = df.groupby(condition, sort=False, observed=True)[outcomes]
    means = grouped.mean()
    sds = grouped.std(ddof=1)
    counts = grouped.count()

    columns = pd.MultiIndex.from_product(
        [conditions, [MEAN_SD, "mean", "sd", "n"]], names=["condition", "statistic"]
    )
    table = pd.DataFrame(index=pd.Index(outcomes, name="outcome"), columns=columns, dtype=object)
    for c in conditions:
        for o in outcomes:
            m = float(means.at[c, o])
            s = float(sds.at[c, o])
            n = int(counts.at[c, o])
            text = mean_sd_text(m, s, sd_digits)
            table.loc[o, (c, MEAN_SD)] = text
            table.loc[o, (c, "mean")] = m
            table.loc[o, (c, "sd")] = s
            table.loc[o, (c, "n")] = n
    for c in conditions:
        table[(c, "mean")] = table[(c, "mean")].astype(float)
        table[(c, "sd")] = table[(c, "sd")].astype(float)
        table[(c, "n")] = table[(c, "n")].astype(int)
    return table


def complete_subjects(
    df: pd.DataFrame,
    outcomes: str | Sequence[str],
    subject: str = "subject",
    condition: str = "condition",
    conditions: Sequence[Any] | None = None,
) -> tuple[pd.DataFrame, list[dict[str, Any]]]:
    """Keep only subjects with a non-NaN value of every outcome in every condition.

    ``conditions`` defaults to all conditions present in ``df``.  Rows of
    other conditions are kept unchanged for retained subjects.

    Returns ``(filtered_df, excluded)``; ``excluded`` holds one dict per
    dropped subject: ``{"subject", "missing": [(condition, outcome), ...],
    "reason": str}``, where the reason names the missing condition/outcome
    cells (``"no row"`` when the subject has no row for that condition).
    """
    _require_frame(df)
    outcomes = _as_list(outcomes, "outcomes")
    _require_columns(df, [subject, condition, *outcomes])
    _require_numeric(df, outcomes)
    _require_no_null_keys(df, [subject, condition])
    _require_unique_pairs(df, subject, condition)
    if conditions is None:
        required = _levels(df[condition])
    else:
        required = list(conditions)
        if not required:
            raise ValueError("conditions: at least one condition is required")

    indexed = df.set_index([subject, condition])
    excluded: list[dict[str, Any]] = []
    keep: list[Any] = []
    for s in _levels(df[subject]):
        missing: list[tuple[Any, str]] = []
        parts: list[str] = []
        for c in required:
            if (s, c) not in indexed.index:
                missing.extend((c, o) for o in outcomes)
                parts.append(f"condition {c!r}: no row")
                continue
            row = indexed.loc[(s, c), outcomes]
            absent = [o for o in outcomes if pd.isna(row[o])]
            if absent:
                missing.extend((c, o) for o in absent)
                parts.append(f"condition {c!r}: missing {', '.join(repr(o) for o in absent)}")
        if missing:
            excluded.append({"subject": s, "missing": missing, "reason": "; ".join(parts)})
        else:
            keep.append(s)
    filtered = df[df[subject].isin(keep)].copy()
    return filtered, excluded


def sphericity(
    df: pd.DataFrame, outcome: str, subject: str = "subject", condition: str = "condition"
) -> dict[str, Any]:
    """Mauchly's test of sphericity and the Greenhouse-Geisser and Huynh-Feldt epsilons.

    With S the sample covariance (ddof 1) of the k conditions over n subjects, C a k x (k-1)
    matrix of orthonormal contrasts and lambda_1..lambda_p (p = k - 1) the eigenvalues of C'SC:

        W      = prod(lambda) / mean(lambda)^p                       (Mauchly 1940)
        chi2   = -(n - 1) rho ln W,  rho = 1 - (2p^2 + p + 2) / (6 p (n - 1)),  df = p(p+1)/2 - 1
        p      = P1 + w2 (P2 - P1),  P1 = P(chi2_df > chi2), P2 = P(chi2_{df+4} > chi2),
                 w2 = (p+2)(p-1)(p-2)(2p^3 + 6p^2 + 3k + 2) / (288 ((n-1) p rho)^2)
                 (the second-order approximation of R's mauchly.test and SPSS)
        eps_GG = (sum lambda)^2 / (p sum lambda^2)                   (Greenhouse & Geisser 1959)
        eps_HF = min(1, (n p eps_GG - 2) / (p (n - 1 - p eps_GG)))   (Huynh & Feldt 1976; 1 when
                 the denominator is not positive)

    Two conditions: W = 1, eps = 1, no test (NaN).  Fewer subjects than conditions (n - 1 < p):
    W and its p are NaN (C'SC is singular); the epsilons are still given.  No variation between
    conditions within subjects (sqrt(max lambda) <= DEGENERATE_RTOL max|y|, e.g. constant data):
    every statistic NaN and the reason in ``note`` ('' otherwise).

    Returns a dict with keys ``mauchly_w, mauchly_chi2, mauchly_df, mauchly_p, eps_gg, eps_hf, note``.
    """
    return _sphericity(_wide_complete(df, outcome, subject, condition).to_numpy())


def repeated_measures_anova(
    df: pd.DataFrame, outcome: str, subject: str = "subject", condition: str = "condition"
) -> dict[str, Any]:
    """One-way repeated-measures ANOVA with sphericity corrections, effect sizes and Friedman.

    For n subjects x a conditions, y_ij with subject means m_i, condition means m_j, grand mean m:
    SS_cond = n sum_j (m_j - m)^2, SS_subj = a sum_i (m_i - m)^2, residuals
    e_ij = y_ij - m_i - m_j + m, SS_error = sum e_ij^2; F = (SS_cond / df_num) / (SS_error / df_den)
    with df_num = a - 1, df_den = (a - 1)(n - 1), p = P(F_{df_num, df_den} > F).
    Corrected: df * eps and p from F with those df, for eps_GG and eps_HF (:func:`sphericity`).
    ``p_used`` is p_gg when sphericity is rejected (module docstring), else p; ``correction_used``
    says which ('Greenhouse-Geisser' or 'none').
    Effect sizes: eta2_partial = SS_cond / (SS_cond + SS_error); eta2_generalized =
    SS_cond / (SS_cond + SS_subj + SS_error) (Olejnik & Algina 2003, one within factor).
    Normality: Shapiro-Wilk on the residuals e_ij; when it fails, Friedman's chi2 and p
    (``scipy.stats.friedmanchisquare``, 3 or more conditions) are given, else NaN.
    Degenerate outcome (module docstring): within-subject SD sqrt(sum (y_ij - m_i)^2 / (n a)) or
    residual SD sqrt(SS_error / (n a)) <= DEGENERATE_RTOL max|y| gives NaN statistics and the
    reason in ``note`` ('' otherwise).  Data must be complete; use :func:`complete_subjects` first.

    Returns a dict with keys ``outcome, n_subjects, n_conditions, F, df_num, df_den, p,
    mauchly_w, mauchly_chi2, mauchly_df, mauchly_p, sphericity_rejected, eps_gg, df_num_gg,
    df_den_gg, p_gg, eps_hf, df_num_hf, df_den_hf, p_hf, correction_used, p_used, eta2_partial,
    eta2_generalized, shapiro_w, shapiro_p, normal, friedman_chi2, friedman_p, note``.
    """
    wide = _wide_complete(df, outcome, subject, condition)
    y = wide.to_numpy()
    n, a = y.shape
    nan = float("nan")
    out: dict[str, Any] = {"outcome": outcome, "n_subjects": int(n), "n_conditions": int(a)}
    df_num, df_den = a - 1, (a - 1) * (n - 1)
    grand = y.mean()
    within = y - y.mean(axis=1, keepdims=True)
    resid = within - y.mean(axis=0) + grand
    ss_cond = n * float(((y.mean(axis=0) - grand) ** 2).sum())
    ss_subj = a * float(((y.mean(axis=1) - grand) ** 2).sum())
    ss_error = float((resid**2).sum())
    note = ""
    if _tiny(np.sqrt((within**2).sum() / y.size), y):
        note = (f"constant within every subject (within-subject SD <= {DEGENERATE_RTOL:g} x max |value|): "
                "no test")
    elif _tiny(np.sqrt(ss_error / y.size), y):
        note = (f"zero error variance (residual SD <= {DEGENERATE_RTOL:g} x max |value|: every subject "
                "changes by the same amount): no test")
    if note:
        keys = ("F", "p", "mauchly_w", "mauchly_chi2", "mauchly_p", "eps_gg", "df_num_gg", "df_den_gg",
                "p_gg", "eps_hf", "df_num_hf", "df_den_hf", "p_hf", "p_used", "eta2_partial",
                "eta2_generalized", "shapiro_w", "shapiro_p", "friedman_chi2", "friedman_p")
        out.update({k: nan for k in keys})
        out.update(df_num=float(df_num), df_den=float(df_den), mauchly_df=nan, sphericity_rejected=False,
                   correction_used="", normal=False, note=note)
        return out
    f_value = (ss_cond / df_num) / (ss_error / df_den)
    sph = _sphericity(y)
    out.update(F=float(f_value), df_num=float(df_num), df_den=float(df_den),
               p=float(stats.f.sf(f_value, df_num, df_den)), **sph)
    for tag in ("gg", "hf"):
        eps = sph[f"eps_{tag}"]
        out[f"df_num_{tag}"], out[f"df_den_{tag}"] = eps * df_num, eps * df_den
        out[f"p_{tag}"] = float(stats.f.sf(f_value, eps * df_num, eps * df_den))
    rejected = bool(sph["mauchly_p"] < SPHERICITY_ALPHA) or (a > 2 and np.isnan(sph["mauchly_p"]))
    out.update(sphericity_rejected=rejected, correction_used="Greenhouse-Geisser" if rejected else "none",
               p_used=out["p_gg"] if rejected else out["p"],
               eta2_partial=ss_cond / (ss_cond + ss_error),
               eta2_generalized=ss_cond / (ss_cond + ss_subj + ss_error))
    w, p_norm = _shapiro(resid.ravel())
    normal = not p_norm < NORMALITY_ALPHA
    out.update(shapiro_w=w, shapiro_p=p_norm, normal=normal, friedman_chi2=nan, friedman_p=nan)
    if not normal and a >= 3:
        res = stats.friedmanchisquare(*y.T)
        out.update(friedman_chi2=float(res.statistic), friedman_p=float(res.pvalue))
    out["note"] = ""
    return out


def posthoc_vs_reference(
    df: pd.DataFrame,
    outcome: str,
    subject: str = "subject",
    condition: str = "condition",
    reference: Any = None,
    ci_level: float = 0.95,
) -> pd.DataFrame:
    """Paired two-tailed t-tests of each condition against ``reference``, with effect sizes.

    For each condition c != reference, d_i = y_{i,c} - y_{i,ref} over the n subjects, mean d and
    sd s (ddof 1): t = d / (s / sqrt(n)), df = n - 1 (``scipy.stats.ttest_rel``); p unadjusted
    (see :func:`adjust_p`); CI of the mean difference d -/+ t_{(1+ci_level)/2, n-1} s / sqrt(n);
    Cohen's d_z = d / s = t / sqrt(n); percent_change = 100 d / |mean_ref| (NaN for a zero
    reference mean).  Shapiro-Wilk on d_i; when normality fails (module docstring) the Wilcoxon
    signed-rank statistic and p (``scipy.stats.wilcoxon``, two-sided) are given, else NaN.  When s
    <= DEGENERATE_RTOL max|y| (every subject has the same difference) t, p, CI and d_z are NaN and
    ``note`` says why.  Data must be complete; use :func:`complete_subjects` first.

    Returns one row per non-reference condition (condition order) with columns ``condition,
    reference, n, mean, mean_reference, mean_diff, percent_change, ci_low, ci_high, t, df, p, d_z,
    shapiro_w, shapiro_p, normal, wilcoxon_w, wilcoxon_p, note``; ``mean_diff = mean -
    mean_reference``.
    """
    wide = _wide_complete(df, outcome, subject, condition)
    ci_level = _check_alpha(ci_level, "ci_level")
    if reference is None:
        raise ValueError(f"reference: name the reference level of column {condition!r}")
    if reference not in wide.columns:
        raise ValueError(
            f"reference {reference!r} is not a level of column {condition!r}; "
            f"levels: {list(wide.columns)}"
        )
    ref = wide[reference].to_numpy()
    nan = float("nan")
    rows = []
    for c in wide.columns:
        if c == reference:
            continue
        y = wide[c].to_numpy()
        d = y - ref
        n = len(d)
        mean_ref = float(ref.mean())
        row = {"condition": c, "reference": reference, "n": int(n), "mean": float(y.mean()),
               "mean_reference": mean_ref, "mean_diff": float(d.mean()),
               "percent_change": 100.0 * float(d.mean()) / abs(mean_ref) if mean_ref != 0 else nan,
               "ci_low": nan, "ci_high": nan, "t": nan, "df": int(n - 1), "p": nan, "d_z": nan,
               "shapiro_w": nan, "shapiro_p": nan, "normal": False, "wilcoxon_w": nan,
               "wilcoxon_p": nan, "note": ""}
        sd = float(d.std(ddof=1))
        if _tiny(sd, np.concatenate([y, ref])):
            row["note"] = (f"the same difference for every subject (SD of the differences <= "
                           f"{DEGENERATE_RTOL:g} x max |value|): no test")
            rows.append(row)
            continue
        res = stats.ttest_rel(y, ref)
        half = stats.t.ppf(0.5 + ci_level / 2.0, n - 1) * sd / np.sqrt(n)
        w, p_norm = _shapiro(d)
        row.update(t=float(res.statistic), p=float(res.pvalue), d_z=float(d.mean()) / sd,
                   ci_low=float(d.mean() - half), ci_high=float(d.mean() + half),
                   shapiro_w=w, shapiro_p=p_norm, normal=not p_norm < NORMALITY_ALPHA)
        if not row["normal"]:
            wres = stats.wilcoxon(y, ref)
            row.update(wilcoxon_w=float(wres.statistic), wilcoxon_p=float(wres.pvalue))
        rows.append(row)
    return pd.DataFrame(rows)


def rm_correlation(
    df: pd.DataFrame,
    x: str,
    y: str,
    subject: str = "subject",
    ci_level: float = 0.95,
) -> dict[str, Any]:
    """Repeated-measures correlation (Bakdash & Marusich 2017, R package rmcorr).

    Fits the ANCOVA ``y ~ subject (factor) + x`` by least squares, i.e. one
    common slope with a separate intercept per subject.  With
    SS_measure = RSS(y ~ subject) - RSS(y ~ subject + x) and
    SS_error = RSS(y ~ subject + x):

        r_rm  = sign(slope) * sqrt(SS_measure / (SS_measure + SS_error))
        df    = N - k - 1            (N observations, k subjects)
        t     = r_rm * sqrt(df / (1 - r_rm**2)),  p two-tailed from t_df
        CI    = tanh(atanh(r_rm) -/+ z_{(1+ci_level)/2} / sqrt(df - 1))

    The CI is Fisher z with effective sample size df + 2 (rmcorr >= 0.5.4;
    older versions used df, giving wider intervals).  Rows with NaN in x or y
    are dropped.

    Returns a dict with keys ``r, df, p, ci_low, ci_high, ci_level, slope,
    ss_measure, ss_error, n_obs, n_subjects``.
    """
    _require_frame(df)
    _require_columns(df, [subject, x, y])
    if x == y:
        raise ValueError(f"x and y must be different columns, both are {x!r}")
    _require_numeric(df, [x, y])
    _require_no_null_keys(df, [subject])
    ci_level = _check_alpha(ci_level, "ci_level")
    data = df[[subject, x, y]].dropna(subset=[x, y])
    codes, subjects = pd.factorize(data[subject], sort=False)
    n_obs, k = len(data), len(subjects)
    if k < 2:
        raise ValueError(f"column {subject!r}: need at least 2 subjects, got {k}")
    dof = n_obs - k - 1
    if dof < 1:
        raise ValueError(
            f"column {subject!r}: {n_obs} observations from {k} subjects leave "
            f"df = N - k - 1 = {dof}; need repeated observations per subject"
        )
    xv = data[x].to_numpy(float)
    yv = data[y].to_numpy(float)
    dummies = np.zeros((n_obs, k))
    dummies[np.arange(n_obs), codes] = 1.0

    def rss(design: np.ndarray) -> tuple[np.ndarray, float]:
        beta, *_ = np.linalg.lstsq(design, yv, rcond=None)
        resid = yv - design @ beta
        return beta, float(resid @ resid)

    # x must vary within at least one subject, otherwise the slope is undefined
    x_within = xv - (dummies @ (dummies.T @ xv / dummies.sum(axis=0)))
    if float(x_within @ x_within) <= 1e-12 * max(1.0, float(xv @ xv)):
        raise ValueError(f"column {x!r} does not vary within subjects; r_rm is undefined")

    beta_full, ss_error = rss(np.column_stack([dummies, xv]))
    _, rss_reduced = rss(dummies)
    ss_measure = max(rss_reduced - ss_error, 0.0)
    slope = float(beta_full[-1])
    total = ss_measure + ss_error
    if total <= 0.0:
        raise ValueError(f"column {y!r} does not vary within subjects; r_rm is undefined")
    r = float(np.sign(slope) * np.sqrt(ss_measure / total))
    if abs(r) >= 1.0:
        p = 0.0
    else:
        t = r * np.sqrt(dof / (1.0 - r * r))
        p = float(2.0 * stats.t.sf(abs(t), dof))
    ci_low, ci_high = _fisher_ci(r, dof + 2, ci_level)
    return {
        "r": r,
        "df": int(dof),
        "p": p,
        "ci_low": ci_low,
        "ci_high": ci_high,
        "ci_level": ci_level,
        "slope": slope,
        "ss_measure": ss_measure,
        "ss_error": ss_error,
        "n_obs": int(n_obs),
        "n_subjects": int(k),
    }


def pearson(df: pd.DataFrame, x: str, y: str, ci_level: float = 0.95) -> dict[str, Any]:
    """Pearson correlation for one (x, y) pair per subject.

    r = sum(dx dy) / sqrt(sum(dx^2) sum(dy^2)); p two-tailed from
    t = r sqrt((n-2)/(1-r^2)) with df = n - 2 (``scipy.stats.pearsonr``);
    CI = tanh(atanh(r) -/+ z_{(1+ci_level)/2} / sqrt(n - 3)) (NaN for n <= 3).
    Rows with NaN in x or y are dropped.

    Returns a dict with keys ``r, p, ci_low, ci_high, ci_level, df, n``.
    """
    _require_frame(df)
    _require_columns(df, [x, y])
    _require_numeric(df, [x, y])
    ci_level = _check_alpha(ci_level, "ci_level")
    data = df[[x, y]].dropna()
    n = len(data)
    if n < 3:
        raise ValueError(f"columns {x!r}/{y!r}: need at least 3 complete pairs, got {n}")
    for c in (x, y):
        if data[c].nunique() < 2:
            raise ValueError(f"column {c!r} is constant; the correlation is undefined")
    res = stats.pearsonr(data[x].to_numpy(float), data[y].to_numpy(float))
    r = float(res.statistic)
    ci_low, ci_high = _fisher_ci(r, n, ci_level)
    return {
        "r": r,
        "p": float(res.pvalue),
        "ci_low": ci_low,
        "ci_high": ci_high,
        "ci_level": ci_level,
        "df": int(n - 2),
        "n": int(n),
    }


def pareto_front(df: pd.DataFrame, objectives: str | Sequence[str]) -> pd.DataFrame:
    """Mark Pareto-dominated rows; all objectives are minimised.

    Row i is dominated if some row j is <= in every objective and < in at
    least one.  Identical points do not dominate each other.

    Returns a copy of ``df`` (original index kept) with a boolean column
    ``"dominated"``, sorted (stable) by the objectives in the given order, i.e.
    by the first objective with ties broken by the next ones.
    """
    _require_frame(df)
    objectives = _as_list(objectives, "objectives")
    _require_columns(df, objectives)
    _require_numeric(df, objectives)
    if "dominated" in objectives:
        raise ValueError("an objective column may not be named 'dominated'")
    for c in objectives:
        n = int(df[c].isna().sum())
        if n:
            raise ValueError(f"column {c!r} has {n} missing value(s)")
    values = df[objectives].to_numpy(float)
    le = (values[None, :, :] <= values[:, None, :]).all(axis=2)  # le[i, j]: j <= i everywhere
    lt = (values[None, :, :] < values[:, None, :]).any(axis=2)  # lt[i, j]: j < i somewhere
    dominated = (le & lt).any(axis=1)
    out = df.copy()
    out["dominated"] = dominated
    return out.sort_values(objectives, kind="mergesort")
