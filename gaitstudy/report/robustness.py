"""Robustness of the family's decisions across the starts of a study with ``starts`` (the report's
robustness section): does a finding hold whatever local optimum each start found?

A job's summary.json lists one attempt per solved start (label = the start's name, with its objective
and outcomes) and ``skipped_starts`` (a start whose solve equals an earlier one's, which takes that
start's values).  For each start s the analysed rows (analysis.rows: the per-job best optima) get the
family's outcomes of start s's optimum; a job whose start s failed has none, so its subject leaves
the tests of s (complete subjects only, as in the main tests).  The family is tested again with the
same conditions, reference, alpha and correction.  Per decision (tables.hypothesis_tests: the ANOVA's
'significant' per outcome, the post-hoc 'flagged' per outcome and condition):

  decision     made on the per-job best optima (the report's own tests)
  <start>      made on start s's optima ('n/a' where s gives no test)
  agreement    the fraction of starts whose decision equals the best's
  robust       every start agrees with the best

Per outcome of the family: the between-start spread of each analysed job (max - min over its
successful starts), its median and maximum over the jobs, beside the largest absolute post-hoc mean
difference from the reference (the between-condition difference it must stay well below).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from . import statistics as st
from . import tables
from .against import decisions_of
from .results import StudyResults

DECISION_COLUMNS = ["test", "outcome", "condition", "decision", "agreement", "robust"]
SPREAD_COLUMNS = ["outcome", "unit", "jobs", "start_spread_median", "start_spread_max", "largest_difference"]


@dataclass
class Robustness:
    """The starts, the decisions (DECISION_COLUMNS with a column per start) and the spread table."""

    starts: list[str]
    decisions: pd.DataFrame
    spread: pd.DataFrame

    @property
    def not_robust(self) -> set:
        """{(test, outcome, condition)} of the decisions some start does not share."""
        return {(r.test, r.outcome, r.condition) for r in self.decisions.itertuples() if not r.robust}


def start_names(results: StudyResults) -> list[str]:
    """The starts of the study (study.json's job specs), in their order; [] without ``starts``."""
    for spec in results.specs.values():
        if spec.get("starts"):
            return [s["name"] for s in spec["starts"]]
    return []


def start_values(summary: dict, start: str, outcomes: list[str]) -> dict | None:
    """The family's outcomes of ``start``'s optimum in a job's summary, or None (failed, not run)."""
    by_label = {a["label"]: a for a in summary.get("attempts") or []}
    same = {s["label"]: s["same_as"] for s in summary.get("skipped_starts") or []}
    attempt = by_label.get(same.get(start, start))
    if attempt is None or not attempt.get("success"):
        return None
    return {o: attempt.get("outcomes", {}).get(o, np.nan) for o in outcomes}


def _start_tables(results: StudyResults, analysis: tables.Analysis, starts: list[str]) -> dict:
    """{start: the family's outcomes of that start's optimum per analysed row (NaN: it failed)}."""
    out = {}
    for start in starts:
        values = [start_values(results.summaries.get(job_id, {}), start, analysis.outcomes)
                  for job_id in analysis.rows["job_id"]]
        out[start] = pd.DataFrame([v or dict.fromkeys(analysis.outcomes, np.nan) for v in values],
                                  index=analysis.rows.index, columns=analysis.outcomes, dtype=float)
    return out


def _rows_of_start(analysis: tables.Analysis, values: pd.DataFrame) -> pd.DataFrame:
    rows = analysis.rows.copy()
    rows[analysis.outcomes] = values
    rows, _ = st.complete_subjects(rows, analysis.outcomes, "subject", "condition", analysis.conditions)
    return rows


def robustness(results: StudyResults, analysis: tables.Analysis, tests: tables.Tests) -> Robustness | None:
    """The robustness of ``tests`` (the report's tests of ``analysis``) across the study's starts, or
    None for a study without ``starts`` or without tests."""
    starts = start_names(results)
    if not starts or tests.anova.empty:
        return None
    best = decisions_of(tests)
    values = _start_tables(results, analysis, starts)
    per_start = {s: decisions_of(tables.hypothesis_tests(replace(analysis, rows=_rows_of_start(analysis, values[s]))))
                 for s in starts}
    rows = []
    for key, (decision, _) in best.items():
        row = dict(zip(("test", "outcome", "condition"), key), decision="n/a" if decision is None else decision)
        agree = []
        for s in starts:
            other = per_start[s].get(key, (None, np.nan))[0]
            row[s] = "n/a" if other is None else other
            agree.append(other == decision)
        row.update(agreement=float(np.mean(agree)), robust=all(agree))
        rows.append(row)
    decisions = pd.DataFrame(rows, columns=DECISION_COLUMNS[:4] + starts + DECISION_COLUMNS[4:])
    return Robustness(starts, decisions, _spread(analysis, tests, values))


def _spread(analysis: tables.Analysis, tests: tables.Tests, values: dict) -> pd.DataFrame:
    out = []
    for outcome in analysis.outcomes:
        per_job = pd.concat([v[outcome] for v in values.values()], axis=1)
        spreads = (per_job.max(axis=1) - per_job.min(axis=1))[per_job.notna().any(axis=1)].to_numpy()
        diffs = tests.posthoc.loc[tests.posthoc["outcome"] == outcome, "mean_diff"].abs()
        out.append({"outcome": outcome, "unit": tables.outcome_unit(outcome), "jobs": len(spreads),
                    "start_spread_median": float(np.median(spreads)) if len(spreads) else np.nan,
                    "start_spread_max": float(np.max(spreads)) if len(spreads) else np.nan,
                    "largest_difference": float(diffs.max()) if len(diffs) else np.nan})
    return pd.DataFrame(out, columns=SPREAD_COLUMNS)
