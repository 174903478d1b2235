"""Command-line interface (typer): ``gaitstudy run``, ``validate``, ``report``, ``stand``, ``bench``,
``soleus-table``.

Exit codes: 0 success, 1 a solve or benchmark failed, 2 bad input.
"""

from __future__ import annotations

import inspect
import json
import math
import sys
from pathlib import Path
from typing import Optional

import numpy as np
import typer

from . import __version__

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="Batch studies of predictive gait simulations.")


def _fail(message: str, code: int = 2):
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


#: `stand --model gait3d --alignment NAME=VALUE`: name -> (field of the standing3d task's alignment
#: options, unit); their bounds and the conversion to Gait3D's blocks are those options'.
_ALIGNMENT_OPTIONS = {"flexion": ("flexion_deg", "deg"), "abduction": ("abduction_deg", "deg"),
                      "rotation": ("rotation_deg", "deg"), "anterior": ("anterior_mm", "mm"),
                      "lateral": ("lateral_mm", "mm")}


def _parse_alignment(items: list[str]) -> dict[str, float]:
    """['abduction=10', ...] -> Gait3D alignment blocks (rad, m); bad input exits 2 naming --alignment."""
    from .tasks.options.standing3d import MAX_ALIGNMENT_DEG, MAX_ALIGNMENT_MM, AlignmentOptions

    values = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip().lower()
        if not sep or name not in _ALIGNMENT_OPTIONS:
            _fail(f"--alignment {item!r}: expected NAME=VALUE with NAME one of "
                  f"{', '.join(f'{n} ({v[1]})' for n, v in _ALIGNMENT_OPTIONS.items())}")
        field, unit = _ALIGNMENT_OPTIONS[name]
        limit = MAX_ALIGNMENT_DEG if unit == "deg" else MAX_ALIGNMENT_MM
        try:
            value = float(text)
        except ValueError:
            _fail(f"--alignment {item!r}: {text!r} is not a number ({name} in {unit})")
        if not (math.isfinite(value) and abs(value) <= limit):
            _fail(f"--alignment {item!r}: {name} must lie within +-{limit:g} {unit}")
        if field in values:
            _fail(f"--alignment {item!r}: {name} given twice")
        values[field] = value
    return AlignmentOptions(**values).blocks() if values else {}


def _stand_gait3d(mass: Optional[float], bmi: Optional[float], height: Optional[float],
                  prosthesis: Optional[str], alignment: list[str], max_iter: int) -> None:
    """`stand --model gait3d`: static standing of the chapter IV 3D model (model.osim.standing)."""
    if prosthesis not in (None, "right", "left"):
        _fail(f"--prosthesis {prosthesis!r}: expected 'right' or 'left' (or none: able-bodied)")
    if alignment and prosthesis is None:
        _fail("--alignment needs --prosthesis right|left (the able-bodied model has no knee alignment)")
    if bmi is not None and height is not None:
        _fail("--height and --bmi: give one of them (height = sqrt(mass / BMI))")
    if max_iter < 1:
        _fail(f"--max-iter {max_iter}: must be at least 1")
    blocks = _parse_alignment(alignment)
    from .model.osim.gait3d import Gait3D
    from .study.subjects import HEIGHT_M
    from .tasks.options.standing3d import BMI_KG_PER_M2, MASS_KG
    from .model.osim.standing import solve_standing

    model = Gait3D(prosthesis[0] if prosthesis else None)
    mass = model.model_mass_kg if mass is None else mass
    if not (math.isfinite(mass) and MASS_KG[0] <= mass <= MASS_KG[1]):
        _fail(f"--mass {mass:g}: must lie within {MASS_KG[0]:g}..{MASS_KG[1]:g} kg")
    if height is not None:
        if not (math.isfinite(height) and HEIGHT_M[0] < height < HEIGHT_M[1]):
            _fail(f"--height {height:g}: must lie within {HEIGHT_M[0]:g}..{HEIGHT_M[1]:g} m")
        bmi = mass / height ** 2
    if bmi is None:
        bmi = mass / model.reference_height_m ** 2
    if not (math.isfinite(bmi) and BMI_KG_PER_M2[0] <= bmi <= BMI_KG_PER_M2[1]):
        _fail(f"--bmi {bmi:g}: must lie within {BMI_KG_PER_M2[0]:g}..{BMI_KG_PER_M2[1]:g} kg/m^2")
    body_height = math.sqrt(mass / bmi)
    if not HEIGHT_M[0] < body_height < HEIGHT_M[1]:
        _fail(f"--bmi {bmi:g}: gives a height of {body_height:.3g} m (sqrt(mass / BMI)), outside "
              f"{HEIGHT_M[0]:g}..{HEIGHT_M[1]:g} m")
    p = model.subject_parameters(mass, bmi, alignment=blocks)
    sol = solve_standing(model, p, max_iter=max_iter)
    deg = sol.posture_deg()
    shown = ", ".join(f"{n} {v:+g} {_ALIGNMENT_OPTIONS[n][1]}" for n, v in
                      ((n, float(t)) for n, _, t in (i.partition("=") for i in alignment)))
    variant = f"prosthesis {prosthesis}" + (f" ({shown})" if shown else "") if prosthesis else "able-bodied"
    typer.echo(f"standing (gait3d), {mass:.1f} kg, BMI {bmi:.2f} ({body_height:.3f} m), {variant}: {sol.status} "
               f"({sol.iterations} iterations, max residual {sol.max_residual:.1e})")
    typer.echo(f"  pelvis height {deg['pelvis_ty']:.4f} m, tilt {deg['pelvis_tilt']:+.2f} deg, "
               f"list {deg['pelvis_list']:+.2f} deg")
    typer.echo(f"  {'joint (deg)':16s} {'right':>8s} {'left':>8s}")
    for label, stem in (("hip flexion", "hip_flexion"), ("hip adduction", "hip_adduction"),
                        ("hip rotation", "hip_rotation"), ("knee", "knee_angle"), ("ankle", "ankle_angle"),
                        ("subtalar", "subtalar_angle"), ("mtp", "mtp_angle")):
        typer.echo(f"  {label:16s} {deg[stem + '_r']:+8.2f} {deg[stem + '_l']:+8.2f}")
    typer.echo(f"  lumbar extension {deg['lumbar_extension']:+.2f}, bending {deg['lumbar_bending']:+.2f}, "
               f"rotation {deg['lumbar_rotation']:+.2f} deg")
    grf = sol.grf_bw
    typer.echo(f"  vertical GRF right {grf[1]:.3f} BW, left {grf[4]:.3f} BW, total {sol.vertical_grf_bw:.3f} BW")
    if not sol.success:
        raise typer.Exit(1)


@app.command()
def stand(height: Optional[float] = typer.Option(None, help="body height (m); planar default 1.80; gait3d: "
                                                         "instead of --bmi"),
          mass: Optional[float] = typer.Option(None, help="body mass (kg); default 75 (planar), the model's "
                                                       "74.96 kg (gait3d)"),
          actuation: str = typer.Option("muscles", help="'muscles' or 'torques' (planar model only)"),
          prosthesis: Optional[str] = typer.Option(None, help="prosthesis side: 'right' or 'left'"),
          model: str = typer.Option("planar", "--model", help="'planar' (chapter II-III) or 'gait3d' "
                                                               "(chapter IV)"),
          bmi: Optional[float] = typer.Option(None, help="gait3d: body mass index (kg/m^2); height sqrt(mass / "
                                                       "BMI); default the model's 23.69"),
          alignment: list[str] = typer.Option([], "--alignment", help="gait3d with --prosthesis: knee alignment "
                                              "NAME=VALUE, repeatable; flexion, abduction, rotation (deg), "
                                              "anterior, lateral (mm)"),
          max_iter: int = typer.Option(1000, help="gait3d: IPOPT iteration limit per solve")):
    """Solve static standing for one subject and print the posture and ground reaction forces."""
    if model == "gait3d":
        if actuation != "muscles":
            _fail(f"--actuation {actuation!r}: the gait3d model is muscle-driven only")
        _stand_gait3d(mass, bmi, height, prosthesis, list(alignment or []), max_iter)
        return
    if model != "planar":
        _fail(f"--model {model!r}: expected 'planar' or 'gait3d'")
    for name, value in (("--bmi", bmi), ("--alignment", alignment or None)):
        if value is not None:
            _fail(f"{name}: only with --model gait3d")
    height = 1.80 if height is None else height
    mass = 75.0 if mass is None else mass
    from .model import Gait2D, ParameterError, ProsthesisParameters, default_parameters, layout
    from .ocp.standing import solve_standing

    try:
        params = default_parameters(height, mass, actuation=actuation,
                                    prosthesis=ProsthesisParameters(side=prosthesis) if prosthesis else None)
    except ParameterError as exc:
        _fail(str(exc))
    model = Gait2D(params)
    sol = solve_standing(model)
    out = model.evaluate(sol.x, np.zeros(model.nx), sol.u)
    typer.echo(f"standing, {height:.2f} m, {mass:.1f} kg, {actuation}"
               f"{', prosthesis ' + prosthesis if prosthesis else ''}: {sol.status} "
               f"({sol.iterations} iterations, max residual {sol.residual_max:.1e})")
    typer.echo(f"  hip height {sol.x[1]:.4f} m, trunk {np.degrees(sol.x[2]):+.2f} deg")
    for j, name in enumerate(layout.JOINTS):
        typer.echo(f"  {name:8s} {np.degrees(sol.x[3 + j]):+7.2f} deg  moment {out['joint_moments'][j]:+8.2f} N m")
    grf = out["grf_bw"]
    typer.echo(f"  vertical GRF right {grf[1]:.3f} BW, left {grf[3]:.3f} BW")
    if not sol.success:
        raise typer.Exit(1)


@app.command()
def bench(names: list[str] = typer.Argument(None, help="benchmarks to run (default: all)"),
          out: Path = typer.Option(Path("results/bench"), help="folder for the JSON figures")):
    """Run named benchmarks, print their figures and write them as JSON.  A benchmark that yields its
    rows (the long 3D one) has each row printed and written as it finishes, so a stopped run keeps them."""
    from .bench import BENCHMARKS

    names = names or list(BENCHMARKS)
    unknown = [n for n in names if n not in BENCHMARKS]
    if unknown:
        _fail(f"unknown benchmark(s) {unknown}; choose from {sorted(BENCHMARKS)}")
    out.mkdir(parents=True, exist_ok=True)
    for name in names:
        produced, rows = BENCHMARKS[name](), []
        for row in produced:
            rows.append(row)
            if inspect.isgenerator(produced):
                _write_bench(out / f"{name}.json", rows)
                typer.echo(f"[bench {name}] " + ", ".join(f"{k} {_cell(v)}" for k, v in row.items()), err=True)
        _write_bench(out / f"{name}.json", rows)
        typer.echo(f"\n== bench {name} (gaitstudy {__version__})")
        _print_table(rows)


def _write_bench(path: Path, rows: list[dict]) -> None:
    """The rows as JSON, replacing ``path`` whole (written aside, then renamed)."""
    part = path.with_name(path.name + ".part")
    part.write_text(json.dumps({"version": __version__, "rows": rows}, indent=1))
    part.replace(path)


def _cell(value) -> str:
    return "" if value is None else f"{value:.2f}" if isinstance(value, float) else str(value)


def _print_table(rows: list[dict]) -> None:
    keys = list(dict.fromkeys(k for r in rows for k in r))
    cells = [[_cell(r.get(k)) for k in keys] for r in rows]
    widths = [max(len(k), *(len(c[i]) for c in cells)) for i, k in enumerate(keys)]
    typer.echo("  ".join(k.ljust(w) for k, w in zip(keys, widths)))
    for c in cells:
        typer.echo("  ".join(v.ljust(w) for v, w in zip(c, widths)))


@app.command("soleus-table")
def soleus_table(smooth: bool = typer.Option(False, help="evaluate the smooth forms (eq 5.13-5.20)"),
                 epsilon: float = typer.Option(1e-3, help="smoothing parameter of the smooth forms"),
                 csv: Optional[Path] = typer.Option(None, help="also write the long table as CSV")):
    """Soleus verification of section 5.2.2 / figure 26: energy rate (W per kg muscle) of every
    muscle-based model at activations 0.05-1 and velocities -1, 0, +1 Lceopt/s."""
    from .metabolics import soleus_table as table

    if not math.isfinite(epsilon) or epsilon < 0:
        _fail(f"--epsilon: must be a finite number >= 0, got {epsilon}")
    if csv is not None and csv.is_dir():
        _fail(f"--csv {csv}: is a folder; give a file name")
    frame = table(smooth=smooth, epsilon=epsilon)
    if csv is not None:
        try:  # a missing folder is created, as `run --out` does
            csv.parent.mkdir(parents=True, exist_ok=True)
            frame.to_csv(csv, index=False)
        except OSError as exc:
            _fail(f"--csv {csv}: cannot write ({exc.strerror})")
    wide = frame.pivot_table(index=["model", "activation"], columns="velocity_lceopt_per_s",
                             values="edot_w_per_kg")
    wide.columns = [f"v = {v:+g} Lceopt/s" for v in wide.columns]
    typer.echo(wide.round(2).to_string())
    if not smooth:
        from .metabolics.verification import T_STIM
        typer.echo(f"original Lichtwark and Bhargava with their own constants (eq 10, eq 17) after "
                   f"{T_STIM:g} s of constant stimulation")


def _plan(study: Path, out: Path):
    from .runner.plan import load_plan
    from .study.loader import StudyError

    if out.exists() and not out.is_dir():
        _fail(f"--out {out}: is a file; give the folder the study's results go in")
    try:
        plan = load_plan(study, out)
    except StudyError as exc:
        _fail(str(exc))
    if plan.root.exists() and not plan.root.is_dir():
        _fail(f"{plan.root}: is a file, but the study's results go in a folder of that name")
    return plan


def _job_table(plan, store=None) -> None:
    rows = []
    for job in plan.jobs:
        row = {"id": job.id, "subject": "-" if job.subject is None else job.subject,
               "condition": job.condition, "guess": job.guess or "-"}
        if store is not None:
            summary, problem = store.verify(job.id, job.spec)
            row["state"] = ("damaged" if problem else "pending" if summary is None
                            else "done" if summary["success"] else "failed")
        rows.append(row)
    _print_table(rows)


@app.command()
def validate(study: Path = typer.Argument(..., help="study file (YAML)"),
             out: Path = typer.Option(Path("results"), help="output root")):
    """Check a study file and print its job table without solving or writing anything."""
    plan = _plan(study, out)
    _job_table(plan)
    typer.echo(f"{study}: valid; {len(plan.jobs)} jobs in {len(plan.conditions)} conditions -> {plan.root}")


@app.command()
def run(study: Path = typer.Argument(..., help="study file (YAML)"),
        out: Path = typer.Option(Path("results"), help="output root; results go to OUT/<study folder>"),
        jobs: int = typer.Option(1, "--jobs", "-j", min=1, help="local worker processes"),
        scheduler: Optional[str] = typer.Option(None, help="dask.distributed scheduler address"),
        dry_run: bool = typer.Option(False, "--dry-run", help="print the job table and stop"),
        rerun_failed: bool = typer.Option(False, help="solve failed jobs again")):
    """Run a study: finished jobs are kept and skipped, so an interrupted run resumes where it stopped."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    from .interrupt import Interrupted
    from .runner.lock import LockHeld
    from .runner.run import run_plan
    from .runner.store import DamagedResult, ResultStore

    plan = _plan(study, out)
    if dry_run:
        _job_table(plan, ResultStore(plan.root))
        typer.echo(f"{len(plan.jobs)} jobs; results in {plan.root} (dry run: nothing solved or written)")
        return
    interactive = sys.stderr.isatty()
    progress = Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.fields[counts]}"),
                        TimeElapsedColumn(), TimeRemainingColumn(), disable=not interactive)
    bar = progress.add_task(plan.study.name, total=len(plan.jobs), counts="")

    def report(counts, line):
        remaining = counts.total - counts.reused - counts.finished
        progress.update(bar, completed=counts.reused + counts.finished,
                        counts=f"{counts.succeeded + counts.reused} done, {counts.failed + counts.skipped} failed, "
                               f"{remaining} remaining")
        if not interactive:
            typer.echo(line)

    typer.echo(f"{plan.study.name}: {len(plan.jobs)} jobs -> {plan.root}")
    try:
        with progress:
            progress.update(bar, completed=0)
            counts = run_plan(plan, jobs=jobs, scheduler=scheduler, rerun_failed=rerun_failed,
                              on_progress=report, on_message=typer.echo)
    except LockHeld as exc:
        _fail(str(exc))
    except DamagedResult as exc:  # a guess file damaged during the run; the next run re-solves it
        _fail(f"{exc}; run the same command again to solve that job anew", 1)
    except Interrupted as exc:
        typer.echo(f"{exc}: finished jobs are stored, the interrupted ones are not; run the same command "
                   "again to resume", err=True)
        raise typer.Exit(exc.exit_code)
    typer.echo(f"{counts.succeeded} solved, {counts.failed} failed, {counts.skipped} skipped, "
               f"{counts.reused} already done; summary: {plan.root / 'summary.csv'}")
    if counts.failed or counts.skipped:
        raise typer.Exit(1)


@app.command()
def report(study_dir: Path = typer.Argument(..., help="a study's result folder (OUT/<study>)"),
           outcome: Optional[list[str]] = typer.Option(None, "--outcome", "-o",
                                                       help="outcome of the family of tests (repeatable; default: "
                                                            "study.yaml analysis.outcomes, else the primary set)"),
           correlate: Optional[tuple[str, str]] = typer.Option(None, help="two columns to correlate"),
           alpha: Optional[float] = typer.Option(None, help="family-wise significance level (default: study.yaml "
                                                            "analysis.alpha, else 0.05)"),
           correction: Optional[str] = typer.Option(None, help="bonferroni or holm adjusted p-values (default: "
                                                               "study.yaml analysis.correction, else bonferroni)"),
           motion: bool = typer.Option(False, help="also export each analysed trajectory as an OpenSim .mot file"),
           against: Optional[Path] = typer.Option(None, help="another run's folder of the same study: list the "
                                                             "jobs whose optimum differs and the decisions that "
                                                             "flip")):
    """Reduce a study's results to tables, statistics and figures in STUDY_DIR/report/."""
    import pandas as pd

    from .report.document import write_report

    try:
        path = write_report(study_dir, outcomes=outcome or None, correlation=correlate, alpha=alpha,
                            motion=motion, correction=correction, other_run=against)
    except ValueError as exc:
        _fail(str(exc))
    typer.echo(f"report: {path}")
    if against is not None:
        jobs = pd.read_csv(path.parent / "tables" / "against_jobs.csv")
        decisions = pd.read_csv(path.parent / "tables" / "against_decisions.csv")
        flips = decisions[decisions["flipped"]]
        typer.echo(f"against {against}: {len(jobs)} job(s) differ; {len(flips)} of {len(decisions)} decisions flip")
        for r in jobs.itertuples():
            typer.echo(f"  job {r.condition}/{r.subject}: {r.state} -> {r.state_other}, objective "
                       f"{r.objective:.6g} -> {r.objective_other:.6g}")
        for r in flips.itertuples():
            where = r.outcome if r.test == "anova" else f"{r.outcome} {r.condition}"
            typer.echo(f"  {r.test} {where}: {r.decision} -> {r.decision_other}")


@app.command()
def version():
    """Print the package version."""
    typer.echo(__version__)


# ------------------------------------------------------------------ regression runs
@app.command()
def check(results_dir: Path = typer.Argument(..., help="a study's result folder (OUT/<study>)"),
          baseline: Path = typer.Option(..., help="baseline file (baselines/<study>.json)"),
          tolerances: Optional[Path] = typer.Option(None, help="tolerance file (default: tolerances.yaml "
                                                             "next to the baseline)"),
          all_rows: bool = typer.Option(False, "--all", help="print every compared value, not only failures"),
          ignore_spec_hash: bool = typer.Option(False, "--ignore-spec-hash", help="compare jobs whose options changed (by condition "
                                                            "and subject) instead of exiting 2")):
    """Compare a finished study with its baseline: exit 0 within tolerance, 1 on a regression or a
    newly failing or missing job, 2 on bad input or a study that no longer matches the baseline."""
    from .regression.commands import check as run_check

    raise typer.Exit(run_check(results_dir, baseline, tolerances, all_rows, ignore_spec_hash, echo=typer.echo))


@app.command("baseline")
def write_baseline(results_dir: Path = typer.Argument(..., help="a finished study's result folder"),
                   out: Path = typer.Option(..., help="baseline file to write (baselines/<study>.json)"),
                   tolerances: Optional[Path] = typer.Option(None, help="tolerance file for the diff "
                                                                      "(default: next to OUT)")):
    """Write a study's baseline (values per job, spec hashes, versions) and print what changed
    against the previous one at OUT."""
    from .regression.commands import baseline as run_baseline

    raise typer.Exit(run_baseline(results_dir, out, tolerances, echo=typer.echo))
