"""Two finished runs of one study compared (``gaitstudy report RUN --against OTHER``): the jobs whose
optimum differs and the decisions of the declared family that flip.

Jobs are matched by (condition, subject, replicate).  A matched job differs when it succeeded in one
run only, or when both succeeded and their objectives differ by more than
``objective_rtol * max(|J_run|, |J_other|)`` (default OBJECTIVE_RTOL: the same local optimum agrees to
IPOPT's tol 1e-8 far below it; a change of optimum moves the objective by 1e-3 or more in the studies
measured); a job in one run only is listed as missing in the other.  For each differing job the
family's outcomes of both runs are given.

Decisions are recomputed on the other run with this run's family, alpha and correction
(tables.hypothesis_tests): per outcome the ANOVA's 'significant', per outcome and condition the
post-hoc 'flagged' (significant after a significant ANOVA).  A decision flips when it differs, or when
it is made in one run and cannot be made in the other (no test: 'n/a').
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from . import tables
from .results import REPLICATE, StudyResults

OBJECTIVE_RTOL = 1e-4
KEY = ["condition", "subject", REPLICATE]
JOB_COLUMNS = ["condition", "subject", REPLICATE, "state", "state_other", "objective", "objective_other",
               "relative_difference", "difference"]
DECISION_COLUMNS = ["test", "outcome", "condition", "decision", "decision_other", "p_adjusted",
                    "p_adjusted_other", "flipped"]


@dataclass
class Against:
    """The differing jobs (JOB_COLUMNS, then each family outcome here and in the other run) and
    every decision of both runs (DECISION_COLUMNS)."""

    other: str
    jobs: pd.DataFrame
    decisions: pd.DataFrame
    matched: int

    @property
    def flips(self) -> pd.DataFrame:
        return self.decisions[self.decisions["flipped"]]


def _keyed(results: StudyResults) -> pd.DataFrame:
    """The job table indexed by KEY (a missing subject or replicate as -1, so keys compare equal)."""
    table = results.table.copy()
    if REPLICATE not in table.columns:
        table[REPLICATE] = np.nan
    table[["subject", REPLICATE]] = table[["subject", REPLICATE]].fillna(-1)
    return table.set_index(KEY)


def differing_jobs(run: StudyResults, other: StudyResults, outcomes: list[str],
                   objective_rtol: float = OBJECTIVE_RTOL) -> tuple[pd.DataFrame, int]:
    """(the differing jobs, the number of jobs in both runs); see the module docstring."""
    a, b = _keyed(run), _keyed(other)
    rows = []
    for key in a.index.union(b.index):
        here = a.loc[key] if key in a.index else None
        there = b.loc[key] if key in b.index else None
        state = "missing" if here is None else here["state"]
        state_other = "missing" if there is None else there["state"]
        objective = np.nan if here is None else float(here["objective"])
        objective_other = np.nan if there is None else float(there["objective"])
        difference = objective_other - objective
        scale = max(abs(objective), abs(objective_other))
        relative = abs(difference) / scale if scale > 0 else 0.0
        both_ok = state == state_other == "ok"
        if both_ok and not relative > objective_rtol:
            continue
        row = dict(zip(KEY, key), state=state, state_other=state_other, objective=objective,
                   objective_other=objective_other, relative_difference=relative if both_ok else np.nan,
                   difference=difference if both_ok else np.nan)
        for outcome in outcomes:
            row[outcome] = np.nan if here is None else here.get(outcome, np.nan)
            row[f"{outcome}_other"] = np.nan if there is None else there.get(outcome, np.nan)
        rows.append(row)
    columns = JOB_COLUMNS + [c for o in outcomes for c in (o, f"{o}_other")]
    matched = len(a.index.intersection(b.index))
    return pd.DataFrame(rows, columns=columns), matched


def decisions_of(tests: tables.Tests) -> dict:
    """{(test, outcome, condition): (decision or None where not tested, adjusted p)} of one run's
    tests ('anova' with condition '', 'posthoc')."""
    out = {}
    for r in tests.anova.itertuples():
        out[("anova", r.outcome, "")] = (bool(r.significant) if np.isfinite(r.p_adjusted) else None, r.p_adjusted)
    for r in tests.posthoc.itertuples():
        out[("posthoc", r.outcome, r.condition)] = (bool(r.flagged) if np.isfinite(r.p_adjusted) else None,
                                                    r.p_adjusted)
    return out


def decision_table(tests: tables.Tests, other_tests: tables.Tests) -> pd.DataFrame:
    """Every decision of either run side by side; 'n/a' where a run has no test."""
    here, there = decisions_of(tests), decisions_of(other_tests)
    rows = []
    for key in list(here) + [k for k in there if k not in here]:
        (d, p), (d_other, p_other) = here.get(key, (None, np.nan)), there.get(key, (None, np.nan))
        rows.append({"test": key[0], "outcome": key[1], "condition": key[2],
                     "decision": "n/a" if d is None else d, "decision_other": "n/a" if d_other is None else d_other,
                     "p_adjusted": p, "p_adjusted_other": p_other, "flipped": d != d_other})
    return pd.DataFrame(rows, columns=DECISION_COLUMNS)


def against(run: StudyResults, analysis: tables.Analysis, other: StudyResults,
            objective_rtol: float = OBJECTIVE_RTOL) -> Against:
    """Compare ``run`` (analysed as ``analysis``) with ``other``, analysed the same way."""
    if other.name != run.name:
        raise ValueError(f"{other.path}: a run of study {other.name!r}, not of {run.name!r}")
    other_analysis = tables.select(other, analysis.outcomes, analysis.alpha, analysis.correction)
    jobs, matched = differing_jobs(run, other, analysis.outcomes, objective_rtol)
    decisions = decision_table(tables.hypothesis_tests(analysis), tables.hypothesis_tests(other_analysis))
    return Against(str(other.path), jobs, decisions, matched)
