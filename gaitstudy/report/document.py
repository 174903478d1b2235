"""``write_report``: a study folder's tables, figures and report.md in ``<study>/report/``.

  report/report.md        study name, versions, date, solver summary, missing/failed jobs, the tables
                          inline and the figures embedded, with a note for everything skipped
  report/tables/*.csv|md  definitions, descriptives, table_iv, job_counts, excluded_subjects, anova,
                          posthoc, correlation, pareto, solver_status, solver_statistics, solver_versions,
                          termination (status x condition), replicates (with replicates); gait with
                          replicates: best_metabolic (Table IX analogue), muscle_use; noisy_gait over
                          several numbers of intervals: cycle_convergence (figure 45 analogue); a study
                          with ``starts``: robustness_decisions, robustness_spread (robustness.py); with
                          another run to compare (``other_run``): against_jobs, against_decisions
  report/figures/*.png    gait: joint_angles, joint_moments, grf, muscle_forces, joint_contact_forces,
                          stick_figure, figure18; noisy_gait: foot_clearance, walk_curves,
                          thigh_excitations, cycle_convergence (walks.py); gait3d: gait3d_figure16-25
                          (.png and .csv, gait3d_figures.py); other tasks: task_trajectories;
                          pareto_front; condition_comparison (the tested outcomes);
                          gait with replicates: best_joint_angles, best_excitations (figure 36 analogue)
  report/motion/*.mot     with motion=True: each analysed job's trajectory for OpenSim (mot.py)

The folder is written under a temporary name and renamed into place, replacing an older report.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Sequence
from datetime import UTC, datetime
from pathlib import Path

import pandas as pd

from gaitstudy import __version__

from . import figures, gait3d_figures, tables
from . import statistics as st
from .against import OBJECTIVE_RTOL, Against, against
from .lab_trials import trial_costs
from .metabolic_comparison import write_report as write_comparison
from .robustness import Robustness, robustness
from .mot import write_mot
from .series import load_series, series_figure
from .walks import WALK_FIGURES, convergence_figure, convergence_table, load_walk, walk_rows
from .results import (
    ReportError,
    StudyResults,
    Trajectory,
    load_study,
    load_trajectory,
    unfinished_jobs,
)

FIGURE_TITLES = {
    "joint_angles": "Joint angles over the gait cycle",
    "joint_moments": "Joint moments over the gait cycle",
    "grf": "Ground reaction forces over the gait cycle",
    "muscle_forces": "Muscle forces over the gait cycle",
    "joint_contact_forces": "Hip and knee joint contact forces over the gait cycle",
    "stick_figure": "Stick figures of one gait cycle",
    "figure18": "Mean curves per condition: joint angles, moments and GRFs (figure 18 analogue)",
    "condition_comparison": "Outcomes per condition (mean ± SD; *: significant against the reference)",
    "pareto_front": "Pareto front",
    "task_trajectories": "States and controls over time",
    "foot_clearance": "Heel and toe height over the cycle, mean ± SD over the simulated intervals (figure 44)",
    "walk_curves": "Joint angles and moments, mean ± SD over the simulated intervals (figure 47)",
    "cycle_convergence": "Objective and swing clearance against the number of simulated intervals (figure 45)",
    "thigh_excitations": "Vasti and hamstrings excitations, mean ± SD over the simulated intervals (figures 48-49)",
    "best_joint_angles": "Joint angles of the best solution of each final condition (figure 36 analogue)",
    "best_excitations": "Muscle excitations of the best solution of each final condition (figure 36 analogue)",
}


def write_report(study_dir: str | Path, outcomes: Sequence[str] | None = None,
                 correlation: tuple[str, str] | None = None, alpha: float | None = None,
                 motion: bool = False, correction: str | None = None,
                 other_run: str | Path | None = None) -> Path:
    """Write ``<study_dir>/report/`` and return the path of its report.md; with ``other_run`` (another
    run of the same study) also its comparison with that run (against.py; tables against_jobs and
    against_decisions).

    outcomes: the family of tested outcomes; alpha: its family-wise level; correction: 'bonferroni' or
    'holm' (each None: study.yaml's analysis block, else tables.PRIMARY_OUTCOMES, 0.05, bonferroni);
    correlation: an (x, y) pair of columns to correlate; motion: also export .mot files.
    Raises ReportError (a ValueError naming the file) for a folder that is not a study folder, an
    unknown outcome or correlation column, another run of another study; an existing report is left
    as it was.
    """
    if alpha is not None and not 0.0 < alpha < 1.0:
        raise ValueError(f"alpha must lie in (0, 1), got {alpha}")
    results = load_study(study_dir)
    analysis = tables.select(results, outcomes, alpha, correction)
    compared = against(results, analysis, load_study(other_run)) if other_run is not None else None
    final = results.path / "report"
    work = results.path / f".report.partial-{os.getpid()}"
    shutil.rmtree(work, ignore_errors=True)
    try:
        _write(results, work, analysis, correlation, motion, compared)
        old = results.path / f".report.old-{os.getpid()}"
        shutil.rmtree(old, ignore_errors=True)
        if final.exists():
            os.replace(final, old)
        os.replace(work, final)
        shutil.rmtree(old, ignore_errors=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return final / "report.md"


class _Doc:
    """report.md being assembled; links are relative to the report folder."""

    def __init__(self, root: Path):
        self.root, self.lines = root, []

    def add(self, *lines: str) -> None:
        self.lines.extend(lines)

    def table(self, df: pd.DataFrame, stem: str, text: str | None = None) -> None:
        csv_path, md_path = tables.write_table(df, self.root / "tables", stem, text)
        shown = text if text is not None else ("_none_" if df.empty else tables.markdown(df))
        self.add(shown, "",
                 f"Files: [{csv_path.name}](tables/{csv_path.name}), "
                 f"[{md_path.name}](tables/{md_path.name})", "")

    def notes(self, notes: Sequence[str]) -> None:
        if notes:
            self.add(*[f"- {n}" for n in notes], "")

    def figures(self, made: Sequence[tuple]) -> None:
        """Embed each (kind, path or None, notes) under its FIGURE_TITLES heading, then its notes."""
        for kind, path, figure_notes in made:
            if path is not None:
                self.add(f"### {FIGURE_TITLES[kind]}", "", f"![{FIGURE_TITLES[kind]}](figures/{path.name})", "")
            self.notes(figure_notes)


def _write(results: StudyResults, root: Path, analysis: tables.Analysis, correlation, motion: bool,
           compared: Against | None) -> None:
    root.mkdir(parents=True)
    (root / "figures").mkdir()
    doc = _Doc(root)
    table = results.table
    counts = table["state"].value_counts()
    doc.add(f"# Report: {results.name}", "",
            f"- report written {datetime.now(UTC):%Y-%m-%d %H:%M} UTC by gaitstudy {__version__}",
            f"- study run by gaitstudy {results.meta.get('gaitstudy_version', 'unknown')}, "
            f"created {results.meta.get('created_utc', 'unknown')}",
            f"- jobs: {len(table)} ({counts.get('ok', 0)} successful, {counts.get('failed', 0)} failed, "
            f"{counts.get('missing', 0)} missing)",
            f"- reference condition: {results.reference_condition or 'none'}",
            f"- results read from {results.source}"
            + (f": {results.source_note}" if results.source_note else ""),
            "")

    status, stats, versions = tables.solver_tables(results)
    doc.add("## Solver", "")
    doc.table(status, "solver_status")
    doc.table(stats, "solver_statistics")
    doc.table(versions, "solver_versions")
    doc.add("### Termination per condition (Table VIII analogue)", "",
            "Jobs per solver status message and condition (missing jobs not counted); "
            "'(retry k)' marks a status from the study's k-th retry after a failed first solve.", "")
    doc.table(tables.termination_table(results), "termination")
    task = results.meta.get("task", "gait")
    gait = task == "gait"
    if results.replicated:
        doc.add("## Replicates", "",
                "Replicates differ only in their seed and are not subjects. Per cell (subject x condition): "
                "replicates, successful ones, the best objective and how many successful replicates lie within "
                f"{tables.NEAR_BEST:.0%} of it. The tables and tests below use the best successful replicate of "
                "each cell, so they run over subjects, never over replicates.", "")
        doc.table(tables.replicate_table(results), "replicates")
        if tables.NET_CE_POWER in results.table.columns:
            doc.add("The same over the resolved successes only: those whose net contractile-element power "
                    f"({tables.NET_CE_POWER}) is not negative ('unresolved' counts the others; see the best "
                    "solutions below).", "")
            doc.table(tables.replicate_table(results, screened=True), "replicates_resolved")
        if gait:
            _best_solutions(doc, results)

    if task == "noisy_gait":
        walk_table, notes = walk_rows(results)
        convergence = convergence_table(walk_table)
        if walk_table["cycles"].nunique() > 1:
            doc.add("## Convergence over the number of simulated intervals (figure 45 analogue)", "",
                    "Per number of intervals N_s and noise amplitude, over the successful replicates (noise "
                    "samples): the best objective, mean and SD of the objective; the swing clearance (lowest "
                    "heel or toe height over the middle half of a swing) of the best job, as the mean over its "
                    "swings (figure 45, bottom) and its lowest swing; and the lowest swing over all jobs.", "")
            doc.table(convergence, "cycle_convergence")
        doc.notes(notes)

    doc.add("## Missing / failed jobs", "")
    doc.table(unfinished_jobs(results), "unfinished_jobs")
    doc.notes([f"job {j} left out: damaged result ({problem})" for j, problem in results.damaged.items()]
              + [f"job folder {j} is not listed in study.json (ignored)" for j in results.ignored_jobs])
    if task == "lab_trial":  # its conditions are trials, not treatments: Table V instead of Table IV
        _metabolic_models_section(doc, results, root)
        (root / "report.md").write_text("\n".join(doc.lines).rstrip() + "\n")
        return

    tests = tables.hypothesis_tests(analysis)

    doc.add("## Outcome definitions", "")
    defined = analysis.described + [c for c in results.term_columns if c not in analysis.described]
    doc.table(tables.definitions_table(defined), "definitions")

    doc.add("## Table IV: tested outcomes per condition (mean ± SD)", "",
            f"The family ({analysis.family_source}): {', '.join(analysis.outcomes) or 'none'}. Bold: differs "
            "significantly from the reference condition (post-hoc test, after a significant ANOVA, both at "
            f"adjusted p < {analysis.alpha:g}). SD to 2 significant figures, the mean to the same decimal "
            "place.", "")
    robust = robustness(results, analysis, tests)
    frame, text = tables.table_iv(analysis, tests, robust.not_robust if robust else frozenset())
    doc.table(frame, "table_iv", text)
    if robust is not None:
        doc.add(f"{tables.NOT_ROBUST}: a decision that not every start of the study shares (see Robustness "
                f"across starts): {len(robust.not_robust)} of {len(robust.decisions)}.", "")
    doc.add("## Outcomes per condition (mean ± SD)", "",
            "Every outcome with a value (the tested ones first), successful jobs of the subjects complete in "
            "every analysed condition; a single job shows its values; bold as in Table IV.", "")
    doc.table(tables.descriptive_table(analysis), "descriptives",
              tables.descriptive_markdown(analysis, tests.posthoc))
    doc.table(tables.job_counts_table(results, analysis), "job_counts")
    doc.add("Excluded subjects:", "")
    doc.table(tables.excluded_table(analysis), "excluded_subjects")
    doc.notes([f"condition {c} left out: no successful job" for c in analysis.dropped_conditions])

    doc.add("## Repeated-measures ANOVA and post-hoc tests", "")
    if not tests.anova.empty:
        posthoc = (f"; paired two-tailed t-tests against {analysis.reference}, p adjusted over the "
                   f"{int(tests.posthoc['p'].notna().sum())} comparisons of the family"
                   if analysis.reference else "")
        dropped = ", ".join(str(e["subject"]) for e in analysis.excluded)
        doc.add(f"Family ({analysis.family_source}): {int(tests.anova['p_used'].notna().sum())} tested "
                f"outcome(s), alpha {analysis.alpha:g}, {analysis.correction} adjusted p-values; significant: "
                f"adjusted p < alpha. Repeated-measures ANOVA with Mauchly's test of sphericity: when it "
                f"rejects sphericity (p < {st.SPHERICITY_ALPHA:g}, or it is undefined with fewer subjects "
                f"than conditions) the Greenhouse-Geisser corrected p is used, else the uncorrected p; "
                f"Huynh-Feldt beside it{posthoc}. Effect sizes: partial and generalised eta², Cohen's "
                f"d_z = mean difference / SD of the differences; 95 % CI of each mean difference "
                f"(unadjusted). Where Shapiro-Wilk rejects normality (p < {st.NORMALITY_ALPHA:g}; residuals "
                f"for the ANOVA, differences for the post-hoc tests) Friedman's and Wilcoxon's signed-rank "
                f"p (unadjusted) are given beside. A degenerate outcome (SD <= {st.DEGENERATE_RTOL:g} x the "
                f"largest |value|) is not tested. Only complete subjects "
                f"({analysis.rows['subject'].nunique()}"
                + (f"; dropped: {dropped}, see Excluded subjects" if dropped else "") + ").", "")
    doc.table(tests.anova, "anova", tables.anova_markdown(tests))
    doc.table(tests.posthoc, "posthoc", tables.posthoc_markdown(tests))
    doc.notes(tests.notes)
    if robust is not None:
        _robustness_section(doc, robust)
    if compared is not None:
        _against_section(doc, compared)

    if correlation is not None:
        doc.add("## Correlation", "")
        doc.add("Over the analysed rows: the subjects complete in every condition, as in the tables above.", "")
        doc.table(tables.correlation_table(results, analysis, *correlation), "correlation")

    pareto = tables.pareto_table(results)
    swept = tables.swept_weights(results)
    if pareto is not None:
        doc.add("## Pareto front", "", "Objective terms (unweighted) against the swept weights; "
                "dominated: another job of the group is no worse in every term and better in one.", "")
        doc.table(pareto, "pareto")
    elif swept:
        doc.add("## Pareto front", "", "- not computed: fewer than two objective terms with values", "")

    doc.add("## Figures", "")
    made = []
    if task == "gait3d":  # chapter IV's figures 16-25 read their own jobs (every successful one)
        groups = {}
        _gait3d_figures(doc, results)
    else:
        loader = {"gait": load_trajectory, "noisy_gait": load_walk}.get(task, load_series)
        groups, notes = analysed_trajectories(results, analysis, loader)
        doc.notes(notes)
    if task == "noisy_gait":
        for kind, draw in WALK_FIGURES.items():
            made.append((kind, *draw(groups, root / "figures" / f"{kind}.png")))
        made.append(("cycle_convergence",
                     *convergence_figure(walk_table, convergence, root / "figures" / "cycle_convergence.png")))
    elif gait:
        for kind in figures.GAIT_FIGURES:
            made.append((kind, *figures.gait_figure(groups, kind, root / "figures" / f"{kind}.png")))
        made.append(("stick_figure", *figures.stick_figure(groups, root / "figures" / "stick_figure.png")))
        made.append(("figure18", *figures.figure18(groups, root / "figures" / "figure18.png")))
    elif task != "gait3d":
        made.append(("task_trajectories", *series_figure(groups, root / "figures" / "task_trajectories.png")))
    if analysis.outcomes:
        flagged = {}
        if "flagged" in tests.posthoc:
            for r in tests.posthoc[tests.posthoc["flagged"].astype(bool)].itertuples():
                flagged.setdefault(r.outcome, set()).add(r.condition)
        made.append(("condition_comparison", *figures.comparison_figure(
            analysis.rows, analysis.outcomes, analysis.conditions,
            root / "figures" / "condition_comparison.png", flagged)))
    if pareto is not None:
        terms = [c for c in pareto.columns if c.startswith("term_")]
        keys = [c for c in pareto.columns if c not in swept + terms + ["objective", "dominated", "job_id"]]
        made.append(("pareto_front", *figures.pareto_figure(pareto, swept, terms, keys,
                                                            root / "figures" / "pareto_front.png")))
    doc.figures(made)

    if motion and gait:
        doc.add("## OpenSim motion files", "")
        (root / "motion").mkdir()
        for condition, trajs in groups.items():
            for traj in trajs:
                job_id = traj.path.parent.name
                path = write_mot(traj, root / "motion" / f"{job_id}.mot", name=job_id)
                doc.add(f"- {condition}: [{path.name}](motion/{path.name})")
        doc.add("")
    (root / "report.md").write_text("\n".join(doc.lines).rstrip() + "\n")


def _gait3d_figures(doc: _Doc, results: StudyResults) -> None:
    """The figure 16-25 analogues of a gait3d study (gait3d_figures.py), each with its caption and
    data file, the notes on what was left out and the heel strike each job's curves start at."""
    drawn = gait3d_figures.write_figures(results, doc.root / "figures")
    doc.add("Chapter IV's 3D gait figures (section 4.3, figures 16-25): ABLE against TTA in the reference "
            "alignment, then the reference against each alignment family the study has. Every successful job "
            "counts (one per subject and condition), not only the subjects complete in every condition.", "")
    doc.notes(drawn.notes)
    for made in drawn.made:
        doc.add(f"### {made.title}", "", f"![{made.title}](figures/{made.png.name})", "", made.caption, "",
                f"Data: [{made.csv.name}](figures/{made.csv.name})", "")
    doc.add("Heel strike of the prosthesis side (right for able-bodied models) per job, % of the simulated "
            f"cycle: the upward crossing of {gait3d_figures.HEEL_STRIKE_BW:g} BW by that foot's vertical GRF "
            "(found: False means none, the curves then start at phase 0).", "")
    doc.table(drawn.heel_strikes, "gait3d_heel_strikes")


def _metabolic_models_section(doc: _Doc, results: StudyResults, root: Path) -> None:
    """Table V and figures 29-31 of a lab_trial study (section 5.2), files in ``metabolic/``."""
    costs, notes = trial_costs(results)
    doc.add("## Metabolic models against measured cost (section 5.2)", "",
            "Calculated cost of transport (eq 5.1) of each model from the muscle states of each trial "
            "against the measured cost (eqs 5.11-5.12); per-trial values in tables/trials.csv.", "")
    doc.notes(notes)
    totals = costs[costs["joint"] == "total"]
    keys = ["subject", "trial", "trial_type", "measured_j_per_kg_m"]
    per_trial = totals[keys].drop_duplicates("trial").merge(
        totals.pivot(index="trial", columns="model", values="calculated_j_per_kg_m").reset_index(), on="trial")
    doc.table(per_trial, "trials")
    if costs.empty:
        doc.add("- Table V and figures 29-31 not made: no successful trial", "")
        return
    try:
        paths = {p.name: p for p in write_comparison(costs, root / "metabolic")}
    except ValueError as exc:  # e.g. fewer than two subjects with two measured trials
        doc.add(f"- Table V and figures 29-31 not made: {exc}", "")
        return
    doc.add("### Table V: repeated-measures correlation of calculated and measured cost", "",
            paths["table_v.md"].read_text(), "",
            "Files: " + ", ".join(f"[{name}](metabolic/{name})" for name in paths if not name.endswith(".png")), "")
    for stem, title in (("figure_29", "Calculated cost per joint and model (figure 29)"),
                        ("figure_30", "Measured minus calculated cost with 95 % CI (figure 30)"),
                        ("figure_31", "Repeated-measures correlation per model (figure 31)")):
        doc.add(f"### {title}", "", f"![{title}](metabolic/{stem}.png)", "")


def _robustness_section(doc: _Doc, robust: Robustness) -> None:
    doc.add("## Robustness across starts", "",
            f"Every job was solved from each start ({', '.join(robust.starts)}); the tests above use the "
            "per-job best optimum. Here the family is tested again on each start's optima (a subject whose "
            "start failed in a condition leaves that start's tests): per decision the decision of each start, "
            "the fraction that agrees with the best and whether all do (robust). "
            f"{int(robust.decisions['robust'].sum())} of {len(robust.decisions)} decisions are robust.", "")
    doc.table(robust.decisions, "robustness_decisions")
    doc.add("Between-start spread of each job's outcome (max - min over its successful starts; median and "
            "maximum over the analysed jobs) beside the largest post-hoc difference from the reference.", "")
    doc.table(robust.spread, "robustness_spread")


def _against_section(doc: _Doc, compared: Against) -> None:
    doc.add(f"## Against {compared.other}", "",
            f"Jobs matched by condition, subject and replicate: {compared.matched}. Listed: those that succeeded "
            f"in one run only, are missing in one, or whose objectives differ by more than {OBJECTIVE_RTOL:g} "
            f"relative (another local optimum), with the family's outcomes of both runs; "
            f"{len(compared.jobs)} job(s).", "")
    doc.table(compared.jobs, "against_jobs")
    doc.add(f"Decisions of the family recomputed on the other run with the same family, alpha and correction "
            f"(ANOVA: significant; post-hoc: significant after a significant ANOVA): "
            f"{len(compared.flips)} of {len(compared.decisions)} flip.", "")
    doc.table(compared.decisions, "against_decisions")


def _best_solutions(doc: _Doc, results: StudyResults) -> None:
    """The best successful replicate of each final condition: Table IX analogue, muscle use and the
    figure 36 analogues (joint angles with Winter's band, muscle excitations)."""
    best = tables.best_replicates(results)
    chosen = best.dropna(subset=["best_job_id"]).rename(columns={"best_job_id": "job_id"})
    groups, notes = trajectories_of(results, chosen, list(dict.fromkeys(chosen["condition"])))
    doc.add("## Best solutions of the final conditions (Table IX and figure 36 analogues)", "",
            "Final conditions: those no other condition warm-starts from (the last step of each guess chain, "
            "read from the finished jobs' spec.json); the intermediate steps are left out. Per subject and "
            "final condition, the best successful replicate whose net contractile-element power "
            "(ce_power_net_w_per_kg) is not negative: a negative net over a level-walking cycle means energy "
            "drawn from the discretisation error of an unresolved fast motion, the solutions chapter V "
            "rejects ('unresolved' counts the successes left out).", "",
            "Laid out as the dissertation's Table IX: a column per final condition (objective), a row per "
            "original model rating that condition's best solution (W/kg, mean over the cycle, no basal "
            "rate), then the objective, the unresolved count and the job. Bold: in each row, the lowest "
            "metabolic rate (per subject), i.e. the objective whose solution that model rates cheapest.", "")
    unfinished = int((results.table["state"] == "missing").sum())
    doc.notes([f"{unfinished} job(s) not finished: until they are, a condition none of whose dependants has "
               "finished counts as final"] if unfinished else [])
    frame = tables.best_metabolic_table(results)
    doc.table(frame, "best_metabolic", tables.best_metabolic_markdown(frame))
    doc.add("Muscle use: peak and mean (time average over the full cycle) excitation (0-1) of each muscle of "
            "the prosthesis side (right for able-bodied models) in the best solution; a muscle an objective "
            "leaves unused has both near 0 (a muscle a prosthesis removes is 0 throughout).", "")
    doc.table(tables.muscle_use_table(best, [t for ts in groups.values() for t in ts]), "muscle_use")
    doc.notes(notes)
    folder = doc.root / "figures"
    doc.figures([("best_joint_angles", *figures.gait_figure(groups, "joint_angles", folder / "best_joint_angles.png")),
                 ("best_excitations", *figures.excitation_figure(groups, folder / "best_excitations.png"))])


def analysed_trajectories(results: StudyResults, analysis: tables.Analysis,
                          load=load_trajectory) -> tuple[dict[str, list[Trajectory]], list[str]]:
    """Analysed jobs' trajectories per condition, read by ``load`` (gait: load_trajectory, other
    tasks: series.load_series); conditions without any are left out, with a note."""
    return trajectories_of(results, analysis.rows, analysis.conditions, load)


def trajectories_of(results: StudyResults, rows: pd.DataFrame, conditions: Sequence[str],
                    load=load_trajectory) -> tuple[dict[str, list[Trajectory]], list[str]]:
    """The trajectories of the jobs in ``rows`` (job_id, condition) per condition, read by ``load``;
    conditions without any are left out, with a note."""
    groups, problems, notes = {}, [], []
    for condition in conditions:
        jobs = rows.loc[rows["condition"] == condition, "job_id"]
        loaded = []
        for job_id in jobs:
            try:
                loaded.append(load(results.trajectory_path(job_id)))
            except ReportError as exc:
                problems.append(str(exc))
        if loaded:
            groups[condition] = loaded
        else:
            notes.append(f"condition {condition}: no readable trajectory, skipped in the figures")
    if problems:
        shown = problems[:5]
        more = f" (and {len(problems) - 5} more)" if len(problems) > 5 else ""
        notes.append(f"{len(problems)} trajectory file(s) not used{more}: " + "; ".join(shown))
    return groups, notes
