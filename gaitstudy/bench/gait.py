"""``gaitstudy bench gait``: the figures of issue 13 for each Hessian strategy, with the time split.

Cases (60 points, full cycle, 1.325 m/s, tracking + 10 effort; one process, BLAS threads pinned to 1):
  standing                 static standing (the first guess of the chain)
  chain from standing      standing -> 0.5 -> 0.9 -> 1.325 m/s (speed continuation), one row per step
  from Winter              Winter's data as the guess
  ... coarse mesh first    the last two with the speed chain on the coarse mesh of ``coarse_nodes:
                           auto`` (10 points), then 60 points from it (ocp.continuation)
  from reference           the shipped reference solution (``start: {guess: reference}``); also for
                           SMALL_SUBJECT, the slowest of seven subjects measured from it (1.55-1.95 m)
  TTA1 warm                right transtibial prosthesis warm-started from the 'from Winter, coarse mesh
                           first' solution
                           (these rows with the warm-start settings of a start at a solution, as a study
                           runs them: ocp.continuation.warm_settings, IPOPT's mu_init 1e-6 and
                           bound_push = bound_frac = 1e-8)
  ... IPOPT's defaults     the last two again with IPOPT's mu_init 0.1, bound_push = bound_frac = 0.01
for ``hessian`` = exact (SolverSettings' default), limited-memory and auto (SolverSettings.for_start:
exact from standing and Winter's data, limited-memory from the reference and from the able
solution).  Each row: status, iterations, solve s, setup s (NLP build or load from disk, first use
of the structure), objective, worst fraction of the cycle within 1 SD of Winter (tracked signals),
and the split of the solve time: function evaluations
(objective, gradient, constraint Jacobian, Lagrangian Hessian; CasADi's t_wall_nlp_*) versus the rest
(IPOPT: linear algebra, i.e. MUMPS factorisations and solves, plus its own bookkeeping), inertia
corrections (iterations with a Hessian regularisation delta_w > 0) and mean lg(delta_w) over them.
CasADi does not expose IPOPT's restoration iterations; a failed restoration shows in the status.
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Optional

import numpy as np

from ..model import Gait2D, ProsthesisParameters, default_parameters
from ..ocp.continuation import coarse_nodes, mesh_stages, speed_continuation, warm_settings
from ..ocp.nlp_store import built_nlp
from ..ocp.problem import GaitProblem
from ..ocp.solution import Solution
from ..ocp.solve import solve_gait
from ..ocp.standing import solve_standing
from ..outcomes import worst_within_sd

SPEEDS = (0.5, 0.9)
SMALL_SUBJECT = (1.55, 50.0)  # height (m), mass (kg)
EVALUATIONS = {"f": "nlp_f", "grad": "nlp_grad_f", "g": "nlp_g", "jac": "nlp_jac_g", "hess": "nlp_hess_l"}


def split(stats: dict, wall_s: float) -> dict:
    """Evaluation seconds per function, IPOPT's remainder, inertia corrections (see module doc)."""
    evals = {k: float(stats.get(f"t_wall_{name}", 0.0)) for k, name in EVALUATIONS.items()}
    reg = np.asarray(stats.get("iterations", {}).get("regularization_size", []), dtype=float)
    corrected = reg[reg > 0]
    return {**{f"{k} s": v for k, v in evals.items()}, "ipopt s": wall_s - sum(evals.values()),
            "inertia corrections": int(corrected.size),
            "mean lg(rg)": float(np.mean(np.log10(corrected))) if corrected.size else 0.0}


def _row(case: str, hessian: str, sol, setup_s: float = 0.0) -> dict:
    _, worst = worst_within_sd(sol)
    return {"case": case, "hessian": hessian, "status": sol.status, "iterations": sol.iterations,
            "solve s": sol.wall_time_s, "setup s": setup_s, "objective": sol.objective,
            "worst within 1 SD": worst, **split(sol.stats, sol.wall_time_s)}


def _setup(model: Gait2D, problem: GaitProblem) -> float:
    """Seconds to build or load the NLP of (model, problem) on its first use in this process."""
    start = time.perf_counter()
    built_nlp(model, problem)
    return time.perf_counter() - start


def chain_rows(case: str, model: Gait2D, problem: GaitProblem, guess: str, speeds: tuple,
               coarse: Optional[int]) -> tuple[list[dict], Solution]:
    """One row per solve of the speed continuation from ``guess`` (on ``coarse`` points first, then
    the problem's; ocp.continuation.speed_continuation), then a total row; and the last solution."""
    setup = sum(_setup(model, stage) for stage in mesh_stages(problem, coarse) if stage is not None)
    chain = speed_continuation(model, problem, speeds, guess=guess, coarse=coarse)
    rows = []
    for sol in chain:
        rows.append(_row(f"{case}: {sol.speed_m_per_s:g} m/s, {sol.nodes} points", problem.solver.hessian, sol, setup))
        setup = 0.0
    rows.append({"case": f"{case}: total", "hessian": problem.solver.hessian, "status": chain[-1].status,
                 "iterations": sum(s.iterations for s in chain), "solve s": sum(s.wall_time_s for s in chain),
                 "objective": chain[-1].objective, "worst within 1 SD": rows[-1]["worst within 1 SD"]})
    return rows, chain[-1]


def strategy_rows(strategy: str, able: Gait2D, tta: Gait2D, small: Gait2D, base: GaitProblem) -> list[dict]:
    """The cases of the module docstring for one Hessian strategy."""
    settings = replace(base.solver, hessian=strategy)
    p_chain = replace(base, solver=settings.for_start("standing", True))
    p_winter = replace(base, solver=settings.for_start("winter", True))
    p_solution = replace(base, solver=settings.for_start("reference", True))
    coarse = coarse_nodes(able, p_chain, "standing", "auto")
    rows = (chain_rows("able chain from standing", able, p_chain, "standing", SPEEDS, None)[0]
            + chain_rows("able chain from standing, coarse mesh first", able, p_chain, "standing", SPEEDS, coarse)[0])
    rows += chain_rows("able from Winter", able, p_winter, "winter", (), None)[0]
    winter_rows, winter = chain_rows("able from Winter, coarse mesh first", able, p_winter, "winter", (), coarse)
    rows += winter_rows
    hessian = p_solution.solver.hessian
    p_warm = warm_settings(p_solution)
    small_case = "{:g} m / {:g} kg from reference".format(*SMALL_SUBJECT)
    for case, model, problem, guess in (("able from reference", able, p_warm, "reference"),
                                        (small_case, small, p_warm, "reference"),
                                        ("TTA1 warm from 'able from Winter, coarse mesh first'", tta, p_warm, winter),
                                        ("able from reference, IPOPT's defaults", able, p_solution, "reference"),
                                        ("TTA1 warm, IPOPT's defaults", tta, p_solution, winter)):
        setup = _setup(model, problem)
        rows.append(_row(case, hessian, solve_gait(model, problem, guess=guess), setup))
    return rows


def run(strategies=("exact", "limited-memory", "auto")) -> list[dict]:
    able = Gait2D(default_parameters())
    tta = Gait2D(default_parameters(prosthesis=ProsthesisParameters(side="right")))
    small = Gait2D(default_parameters(*SMALL_SUBJECT))
    start = time.perf_counter()
    standing = solve_standing(able)
    rows = [{"case": "standing", "status": standing.status, "iterations": standing.iterations,
             "solve s": time.perf_counter() - start}]
    base = GaitProblem(nodes=60)
    for strategy in strategies:
        rows += strategy_rows(strategy, able, tta, small, base)
    return rows
