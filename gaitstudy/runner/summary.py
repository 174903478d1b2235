"""summary.csv: one row per job of the plan, from the verified job folders (columns in
docs/results-format.md); a folder that fails its checks has only its status 'damaged: <file>: <reason>'."""

from __future__ import annotations

import csv
import io
import math

from .plan import Plan
from .store import ResultStore, write_atomic

SOLVER_COLUMNS = ("status", "success", "iterations", "wall_time_s", "objective")


def summary_rows(plan: Plan, store: ResultStore) -> list[dict]:
    factors = [f.name for f in plan.study.factors]
    rows = []
    for job in plan.jobs:
        row = {"job_id": job.id, "task": job.spec["task"], "subject": job.subject,
               "condition": job.condition, **{f: job.spec["factors"][f] for f in factors}}
        if plan.study.replicates > 1:
            row["replicate"] = job.replicate
        summary, problem = store.verify(job.id, job.spec)
        if summary is None:
            row["status"] = "not run" if problem is None else f"damaged: {problem}"
        else:
            row.update({k: summary[k] for k in SOLVER_COLUMNS})
            row.update({f"term_{k}": v for k, v in summary["terms"].items()})
            row.update({f"weight_{k}": v for k, v in summary["weights"].items()})
            row.update(summary["outcomes"])
        rows.append(row)
    return rows


def write_summary_csv(plan: Plan, store: ResultStore) -> None:
    """summary.csv with the columns of every row (empty where a row has none, or for None and NaN).
    Written with the csv module: pandas would add 0.2 s of import to every run."""
    rows = summary_rows(plan, store)
    replicate = ["replicate"] if plan.study.replicates > 1 else []
    head = ["job_id", "task", "subject", "condition", *replicate, *[f.name for f in plan.study.factors],
            *SOLVER_COLUMNS]
    columns = list(dict.fromkeys(c for row in rows for c in row))
    terms = sorted(c for c in columns if c.startswith(("term_", "weight_")) and c not in head)
    rest = [c for c in columns if c not in head and c not in terms]
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    order = [*head, *terms, *rest]
    writer.writerow(order)
    for row in rows:
        writer.writerow([_cell(row.get(c)) for c in order])
    write_atomic(store.root / "summary.csv", buffer.getvalue())


def _cell(value) -> str:
    """A value as pandas' to_csv writes it (empty for None and NaN, repr for floats), except that an
    integer stays one in a column with empty cells (pandas wrote 392.0 there)."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    return repr(value) if isinstance(value, float) else str(value)
