"""The gait task: one predictive gait simulation of one subject (chapters III-V).

Options: the sections model, problem, solver, start and accept of
:class:`gaitstudy.tasks.options.gait.GaitOptions` (their field descriptions are the reference; every
default is that of gaitstudy.model.parameters and gaitstudy.ocp.problem).  ``start`` is used only when
the job has no guess job.  ``accept`` can reject a solve IPOPT calls optimal (:func:`rejection`): the
job is then a failed result.  The subject (height, mass, muscle factors) comes from the job spec.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional, Union

from .. import outcomes
from ..model import Gait2D, ModelParameters, ParameterError
from ..ocp.continuation import coarse_nodes, speed_continuation
from ..ocp.guess import RANDOM_GUESSES
from ..ocp.problem import GaitProblem, SolverSettings
from ..ocp.solution import Solution
from .base import JobResult, TaskError
from .options import parse
from .options.gait import AcceptOptions, GaitOptions


@dataclass(frozen=True)
class GaitJob:
    params: ModelParameters
    problem: GaitProblem
    guess: str
    speeds: tuple
    coarse_nodes: Union[str, int]  # 'auto', 'off' or a number of points (StartOptions.coarse_nodes)
    accept: AcceptOptions


def prepare(options: dict, subject: Optional[dict]) -> GaitJob:
    """The model of ``subject`` and the problem of ``options`` (parsed by GaitOptions: a TaskError names
    the option; a subject the model refuses is a TaskError naming 'subject')."""
    opts = parse(GaitOptions, options)
    return GaitJob(subject_parameters(opts, subject), opts.gait_problem(), opts.start.guess, opts.start.speeds,
                   opts.start.coarse_nodes, opts.accept)


def subject_parameters(opts: GaitOptions, subject: Optional[dict]) -> ModelParameters:
    """The model parameters of ``subject`` under ``opts`` (a subject the model refuses is a TaskError
    naming 'subject')."""
    try:
        return opts.parameters(subject)
    except ParameterError as exc:
        raise TaskError(f"subject: {exc}") from None


def start_chain(model: Gait2D, problem: GaitProblem, guess: str, speeds: tuple, seed: int,
                random_start: bool, coarse="auto") -> tuple[list[Solution], str]:
    """The speed continuation from the start guess (``random_start`` replaces a guess that is not
    random by 'random', seeded by ``seed``), on a coarse mesh first as ``coarse`` (StartOptions.coarse_nodes)
    resolves, and its description 'guess -> speed -> ...'."""
    kind = guess if guess in RANDOM_GUESSES or not random_start else "random"
    points = coarse_nodes(model, problem, kind, coarse)
    chain = speed_continuation(model, problem, speeds, guess=kind, seed=seed, coarse=points)
    steps = [f"{s:g} m/s" for s in (*speeds, problem.speed_m_per_s)]
    if points is not None:
        steps = [f"{s} ({points} points)" for s in steps] + [f"{problem.nodes} points"]
    return chain, " -> ".join([kind] + steps)


def solve(options: dict, seed: int, guess: Optional[Path], subject: Optional[dict] = None,
          random_start: bool = False) -> JobResult:
    """Solve from the guess job's trajectory if given (one solve, warm as every start at a solution:
    ocp.continuation.speed_continuation), else from options.start (through the speed continuation);
    ``random_start`` replaces a start guess that is not random by 'random' (uniform), seeded by ``seed``."""
    job = prepare(options, subject)
    model = Gait2D(job.params)
    if guess is not None:
        chain = speed_continuation(model, job.problem, (), guess=Solution.load(guess), seed=seed)
        start = "trajectory of the guess job"
    else:
        chain, start = start_chain(model, job.problem, job.guess, job.speeds, seed, random_start, job.coarse_nodes)
    sol = chain[-1]
    rejected = rejection(sol, job.accept) if sol.success else None
    success = sol.success and rejected is None
    attempt = {"start": start, "chain": [{"speed_m_per_s": s.speed_m_per_s, "nodes": s.nodes, "status": s.status,
                                          "iterations": s.iterations, "wall_time_s": s.wall_time_s,
                                          "hessian": s.problem["solver"]["hessian"]}
                                         for s in chain]}
    if rejected is not None:
        attempt["rejected"] = rejected
    return JobResult(
        status=f"rejected: {rejected['criterion']}" if rejected else sol.status, success=success,
        iterations=sum(s.iterations for s in chain),
        wall_time_s=sum(s.wall_time_s for s in chain), objective=sol.objective, terms=dict(sol.terms),
        weights=dict(sol.weights), outcomes=gait_outcomes(sol) if success else {},
        attempts=[attempt],
        solver={"ipopt_options": SolverSettings(**sol.problem["solver"]).ipopt_options(),  # of the last step
                "nodes": job.problem.nodes,
                "scheme": job.problem.scheme, "cycle": job.problem.cycle},
        save=sol.save)


def rejection(sol: Solution, accept: AcceptOptions) -> Optional[dict]:
    """None if ``sol`` meets every criterion of ``accept``, else the first it fails: {criterion,
    value, limit} (and the signal, for min_within_sd: outcomes.worst_within_sd)."""
    if accept.min_within_sd is not None:
        signal, fraction = outcomes.worst_within_sd(sol)
        if fraction < accept.min_within_sd:
            return {"criterion": "min_within_sd", "value": fraction, "limit": accept.min_within_sd, "signal": signal}
    if accept.max_objective is not None and not sol.objective <= accept.max_objective:
        return {"criterion": "max_objective", "value": sol.objective, "limit": accept.max_objective}
    return None


def gait_outcomes(sol: Solution) -> dict:
    """The scalar outcomes of docs/results-format.md (units in the names)."""
    out = {"duration_s": sol.T, "speed_m_per_s": sol.speed_m_per_s, "mass_kg": sol.model["mass_kg"],
           "height_m": sol.model["height_m"]}
    out.update({f"within_sd_{k}": v for k, v in outcomes.within_sd(sol).items()})
    if sol.problem["cycle"] == "full" and sol.nodes % 2 == 0:
        out["asymmetry_n2m2s"] = outcomes.asymmetry(sol)
        out["asymmetry_rms_nm"] = outcomes.asymmetry_rms(sol)
    cycle = outcomes.full_cycle(sol)
    mass, height = sol.model["mass_kg"], sol.model["height_m"]
    out.update(outcomes.peak_joint_angles(cycle))
    out.update(outcomes.peak_joint_moments(cycle, mass, height))
    out.update(outcomes.peak_joint_contact_forces(sol))
    out.update(outcomes.gait_events(cycle, sol.speed_m_per_s))
    if sol.model.get("prosthesis_side"):
        out.update(outcomes.prosthetic_ankle_work(cycle, sol.model["prosthesis_side"], mass, sol.step_s))
    out.update(outcomes.cocontraction(cycle))
    out.update(outcomes.metabolic_costs(sol))
    out.update(outcomes.muscle_power(sol))
    out.update(outcomes.peak_joint_velocity(sol))
    return out
