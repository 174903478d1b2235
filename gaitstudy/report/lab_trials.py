"""A lab_trial study's results as the cost table of metabolic_comparison (Table V, figures 29-31).

One row per successful trial, metabolic model and joint (hip, knee, ankle, total): the subject and
trial type from the job's options (``trial.subject``, ``trial.type`` or '<speed> m/s <incline> %'),
the calculated cost of transport (outcomes cost_of_transport_<model>[_<joint>]_j_per_kg_m) and the
measured one (measured_cost_j_per_kg_m; NaN for a trial without gas files, which the correlation
leaves out and figure 29 still shows).
"""

from __future__ import annotations

import math

import pandas as pd

from ..lab.trial_type import trial_type
from ..metabolic_names import MODELS
from .metabolic_comparison import CALCULATED, COLUMNS, JOINTS, MEASURED, TOTAL
from .results import StudyResults


def trial_costs(results: StudyResults) -> tuple[pd.DataFrame, list[str]]:
    """(costs frame with metabolic_comparison.COLUMNS, notes on the trials left out)."""
    rows, notes = [], []
    for row in results.table.to_dict("records"):
        job = row["job_id"]
        if row.get("state") != "ok":
            notes.append(f"trial {row.get('condition')} ({job}) left out: {row.get('state')}, "
                         f"{row.get('status') or 'no result'}")
            continue
        trial = results.specs[job]["options"]["trial"]
        measured = row.get("measured_cost_j_per_kg_m")
        measured = math.nan if measured is None else float(measured)
        for model in MODELS:
            for joint in (*JOINTS, TOTAL):
                key = f"cost_of_transport_{model}_j_per_kg_m" if joint == TOTAL else \
                    f"cost_of_transport_{model}_{joint}_j_per_kg_m"
                rows.append({"subject": str(trial["subject"]), "trial": row["condition"],
                             "trial_type": trial_type(trial.get("type"), trial["speed_m_per_s"],
                                                         trial.get("incline_pct", 0.0)), "speed_m_per_s": float(trial["speed_m_per_s"]),
                             "incline_pct": float(trial.get("incline_pct", 0.0)), "model": model, "joint": joint,
                             CALCULATED: float(row[key]), MEASURED: measured})
    return pd.DataFrame(rows, columns=list(COLUMNS)), notes
