"""Study tables: outcome definitions, mean ± SD per condition, Table IV, RM-ANOVA with post-hoc tests,
correlation, Pareto front, job counts, solver figures, termination (Table VIII analogue),
replicates and the best solutions of the final conditions of a replicated study (Table IX analogue,
muscle use); each as a DataFrame, written as CSV + Markdown.

Which rows are analysed (``select``): successful jobs only; conditions without any successful job are
dropped; with subjects, only subjects that have every tested outcome in every remaining condition are
kept (statistics.complete_subjects), and every other subject is listed with the reason.  Every other
table (descriptives, correlation) uses the same rows.  With replicates (docs/results-format.md) each
cell (subject x condition) is first reduced to its best successful replicate (lowest objective), so
replicates are never counted as subjects; ``replicate_table`` describes all of them per cell.

The family of tests (``select``): the outcomes given (the command line's ``--outcome``), else the
study.yaml ``analysis.outcomes``, else PRIMARY_OUTCOMES: the outcome kinds of chapter IV's Table IV
that the results have (peak hip flexion and extension angles, peak hip and knee joint contact forces,
the primary metabolic outcome PRIMARY_METABOLIC and the joint-moment asymmetry).  One metabolic
outcome only: at a fixed speed the cost of transport is the metabolic rate divided by a constant, the
same test twice.  alpha (default 0.05) and the correction (bonferroni | holm, default bonferroni)
come the same way.
ANOVA: one-way repeated measures per outcome (statistics.repeated_measures_anova: Mauchly's test,
Greenhouse-Geisser p used when sphericity is rejected); its ``p_used`` adjusted over the m tested
outcomes.  Post-hoc: paired two-tailed t-tests of each condition against the reference, p adjusted
over all m (a - 1) comparisons of the family.  Significant: adjusted p < alpha.  A degenerate outcome
(statistics module docstring) gets NaN and its reason, and is not counted in m.
A post-hoc difference is *flagged* (bold in Table IV) when it and the outcome's ANOVA are both
significant (chapter IV).
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from . import statistics as st
from .cycles import LEG_MUSCLES, MUSCLES, SIDE_ROWS, full_cycle, sides
from .results import ReportError, StudyResults, Trajectory

# (suffix, unit, normalisation) -- longest suffixes first.
UNIT_SUFFIXES = (
    ("_nm_per_bw_m", "N m/(BW m)", "moment divided by body weight m g and body height"),
    ("_nm_per_kg_m", "N m/(kg m)", "moment divided by body mass and body height"),
    ("_nm_per_kg", "N m/kg", "moment divided by body mass"),
    ("_n_per_kg", "N/kg", "force divided by body mass (Table IV's N/BW)"),
    ("_steps_per_min", "steps/min", ""),
    ("_j_per_kg", "J/kg", "energy per kg body mass"),
    ("_pct", "%", ""),
    ("_j_per_kg_m", "J/(kg m)", "energy per kg body mass and metre walked"),
    ("_w_per_kg", "W/kg", "power per kg body mass"),
    ("_m_per_s", "m/s", ""),
    ("_n2m2s", "N² m² s", "time integral of squared moment differences"),
    ("_bw", "BW", "force divided by body weight m g"),
    ("_nm", "N m", ""),
    ("_deg", "deg", ""),
    ("_rad", "rad", ""),
    ("_kg", "kg", ""),
    ("_s", "s", ""),
    ("_m", "m", ""),
    ("_n", "N", ""),
    ("_w", "W", ""),
    ("_j", "J", ""),
)
SIDE_NAMES = {"r": "right", "l": "left"}
# The statistics over a walk's intervals (walk.walk_outcomes: <outcome>_<statistic>).
INTERVAL_STATISTICS = {"mean": "mean", "sd": "SD", "min": "lowest", "max": "highest"}


def outcome_unit(name: str) -> str:
    """Unit of an outcome from its name: the suffix (UNIT_SUFFIXES), 'fraction' for within_sd_*
    and *_fraction (per side: *_fraction_r), '0 or 1' for within_sd_duration, '' if the name encodes
    none."""
    if name == "within_sd_duration":
        return "0 or 1"
    if name.startswith("within_sd_") or re.search(r"_fraction(_[rl])?$", name):
        return "fraction"
    for suffix, unit, _ in UNIT_SUFFIXES:
        if name.endswith(suffix):
            return unit
    statistic = _interval_statistic(name)
    return outcome_unit(statistic[0]) if statistic else ""


def _interval_statistic(name: str) -> tuple[str, str] | None:
    """(outcome, statistic) of a walk outcome '<outcome>_<statistic>' (INTERVAL_STATISTICS), else None."""
    m = re.fullmatch(r"(.+)_(" + "|".join(INTERVAL_STATISTICS) + ")", name)
    return (m[1], m[2]) if m else None


def outcome_definition(name: str) -> str:
    """What an outcome (or term_/weight_ column) measures, with its normalisation."""
    m = re.fullmatch(r"peak_jcf_(hip|knee)_([rl])_bw", name)
    if m:
        return f"peak {m[1]} joint contact force, {SIDE_NAMES[m[2]]} leg, in body weights"
    m = re.fullmatch(r"metabolic_rate_(\w+)_w_per_kg", name)
    if m:
        return f"mean metabolic rate over the cycle, {m[1]} model, per kg body mass, no basal rate"
    m = re.fullmatch(r"cost_of_transport_(\w+)_j_per_kg_m", name)
    if m:
        return f"metabolic cost of transport, {m[1]} model, per kg body mass and metre, no basal rate"
    m = re.fullmatch(r"peak_(hip|knee|ankle)_(flexion|extension|dorsiflexion|plantarflexion|adduction|abduction|"
                     r"internal_rotation|external_rotation)_([rl])_deg", name)
    if m:
        positive = m[2] in ("flexion", "dorsiflexion", "adduction", "internal_rotation") and m[1] != "knee"
        return (f"peak {m[1]} {m[2].replace('_', ' ')} angle, {SIDE_NAMES[m[3]]} side: the "
                f"{'largest' if positive else 'smallest'} angle over the cycle (model signs)")
    m = re.fullmatch(r"peak_(hip|knee)_force_([rl])_n_per_kg", name)
    if m:
        return (f"peak resultant {m[1]} intersegmental force, {SIDE_NAMES[m[2]]} leg, per kg body mass (the total "
                f"load across the joint, muscles included; not OpenSim's JointReaction load)")
    m = re.fullmatch(r"peak_grf_(vertical|propulsive|braking|medial|lateral)_([rl])_bw", name)
    if m:
        return f"peak {m[1]} ground reaction force on the {SIDE_NAMES[m[2]]} foot, in body weights"
    m = re.fullmatch(r"tracking_rms_(\w+)_deg", name)
    if m:
        return f"RMS difference of {m[1]} from the 3D tracking reference over the collocation points"
    m = re.fullmatch(r"peak_(hip|knee|ankle)_(\w+?)_moment_([rl])_nm_per_kg(_m)?", name)
    if m:
        return f"peak {m[1]} {m[2]} moment, {SIDE_NAMES[m[3]]} side, per kg{' and m height' if m[4] else ''}"
    m = re.fullmatch(r"(stance_fraction|cadence|step_length)_([rl])(_steps_per_min|_m)?", name)
    if m:
        what = {"stance_fraction": "fraction of the cycle in contact (vertical GRF > 0.02 BW)",
                "cadence": "60 / step time", "step_length": "heel-to-heel distance at heel strike"}[m[1]]
        return f"{what}, {SIDE_NAMES[m[2]]} side"
    m = re.fullmatch(r"cocontraction_vas_ham_([rl])_pct", name)
    if m:
        return (f"co-contraction index of vasti and hamstrings (eq 6.34) over the first 40 % of the "
                f"{SIDE_NAMES[m[1]]} cycle")
    m = re.fullmatch(r"prosthetic_ankle_work_(absorbed|returned)_j_per_kg", name)
    if m:
        return f"work {m[1]} by the prosthetic ankle per cycle, per kg body mass"
    fixed = {
        "asymmetry_rms_nm": "RMS hip and knee moment difference, right vs left half a cycle later: sqrt(eq 3.3 / T)",
        "within_sd_duration": "1 if the cycle duration lies within 1 SD of Winter's, else 0",
        "asymmetry_n2m2s": "hip and knee joint-moment asymmetry (eq 3.3): h/2 sum (M_right - M_left "
                           "half a cycle later)^2",
        "duration_s": "gait cycle duration",
        "speed_m_per_s": "walking speed",
        "mass_kg": "body mass",
        "height_m": "body height",
        "objective": "objective value: sum of weight x term",
        "ce_power_net_w_per_kg": "mean contractile-element power -F_ce v_ce over the cycle, all muscles, per kg "
                                 "body mass (negative: energy from an unresolved fast motion)",
        "ce_power_positive_w_per_kg": "mean positive part of the contractile-element power, per kg body mass",
        "ce_power_negative_w_per_kg": "mean negative part of the contractile-element power, per kg body mass",
        "peak_joint_velocity_rad_per_s": "largest joint angular velocity over the joints and the cycle",
        "swing_clearance_m": "swing clearance: lowest heel or toe height over the middle half of a swing",
        "scuff_fraction": "fraction of the swings whose clearance is below -1 mm (the foot scuffs the ground)",
        "missing_contact_fraction": "fraction of the (interval, side) pairs without alternating ground contact",
        "cycle_duration_s": "duration of an interval's gait cycle",
        "gain_p": "position gain Kp of the shared feedback (eq 6.29; N m/rad torque-driven, excitation per "
                  "optimal fibre length of muscle stretch muscle-driven)",
        "gain_d": "derivative gain Kd of the shared feedback (eq 6.29; N m s/rad torque-driven, excitation s "
                  "per optimal fibre length muscle-driven)",
        "noise_rms_nm": "RMS of the joint-moment noise over the points and joints",
    }
    if name in fixed:
        return fixed[name]
    m = re.fullmatch(r"swing_clearance_([rl])_m", name)
    if m:
        return f"{fixed['swing_clearance_m']}, {SIDE_NAMES[m[1]]} side"
    statistic = _interval_statistic(name)
    per_interval = outcome_definition(statistic[0]) if statistic else ""
    if per_interval:
        return f"{per_interval}; {INTERVAL_STATISTICS[statistic[1]]} over the walk's intervals"
    if name.startswith("within_sd_"):
        return f"fraction of the cycle within 1 SD of Winter's mean: {name[len('within_sd_'):]}"
    if name.startswith("term_"):
        return f"objective term {name[5:]} (unweighted)"
    if name.startswith("weight_"):
        return f"weight of objective term {name[7:]}"
    for suffix, _, normalisation in UNIT_SUFFIXES:
        if name.endswith(suffix) and normalisation:
            return normalisation
    return ""


def definitions_table(columns: Sequence[str]) -> pd.DataFrame:
    """outcome, unit, definition for each column name."""
    return pd.DataFrame({"outcome": list(columns), "unit": [outcome_unit(c) for c in columns],
                         "definition": [outcome_definition(c) for c in columns]})


# ---------------------------------------------------------------------------
# which rows are analysed
# ---------------------------------------------------------------------------


@dataclass
class Analysis:
    """The analysed rows (successful jobs of complete subjects, reference condition first), the family
    of tested ``outcomes``, every ``described`` outcome, the level and the correction (module docstring)."""

    rows: pd.DataFrame
    outcomes: list[str]
    conditions: list[str]
    reference: str | None
    repeated: bool
    excluded: list[dict] = field(default_factory=list)
    dropped_conditions: list[str] = field(default_factory=list)
    described: list[str] = field(default_factory=list)
    alpha: float = 0.05
    correction: str = "bonferroni"
    family_source: str = "given"


#: The default family (module docstring): patterns in this order, each matching outcome columns.
PRIMARY_METABOLIC = "cost_of_transport_umberger_j_per_kg_m"
PRIMARY_OUTCOMES = (r"peak_hip_(flexion|extension)\w*_deg", r"peak_jcf_(hip|knee)_[rl]_bw",
                    re.escape(PRIMARY_METABOLIC), r"asymmetry_n2m2s")


def default_family(results: StudyResults) -> list[str]:
    """The outcome columns matching PRIMARY_OUTCOMES, pattern by pattern, in table order."""
    columns = results.outcome_columns
    return [c for pattern in PRIMARY_OUTCOMES for c in columns if re.fullmatch(pattern, c)]


def _source(results: StudyResults) -> Path:
    """The file (summary.csv) or folder (jobs/) the table was read from, for error messages."""
    return results.path / ("summary.csv" if results.source == "summary.csv" else "jobs")


def _check_outcomes(results: StudyResults, outcomes: list[str], where: str) -> None:
    table = results.table
    unknown = [o for o in outcomes if o not in table.columns]
    if unknown:
        raise ReportError(f"{where}: no outcome column(s) {unknown}; available: {results.outcome_columns}")
    text = [o for o in outcomes if not pd.api.types.is_numeric_dtype(table[o])]
    if text:
        raise ReportError(f"{where}: column(s) {text} are not numeric")


def select(results: StudyResults, outcomes: Sequence[str] | None = None, alpha: float | None = None,
           correction: str | None = None) -> Analysis:
    """The rows, the family and its level and correction (module docstring; None: from study.yaml's
    analysis block, else the defaults)."""
    plan = results.plan
    if outcomes is not None:
        outcomes, source = list(outcomes), "given"
        _check_outcomes(results, outcomes, str(_source(results)))
    elif plan is not None and plan.outcomes is not None:
        outcomes, source = list(plan.outcomes), "study.yaml analysis.outcomes"
        _check_outcomes(results, outcomes, f"{results.path / 'study.yaml'}: analysis.outcomes (columns of "
                                           f"{_source(results)})")
    else:
        outcomes, source = default_family(results), "default primary set"
    alpha = alpha if alpha is not None else plan.alpha if plan is not None else 0.05
    correction = correction if correction is not None else plan.correction if plan is not None else "bonferroni"
    st.adjust_p([], correction)  # validates the name
    table = results.table
    ok = table[table["state"] == "ok"]
    if results.replicated:
        ok = ok.sort_values("objective", kind="mergesort").drop_duplicates(["subject", "condition"]).sort_index()
    conditions = [c for c in results.conditions() if c in set(ok["condition"])]
    dropped = [c for c in results.conditions() if c not in conditions]
    reference = results.reference_condition if results.reference_condition in conditions else None
    repeated = bool(ok["subject"].notna().any())
    rows = ok[ok["condition"].isin(conditions)]
    excluded: list[dict] = []
    if repeated:
        rows = rows[rows["subject"].notna()]
        if outcomes:
            rows, raw = st.complete_subjects(rows, outcomes, "subject", "condition", conditions)
            excluded = [{"subject": e["subject"], "reason": _reason(table, e)} for e in raw]
    order = {c: i for i, c in enumerate(conditions)}
    rows = rows.sort_values(["condition", "subject"] if repeated else ["condition"],
                            key=lambda s: s.map(order) if s.name == "condition" else s, kind="mergesort")
    described = outcomes + [c for c in results.outcome_columns if c not in outcomes
                            and pd.api.types.is_float_dtype(rows[c]) and rows[c].notna().any()]
    return Analysis(rows=rows.reset_index(drop=True), outcomes=outcomes, conditions=conditions,
                    reference=reference, repeated=repeated, excluded=excluded, dropped_conditions=dropped,
                    described=described, alpha=float(alpha), correction=correction, family_source=source)


def _reason(table: pd.DataFrame, excluded: dict) -> str:
    """Why a subject was excluded, naming the failed or missing job of each condition."""
    parts = []
    missing_by_condition: dict[Any, list[str]] = {}
    for condition, outcome in excluded["missing"]:
        missing_by_condition.setdefault(condition, []).append(outcome)
    for condition, absent in missing_by_condition.items():
        same = (table["subject"] == excluded["subject"]).fillna(False) & (table["condition"] == condition)
        jobs = table[same.astype(bool)]
        ok = jobs[jobs["state"] == "ok"]
        if jobs.empty:
            parts.append(f"{condition}: no result (job missing)")
        elif ok.empty:
            job = jobs.iloc[0]
            detail = f" ({job['status']})" if job["state"] == "failed" else ""
            parts.append(f"{condition}: job {job['job_id']} {job['state']}{detail}")
        else:
            parts.append(f"{condition}: job {ok.iloc[0]['job_id']} lacks {', '.join(absent)}")
    return "; ".join(parts)


# ---------------------------------------------------------------------------
# tables
# ---------------------------------------------------------------------------


def descriptive_table(analysis: Analysis) -> pd.DataFrame:
    """Mean, SD (ddof 1) and n of every described outcome (rows: the family first, then every other
    outcome with a value) per condition (columns '<condition> mean', '<condition> sd',
    '<condition> n'), plus the unit; a single job shows its values (SD NaN, n 1)."""
    if not analysis.described or analysis.rows.empty:
        return pd.DataFrame(columns=["outcome", "unit"])
    tab = st.describe(analysis.rows, analysis.described, "condition")
    out = pd.DataFrame({"outcome": analysis.described,
                        "unit": [outcome_unit(o) for o in analysis.described]})
    for c in analysis.conditions:
        for stat in ("mean", "sd", "n"):
            out[f"{c} {stat}"] = tab[(c, stat)].to_numpy()
    return out


def _mean_sd_cells(analysis: Analysis, outcomes: list[str], posthoc: pd.DataFrame | None) -> pd.DataFrame:
    """outcome, unit and a 'mean ± SD' column per condition; flagged post-hoc cells in bold."""
    text = st.describe(analysis.rows, outcomes, "condition").xs(st.MEAN_SD, axis=1, level="statistic")
    bold = set()
    if posthoc is not None and not posthoc.empty:
        bold = {(r.outcome, r.condition) for r in posthoc.itertuples() if r.flagged}
    out = pd.DataFrame({"outcome": outcomes, "unit": [outcome_unit(o) for o in outcomes]})
    for c in analysis.conditions:
        out[c] = [f"**{text.at[o, c]}**" if (o, c) in bold else text.at[o, c] for o in outcomes]
    return out


def descriptive_markdown(analysis: Analysis, posthoc: pd.DataFrame | None = None) -> str:
    """The descriptive table as 'mean ± SD' cells (statistics.mean_sd_text); flagged cells bold."""
    if not analysis.described or analysis.rows.empty:
        return "_no outcomes to describe_"
    return markdown(_mean_sd_cells(analysis, analysis.described, posthoc))


NOT_ROBUST = "†"


def table_iv(analysis: Analysis, tests: "Tests", not_robust: set = frozenset()) -> tuple[pd.DataFrame, str]:
    """Table IV of chapter IV for the family: (CSV frame, Markdown).

    Rows: the tested outcomes; per condition the 'mean ± SD' cell and '<condition> flagged'
    (post-hoc difference from the reference significant after a significant ANOVA: bold in the
    Markdown); last the ANOVA's adjusted p.  ``not_robust``: {(test, outcome, condition)} of
    decisions that some start does not share (robustness.py), marked NOT_ROBUST in the Markdown
    (post-hoc: the cell; ANOVA: its p).  Empty without a family or rows."""
    if not analysis.outcomes or analysis.rows.empty:
        return pd.DataFrame(columns=["outcome", "unit"]), "_no tested outcomes_"
    cells = _mean_sd_cells(analysis, analysis.outcomes, tests.posthoc)
    p_adj = tests.anova.set_index("outcome")["p_adjusted"] if not tests.anova.empty else pd.Series(dtype=float)
    shown = cells.assign(**{"ANOVA p (adjusted)": [
        f"{_fmt(p_adj.get(o, np.nan))} {NOT_ROBUST}" if ("anova", o, "") in not_robust else p_adj.get(o, np.nan)
        for o in analysis.outcomes]})
    for c in analysis.conditions:
        shown[c] = [f"{cell} {NOT_ROBUST}" if ("posthoc", o, c) in not_robust else cell
                    for o, cell in zip(analysis.outcomes, shown[c])]
    frame = cells.copy()
    flagged = set()
    if not tests.posthoc.empty:
        flagged = {(r.outcome, r.condition) for r in tests.posthoc.itertuples() if r.flagged}
    for c in analysis.conditions:
        frame[c] = frame[c].str.strip("*")
        frame[f"{c} flagged"] = [(o, c) in flagged for o in analysis.outcomes]
    frame["anova_p_adjusted"] = shown["ANOVA p (adjusted)"].to_numpy()
    return frame, markdown(shown)


def job_counts_table(results: StudyResults, analysis: Analysis) -> pd.DataFrame:
    """Per condition: jobs, successful, failed, missing and subjects analysed."""
    table = results.table
    rows = []
    conditions = results.conditions()
    if table["condition"].isna().any():
        conditions = conditions + [None]
    for c in conditions:
        jobs = table[table["condition"].isna()] if c is None else table[table["condition"] == c]
        used = analysis.rows[analysis.rows["condition"] == c] if c is not None else analysis.rows[:0]
        rows.append({"condition": "(unknown: no spec)" if c is None else c, "jobs": len(jobs),
                     "successful": int((jobs["state"] == "ok").sum()),
                     "failed": int((jobs["state"] == "failed").sum()),
                     "missing": int((jobs["state"] == "missing").sum()),
                     "analysed": len(used)})
    return pd.DataFrame(rows, columns=["condition", "jobs", "successful", "failed", "missing", "analysed"])


#: A successful replicate is "near the best" when its objective is within this fraction of the best's.
NEAR_BEST = 0.01


#: Outcome whose negative value marks an unresolved solution (outcomes.muscle_power).
NET_CE_POWER = "ce_power_net_w_per_kg"


def _resolved(jobs: pd.DataFrame) -> pd.DataFrame:
    """The jobs whose net contractile-element power is not negative (all where it is not reported)."""
    if NET_CE_POWER not in jobs.columns:
        return jobs
    return jobs[~(pd.to_numeric(jobs[NET_CE_POWER], errors="coerce") < 0)]


def replicate_table(results: StudyResults, screened: bool = False) -> pd.DataFrame:
    """Per cell (subject x condition, conditions in report order): replicates, successful ones, the best
    (lowest) objective and its job, and how many successful replicates lie within NEAR_BEST of it
    (objective <= best + NEAR_BEST |best|).  ``screened``: successful replicates with a negative net
    contractile-element power (NET_CE_POWER: energy from an unresolved fast motion) are no candidates,
    and a column 'unresolved' counts them."""
    columns = ["subject", "condition", "replicates", "successful", "best_objective", "within_1pct", "best_job_id"]
    columns += ["unresolved"] if screened else []
    table = results.table[results.table["condition"].notna()]
    order = {c: i for i, c in enumerate(results.conditions())}
    rows = []
    for (subject, condition), jobs in table.groupby(["subject", "condition"], dropna=False, sort=False):
        ok = jobs[jobs["state"] == "ok"].dropna(subset=["objective"])
        candidates = _resolved(ok) if screened else ok
        best = candidates.loc[candidates["objective"].idxmin()] if not candidates.empty else None
        near = 0 if best is None else (candidates["objective"]
                                       <= best["objective"] + NEAR_BEST * abs(best["objective"])).sum()
        rows.append({"subject": subject, "condition": condition, "replicates": len(jobs),
                     "successful": int((jobs["state"] == "ok").sum()),
                     "best_objective": np.nan if best is None else float(best["objective"]),
                     "within_1pct": int(near), "best_job_id": None if best is None else best["job_id"],
                     "unresolved": len(ok) - len(candidates)})
    out = pd.DataFrame(rows).reindex(columns=columns)
    out = out.sort_values(["condition", "subject"], key=lambda s: s.map(order) if s.name == "condition" else s,
                          kind="mergesort").reset_index(drop=True)
    return out if table["subject"].notna().any() else out.drop(columns="subject")


def termination_table(results: StudyResults) -> pd.DataFrame:
    """Table VIII analogue: jobs per solver status message (rows, sorted) and condition (columns, in
    report order), with a total; missing jobs are not counted, and skips ('skipped: guess job <id>
    failed') count as one status.  The status of a job whose reported attempt is one of the study's
    ``retry`` changes carries that attempt's label, e.g. 'Solve_Succeeded (retry 1)'."""
    done = results.table[results.table["state"] != "missing"]
    conditions = done["condition"].fillna("(unknown: no spec)")
    status = done["status"].astype(str).str.replace(r"^skipped: guess job \w+ failed$",
                                                    "skipped: guess job failed", regex=True)
    status = status + [_retry_suffix(results.summaries.get(job)) for job in done["job_id"]]
    counts = pd.crosstab(status, conditions)
    shown = [c for c in results.conditions() if c in counts.columns]
    counts = counts.reindex(columns=shown + [c for c in counts.columns if c not in shown])
    counts["total"] = counts.sum(axis=1)
    return counts.rename_axis(index="status", columns=None).reset_index()


def _retry_suffix(summary: dict | None) -> str:
    """' (retry k)' when the summary reports its k-th retry attempt (summary.json 'attempts',
    'chosen_attempt'), else ''."""
    summary = summary or {}
    attempts, chosen = summary.get("attempts") or [], summary.get("chosen_attempt")
    if not isinstance(chosen, int) or not 0 <= chosen < len(attempts) or not isinstance(attempts[chosen], dict):
        return ""
    label = str(attempts[chosen].get("label", ""))
    return f" ({label})" if label.startswith("retry") else ""


def final_conditions(results: StudyResults) -> list[str]:
    """Conditions (report order) that no job of the study warm-starts from: the last level of every
    ``guess`` chain, and every condition outside a chain.  A job's spec.json names its guess job by id
    (docs/results-format.md); that job's condition (summary.csv) is an intermediate step.  Only the
    specs of finished jobs are read, so a condition none of whose dependants has finished yet counts as
    final."""
    condition_of = dict(zip(results.table["job_id"], results.table["condition"]))
    guessed = {condition_of.get(spec.get("guess")) for spec in results.specs.values()}
    return [c for c in results.conditions() if c not in guessed]


def best_replicates(results: StudyResults) -> pd.DataFrame:
    """The screened replicate_table rows of the final conditions: per subject the best successful
    replicate whose net contractile-element power is not negative ('best_job_id', None where none is;
    'unresolved' counts the successes left out, as chapter V rejected solutions whose "knee and ankle
    accelerated very quickly")."""
    table = replicate_table(results, screened=True)
    return table[table["condition"].isin(final_conditions(results))].reset_index(drop=True)


METABOLIC_RATE = re.compile(r"metabolic_rate_(\w+)_w_per_kg")


def best_metabolic_table(results: StudyResults) -> pd.DataFrame:
    """Table IX analogue: per final condition (objective) and subject, the best successful replicate
    (best_replicates) with its mean metabolic rate by every original model (W/kg, no basal rate; the
    ``metabolic_rate_<model>_w_per_kg`` outcome columns, in table order), its objective, job_id and the
    number of unresolved successes left out."""
    best = best_replicates(results).rename(columns={"best_job_id": "job_id", "best_objective": "objective"})
    models = [c for c in results.outcome_columns if METABOLIC_RATE.fullmatch(c)]
    rates = results.table.set_index("job_id")[models]
    keys = [c for c in ("subject", "condition") if c in best.columns]
    out = best[keys].join(rates.reindex(best["job_id"]).reset_index(drop=True))
    return out.assign(objective=best["objective"], job_id=best["job_id"], unresolved=best["unresolved"])


def best_metabolic_markdown(table: pd.DataFrame) -> str:
    """best_metabolic_table laid out as the dissertation's Table IX: per subject a row per original
    model ('rated by': '<model> (W/kg)') and a column per final condition (the objective whose best
    solution is rated); bold: in each row the lowest rate, i.e. the solution that model rates
    cheapest (ties all bold).  Then the rows objective, unresolved and job_id of each column."""
    models = [c for c in table.columns if METABOLIC_RATE.fullmatch(c)]
    conditions = list(dict.fromkeys(table["condition"]))
    groups = (table.groupby("subject", dropna=False, sort=False) if "subject" in table.columns
              else [(None, table)])
    rows = []
    for subject, cells in groups:
        by_condition = cells.set_index("condition").reindex(conditions)
        lead = {} if subject is None else {"subject": subject}
        for c in models:
            rates = by_condition[c]
            lowest = rates.min()
            bold = {k: f"**{_fmt(v)}**" for k, v in rates.items() if v == lowest}
            rows.append({**lead, "rated by": f"{METABOLIC_RATE.fullmatch(c)[1]} (W/kg)", **rates.to_dict(), **bold})
        rows += [{**lead, "rated by": extra, **by_condition[extra].to_dict()}
                 for extra in ("objective", "unresolved", "job_id")]
    return markdown(pd.DataFrame(rows))


def muscle_use_table(best: pd.DataFrame, trajectories: Sequence[Trajectory]) -> pd.DataFrame:
    """Per best solution (a best_replicates row whose job folder holds one of ``trajectories``) and
    muscle of its prosthesis side (right for able-bodied models): the peak and the mean of the muscle's
    excitation (signal ``controls``, 0-1) over the collocation points of the full cycle (a half cycle
    mirrored), i.e. its maximum and its time average (rectangle rule).  Torque-driven solutions (no
    16-row controls) are left out."""
    by_job = {t.path.parent.name: t for t in trajectories}
    rows = []
    for cell in best.itertuples():
        traj = by_job.get(cell.best_job_id)
        if traj is None or "controls" not in traj.signals or traj.signals["controls"].shape[0] != len(MUSCLES):
            continue
        side = sides(traj)[0]
        controls = full_cycle(traj).signals["controls"][SIDE_ROWS["controls"][side]]
        for muscle, u in zip(LEG_MUSCLES, controls):
            rows.append({"subject": getattr(cell, "subject", None), "condition": cell.condition, "side": side,
                         "muscle": muscle, "peak_excitation": float(u.max()), "mean_excitation": float(u.mean()),
                         "job_id": cell.best_job_id})
    out = pd.DataFrame(rows, columns=["subject", "condition", "side", "muscle", "peak_excitation",
                                      "mean_excitation", "job_id"])
    return out if "subject" in best.columns else out.drop(columns="subject")


def excluded_table(analysis: Analysis) -> pd.DataFrame:
    return pd.DataFrame(analysis.excluded, columns=["subject", "reason"])


@dataclass
class Tests:
    """ANOVA per outcome, post-hoc tests (long form) and notes on what was not tested."""

    anova: pd.DataFrame
    posthoc: pd.DataFrame
    notes: list[str]


ANOVA_COLUMNS = ["outcome", "unit", "n_subjects", "n_conditions", "F", "df_num", "df_den", "p", "mauchly_w",
                 "mauchly_chi2", "mauchly_df", "mauchly_p", "sphericity_rejected", "eps_gg", "df_num_gg",
                 "df_den_gg", "p_gg", "eps_hf", "df_num_hf", "df_den_hf", "p_hf", "correction_used", "p_used",
                 "p_adjusted", "alpha", "correction", "significant", "eta2_partial", "eta2_generalized",
                 "shapiro_w", "shapiro_p", "normal", "friedman_chi2", "friedman_p", "note"]
POSTHOC_COLUMNS = ["outcome", "condition", "reference", "n", "mean", "mean_reference", "mean_diff",
                   "percent_change", "ci_low", "ci_high", "t", "df", "p", "p_adjusted", "significant", "d_z",
                   "shapiro_w", "shapiro_p", "normal", "wilcoxon_w", "wilcoxon_p", "anova_significant",
                   "flagged", "note"]


def hypothesis_tests(analysis: Analysis) -> Tests:
    """RM-ANOVA and post-hoc tests of the family, adjusted with the analysis' correction (module
    docstring)."""
    empty = Tests(pd.DataFrame(columns=ANOVA_COLUMNS), pd.DataFrame(columns=POSTHOC_COLUMNS), [])
    rows = analysis.rows
    if rows.empty:
        empty.notes.append("no tests: no successful jobs to analyse")
        return empty
    if not analysis.repeated:
        empty.notes.append("no repeated-measures tests: the study has no subjects")
        return empty
    if not analysis.outcomes:
        empty.notes.append("no tests: no outcome of the primary set in the results; declare the family in "
                           "study.yaml (analysis.outcomes) or give --outcome")
        return empty
    n_subjects = rows["subject"].nunique()
    if n_subjects < 2 or len(analysis.conditions) < 2:
        empty.notes.append(f"no repeated-measures tests: {n_subjects} complete subject(s) in "
                           f"{len(analysis.conditions)} condition(s); need at least 2 of each")
        return empty
    notes = []
    if analysis.reference is None:
        notes.append("no post-hoc tests: study.json names no reference condition among the analysed ones")
    anova, posthoc = [], []
    for outcome in analysis.outcomes:
        res = st.repeated_measures_anova(rows, outcome, "subject", "condition")
        anova.append({**res, "unit": outcome_unit(outcome)})
        if res["note"]:
            notes.append(f"{outcome}: {res['note']}")
        if analysis.reference is not None:
            ph = st.posthoc_vs_reference(rows, outcome, "subject", "condition", analysis.reference)
            ph.insert(0, "outcome", outcome)
            posthoc.append(ph)
    anova_df = pd.DataFrame(anova)
    anova_df["p_adjusted"] = st.adjust_p(anova_df["p_used"], analysis.correction)
    anova_df["alpha"], anova_df["correction"] = analysis.alpha, analysis.correction
    anova_df["significant"] = anova_df["p_adjusted"] < analysis.alpha
    if posthoc:
        posthoc_df = pd.concat(posthoc, ignore_index=True)
        posthoc_df["p_adjusted"] = st.adjust_p(posthoc_df["p"], analysis.correction)
        posthoc_df["significant"] = posthoc_df["p_adjusted"] < analysis.alpha
        posthoc_df["anova_significant"] = posthoc_df["outcome"].map(
            dict(zip(anova_df["outcome"], anova_df["significant"])))
        posthoc_df["flagged"] = posthoc_df["significant"] & posthoc_df["anova_significant"]
        notes += [f"{r.outcome} {r.condition}: {r.note}" for r in posthoc_df.itertuples() if r.note]
    else:
        posthoc_df = pd.DataFrame(columns=POSTHOC_COLUMNS)
    return Tests(anova_df[ANOVA_COLUMNS], posthoc_df[POSTHOC_COLUMNS], notes)


def _p(value: float) -> str:
    """A p-value cell: 4 significant digits, '< 0.0001' below."""
    if not np.isfinite(value):
        return ""
    return "< 0.0001" if value < 1e-4 else f"{value:.4g}"


def anova_markdown(tests: Tests) -> str:
    """Per outcome: F(df), p; Mauchly's W (p); GG and HF epsilon with p; the p used and its adjusted
    value; partial and generalised eta^2; Shapiro-Wilk p on the residuals and Friedman p; note."""
    if tests.anova.empty:
        return "_no ANOVA_"
    rows = []
    for r in tests.anova.itertuples():
        rows.append({"outcome": r.outcome, "F (df)": "" if np.isnan(r.F) else f"{r.F:.4g} ({r.df_num:g}, {r.df_den:g})",
                     "p": _p(r.p),
                     "Mauchly W (p)": "" if np.isnan(r.mauchly_w) else f"{r.mauchly_w:.3g} ({_p(r.mauchly_p)})",
                     "ε GG": r.eps_gg, "p GG": _p(r.p_gg), "ε HF": r.eps_hf, "p HF": _p(r.p_hf),
                     "correction": r.correction_used, "p used": _p(r.p_used),
                     f"p adjusted ({r.correction})": _p(r.p_adjusted),
                     "significant": r.significant, "η²p": r.eta2_partial, "η²G": r.eta2_generalized,
                     "Shapiro-Wilk p": _p(r.shapiro_p), "Friedman p": _p(r.friedman_p), "note": r.note})
    return markdown(pd.DataFrame(rows))


def posthoc_markdown(tests: Tests) -> str:
    """Long form: outcome, condition - reference, difference [95 % CI], % change, t (df), p,
    adjusted p, d_z, Shapiro-Wilk p, Wilcoxon p, note; flagged rows bold."""
    if tests.posthoc.empty:
        return "_no post-hoc tests_"
    rows = []
    for r in tests.posthoc.itertuples():
        ci = "" if np.isnan(r.ci_low) else f" [{_fmt(r.ci_low)}, {_fmt(r.ci_high)}]"
        cells = {"outcome": r.outcome, "comparison": f"{r.condition} - {r.reference}",
                 "difference [95 % CI]": f"{_fmt(r.mean_diff)}{ci}", "change %": _fmt(r.percent_change),
                 "t (df)": "" if np.isnan(r.t) else f"{r.t:.4g} ({r.df})", "p": _p(r.p),
                 f"p adjusted ({tests.anova['correction'].iloc[0]})": _p(r.p_adjusted),
                 "d_z": _fmt(r.d_z), "Shapiro-Wilk p": _p(r.shapiro_p), "Wilcoxon p": _p(r.wilcoxon_p),
                 "note": r.note}
        if r.flagged:
            cells = {k: f"**{v}**" if v and k != "note" else v for k, v in cells.items()}
        rows.append(cells)
    return markdown(pd.DataFrame(rows))


def correlation_table(results: StudyResults, analysis: Analysis, x: str, y: str,
                      ci_level: float = 0.95) -> pd.DataFrame:
    """Correlation of two columns over the analysed rows (the complete subjects of the other tables):
    repeated-measures (rmcorr) when some subject has several jobs, else Pearson (one value per
    subject, or a study without subjects).  ``subjects`` lists the subjects used."""
    for c in (x, y):
        if c not in results.table.columns:
            raise ReportError(f"{_source(results)}: no column {c!r} to correlate")
    rows = analysis.rows.dropna(subset=[x, y])
    with_subject = rows[rows["subject"].notna()]
    repeated = not with_subject.empty and with_subject.groupby("subject").size().max() > 1
    if repeated:
        res = st.rm_correlation(with_subject, x, y, "subject", ci_level)
        row = {"method": "repeated-measures correlation", **res}
    else:
        res = st.pearson(rows, x, y, ci_level)
        row = {"method": "Pearson", **res, "n_obs": res["n"],
               "n_subjects": int(rows["subject"].nunique()) if not with_subject.empty else np.nan}
    row.update(x=x, y=y, subjects=", ".join(str(s) for s in pd.unique(with_subject["subject"])))
    columns = ["x", "y", "method", "r", "ci_low", "ci_high", "ci_level", "p", "df", "slope", "n_obs",
               "n_subjects", "subjects"]
    return pd.DataFrame([row]).reindex(columns=columns)


def swept_weights(results: StudyResults) -> list[str]:
    """Factors named weight_<term> with more than one level among the successful jobs."""
    ok = results.table[results.table["state"] == "ok"]
    return [f for f in results.factors if f.startswith("weight_") and ok[f].nunique() > 1]


def pareto_table(results: StudyResults) -> pd.DataFrame | None:
    """Objective terms against each swept weight, per group (subject and the other factors).

    Only jobs with every swept weight factor set are on the front: a job outside it (the ABLE job of
    a ``within: {model: [TTA]}`` sweep) has no level and is left out, whatever weight it solved with.
    Weights are the numbers used by the solver (summary.json ``weights``, else the factor level);
    ``dominated`` marks points dominated within their group (all terms minimised,
    statistics.pareto_front); rows are ordered by group and weight.  None without swept weights.
    """
    swept = swept_weights(results)
    ok = results.table[results.table["state"] == "ok"]
    ok = ok[ok[swept].notna().all(axis=1)].copy()  # only the swept front: a job without the factor is not on it
    terms = [c for c in results.term_columns if ok[c].notna().all()]
    if not swept or len(terms) < 2 or ok.empty:
        return None
    for w in swept:
        used = [results.summaries.get(j, {}).get("weights", {}).get(w[len("weight_"):]) for j in ok["job_id"]]
        ok[w] = [pd.to_numeric(level, errors="coerce") if u is None else float(u)
                 for u, level in zip(used, ok[w])]
    groups = (["subject"] if ok["subject"].notna().any() else []) + \
             [f for f in results.factors if f not in swept]
    parts = []
    for _, group in (ok.groupby(groups, dropna=False, sort=False) if groups else [(None, ok)]):
        parts.append(st.pareto_front(group, terms))
    out = pd.concat(parts)
    out = out.sort_values(groups + swept, kind="mergesort")
    return out[groups + swept + terms + ["objective", "dominated", "job_id"]].reset_index(drop=True)


def solver_tables(results: StudyResults) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """(jobs per solver status, iteration and wall-time statistics, distinct solver/version records)."""
    done = results.table[results.table["state"] != "missing"]
    status = (done.groupby("status", sort=True)
              .agg(jobs=("job_id", "size"), successful=("state", lambda s: int((s == "ok").sum())))
              .reset_index())
    stats = []
    for column, unit in (("iterations", ""), ("wall_time_s", "s")):
        values = done[column].dropna()
        stats.append({"quantity": column, "n": len(values), "mean": values.mean(), "median": values.median(),
                      "min": values.min(), "max": values.max(), "total": values.sum(), "unit": unit})
    records: dict[tuple[str, str], int] = {}
    for summary in results.summaries.values():
        key = tuple(json.dumps(summary.get(k), sort_keys=True) for k in ("solver", "versions"))
        records[key] = records.get(key, 0) + 1
    versions = pd.DataFrame([{"solver": s, "versions": v, "jobs": n} for (s, v), n in records.items()],
                            columns=["solver", "versions", "jobs"])
    return status, pd.DataFrame(stats), versions


# ---------------------------------------------------------------------------
# writing
# ---------------------------------------------------------------------------


def _fmt(value: Any) -> str:
    """Markdown cell text: '' for missing, yes/no, integers as such, floats to 4 significant digits."""
    if value is None or value is pd.NA or (isinstance(value, float) and np.isnan(value)):
        return ""
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return f"{float(value):.4g}"
    return str(value)


def markdown(df: pd.DataFrame) -> str:
    """A pipe table of ``df`` (index not shown); '|' in cells is escaped."""
    header = [str(c) for c in df.columns]
    lines = ["| " + " | ".join(h.replace("|", "\\|") for h in header) + " |",
             "|" + "|".join(" --- " for _ in header) + "|"]
    for row in df.itertuples(index=False):
        lines.append("| " + " | ".join(_fmt(v).replace("|", "\\|") for v in row) + " |")
    return "\n".join(lines)


def write_table(df: pd.DataFrame, directory: Path, stem: str, text: str | None = None) -> tuple[Path, Path]:
    """Write ``stem``.csv (full precision) and ``stem``.md (``text``, or the pipe table of ``df``)."""
    directory.mkdir(parents=True, exist_ok=True)
    csv_path, md_path = directory / f"{stem}.csv", directory / f"{stem}.md"
    df.to_csv(csv_path, index=False)
    md_path.write_text((markdown(df) if text is None else text) + "\n")
    return csv_path, md_path
