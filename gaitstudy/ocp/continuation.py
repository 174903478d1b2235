"""Continuation chains (chapter III): each solve warm-starts the next.  (Model variants, able-bodied
-> prosthesis -> alignment, are chained by the study runner through ``guess:``.)

  speed:     standing -> gait at increasing speeds -> the problem's speed (one NLP: speed is a parameter)
  mesh:      the speed chain of a cold start on a coarse mesh (``coarse_nodes`` points per simulated
             interval), then the problem's mesh from its last solution
  epsilon:   the smoothing of a metabolic objective, 1e-2 then 1e-3 (chapter V)
  friction:  the 3D model's friction velocity v0 (eq 4.4-4.5, in p) from 0.1 m/s down to p's own
             (1e-4 m/s, section 4.2.1), :func:`friction_continuation`

A solve that starts at a solution (the shipped reference, a guess job's trajectory) uses IPOPT's
warm-start settings (:func:`warm_settings`); the later steps of a chain keep the problem's own.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Iterator, Optional

import numpy as np

from ..model.gait2d import Gait2D
from .problem import DEFAULT_SPEEDS, WARM_START, GaitProblem
from .solution import Solution
from .solve import solve_gait
from .transcription import cycle_fraction

# The coarse mesh of ``coarse_nodes: auto``: this many points per gait cycle (10 for a full cycle, 5 for
# a half), for a muscle-driven model started from these guesses on a problem that tracks Winter's data,
# when the problem has at least COARSE_RATIO times as many points.  Measured at 60 points (1.325 m/s,
# tracking + 10 effort, one core, ``gaitstudy bench gait``): from Winter's data 384 -> 355 iterations in
# all, 14.9 -> 3.6 s, objective 0.40635 -> 0.40119; the chain from standing 636 -> 441, 24.7 -> 4.6 s,
# 0.40635 -> 0.40210.  Two processes at once (so the seconds are inflated): TTA1 from standing 91 -> 11
# s, 0.7379 -> 0.7347; with a metabolic term (weight 0.01) 39 -> 8.6 s, 0.4293 -> 0.4243; a 1.55 m /
# 50 kg subject 23 -> 3.4 s, 0.4555 -> 0.4257; a half cycle of 30 points (5 coarse) 9.2 -> 4.2 s, 0.4033
# -> 0.3991; TTA1 with an asymmetry term (weight 0.001) 182 -> 13 s, 0.8204 -> 0.8188.  Not without
# tracking (effort 10 + regularisation 1e-4: 90 -> 7 s, but to 0.800 against 0.149; 20 and 30 coarse
# points 0.246, 0.463), for the torque-driven model (60 -> 13 s, but to a higher optimum, 1.80 against
# 1.48) or random starts.  With the compiled point blocks (ocp.point_blocks; ``gaitstudy bench gait``):
# from Winter's data 390 -> 309 iterations, 13.3-14.5 -> 2.6-2.7 s; the chain 857 -> 506, 26.9-27.7 ->
# 4.8-5.3 s.  The iteration counts of cold starts move by up to a factor of 3 with rounding-level changes
# of the derivatives (two at a time, coarse first: TTA1 1237 -> 1390 iterations, 15 s; with asymmetry
# 734 -> 2049, 45 s; metabolic 896 -> 570, 6.7 s; the small subject 346 -> 406, 2.5 s; the half cycle
# 550 -> 518, 3.3 s, direct 590, 8.6 s), so each figure above is one sample.  All of these at IPOPT
# tol 1e-4, the default until 2026-12-16, whose objectives are early stops (SolverSettings.tol).  At
# tol 1e-8 (``gaitstudy bench gait``): from Winter's data 690 -> 320 iterations, 21.6-21.9 -> 3.5 s,
# objective 0.400253 -> 0.395181; the chain 1019 -> 941, 29.9 -> 14.8-15.0 s, 0.400254 both (its coarse
# chain ends poorly, objective 13.8 at 0.5 m/s; before the tracking spline of 2026-12-16, 551
# iterations, 6.0-6.5 s).  The chain for six subjects (1.76-1.84 m, 70-75 kg) with 10 coarse points:
# 4.8-8.7 s for five, 15.4 s for the one whose coarse chain ended poorly; with 12 points 7.5-10 s for
# five and 23.2 s for one.  On the next machine (2026-12-16 evening, MUMPS working space 100 %): from
# Winter's data 543 -> 318 iterations, 16.0 -> 4.3-4.6 s, 0.400254 -> 0.395181; the chain 979 -> 677,
# 28.8 -> 9.2-9.4 s, 0.400254 -> 0.396072 (its coarse chain ends well there).
COARSE_POINTS_PER_CYCLE = 10
COARSE_RATIO = 3
# The coarse stage only makes the fine stage's start, so it stops at IPOPT tol COARSE_TOL at the finest
# (a problem's looser tol applies as it is), and the fine stage's barrier starts there (mu_init =
# the coarse tol).  Measured at 60 points, tol 1e-8, from Winter's data, three subjects (1.65/60,
# 1.80/75, 1.90/90 m/kg): coarse stage at 1e-8 487-587 iterations, 7.2-9.0 s; at 1e-4 327-524
# iterations, 3.1-7.2 s, the same optima; the fine stage from mu_init 1e-6 instead of 1e-4 359-582
# iterations, 3.9-8.8 s.
COARSE_TOL = 1e-4
COARSE_STARTS = ("standing", "winter")


def coarse_nodes(model: Gait2D, problem: GaitProblem, guess, setting="auto") -> Optional[int]:
    """The points per simulated interval of the coarse mesh a start from ``guess`` solves on first, or
    None for none.  ``setting``: 'off', a number of points, or 'auto' (COARSE_POINTS_PER_CYCLE above)."""
    if setting == "off":
        return None
    if setting != "auto":
        return int(setting)
    coarse = round(COARSE_POINTS_PER_CYCLE * cycle_fraction(problem.cycle))
    cold = isinstance(guess, str) and guess in COARSE_STARTS
    suited = model.muscle_driven and "tracking" in problem.weights and problem.nodes >= COARSE_RATIO * coarse
    return coarse if cold and suited else None


def mesh_stages(problem: GaitProblem, coarse: Optional[int]) -> tuple[GaitProblem, Optional[GaitProblem]]:
    """The problem the speed chain is solved with and the problem of the solve on the problem's points
    that follows it (None without ``coarse``): ``problem`` on ``coarse`` points with tol at least
    COARSE_TOL, then :func:`warm_settings` from mu_init = that tol."""
    if coarse is None:
        return problem, None
    tol = max(problem.solver.tol, COARSE_TOL)
    mesh = replace(problem, nodes=coarse, solver=replace(problem.solver, tol=tol))
    return mesh, warm_settings(problem, mu_init=tol)


# Starts at a solution (:func:`starts_at_solution`) use WARM_START.  Measured at 60 points, tol 1e-8, one
# solve at a time (2026-12-17): TTA1 from the able solution of three subjects (1.65/60, 1.80/75,
# 1.90/90 m/kg, Winter's data coarse first) 234-340 -> 75-121 iterations, 7.6-9.9 -> 1.8-3.6 s,
# objectives the same or up to 3.2e-3 lower (1.80/75: 0.732242 -> 0.729019); seven subjects
# (1.55/50, 1.65/60, 1.80/75, 1.90/90, 1.95/100, 1.70/85, 1.90/65) from the shipped reference 1388 ->
# 421 iterations, 41.3 -> 12.1 s, 0.7-5.2 s each (1.55/50 the slowest); the optima are local ones
# either way: lower warm for four subjects (1.55/50 0.449467 -> 0.417499, 1.80/75 0.398023 ->
# 0.395181, the reference's own), higher for two (1.90/90 0.500589 -> 0.506686).  The steps of a speed
# continuation (each a change of speed) keep IPOPT's defaults: warm, the chain from standing of six
# subjects (1.55-1.90 m, coarse mesh first, two at a time) took 5410 iterations and 72.8 s against 4695
# and 55.6 s, and two chains ended worse (1.82/73 in a non-gait, 4.53 against 0.3806; 1.55/50 0.4361
# against 0.4198).
SOLUTION_STARTS = ("reference",)


def starts_at_solution(guess) -> bool:
    """Whether a solve from ``guess`` starts at a solution: the shipped reference or a trajectory
    (a Solution or Trajectory), not a guess kind that solves nothing (ocp.problem.COLD_STARTS)."""
    return not isinstance(guess, str) or guess in SOLUTION_STARTS


def warm_settings(problem: GaitProblem, mu_init: float = WARM_START["mu_init"]) -> GaitProblem:
    """``problem`` with WARM_START (its mu_init replaced by ``mu_init``) for the IPOPT fields it
    leaves at IPOPT's defaults (None)."""
    solver = problem.solver
    warm = {**WARM_START, "mu_init": mu_init}
    return replace(problem, solver=replace(solver, **{k: v for k, v in warm.items() if getattr(solver, k) is None}))


def speed_continuation(model: Gait2D, problem: GaitProblem, speeds=DEFAULT_SPEEDS,
                       guess="standing", seed: int = 0, coarse: Optional[int] = None) -> list[Solution]:
    """Solutions at each of ``speeds`` and finally at problem.speed_m_per_s, the first from ``guess``
    (``seed`` seeds a random guess).  With ``coarse`` (points per simulated interval) the chain is
    solved with that many points and one more solve follows on the problem's points, from the last
    coarse solution (:func:`mesh_stages`).  A ``hessian: auto`` is resolved once, for ``guess``,
    and kept through the chain; the first solve starts warm from a solution (:func:`warm_settings`)."""
    problem = replace(problem, solver=problem.solver.for_start(guess, model.muscle_driven))
    mesh, fine = mesh_stages(problem, coarse)
    speeds = (*speeds, problem.speed_m_per_s)
    first = warm_settings(mesh) if starts_at_solution(guess) else mesh
    chain = [solve_gait(model, first, guess=guess, seed=seed, speed=speeds[0])]
    for speed in speeds[1:]:
        chain.append(solve_gait(model, mesh, guess=chain[-1], seed=seed, speed=speed))
    if fine is not None:
        chain.append(solve_gait(model, fine, guess=chain[-1], seed=seed))
    return chain


def epsilon_continuation(model: Gait2D, problem: GaitProblem, guess, epsilons=(1e-2, 1e-3)) -> list[Solution]:
    """Solve with each metabolic smoothing epsilon in turn, each warm-started from the previous."""
    chain: list[Solution] = []
    for eps in epsilons:
        step = replace(problem, metabolic_epsilon=eps)
        chain.append(solve_gait(model, step, guess=chain[-1] if chain else guess))
    return chain


# The steps of a friction continuation before p's own v0 (m/s).  Measured on the 3D model (20 points,
# tracking + 10 effort + 1e-3 regularisation, 1.13 m/s, from the reference data; CasADi's virtual
# machine, one job): from the reference straight at 1e-4 or 1e-3, and from an effort-only 0.01 m/s
# solution to 5e-3 or 1e-3, IPOPT ended in restoration; with these steps every solve succeeded: 239,
# 85, 108, 152, 87, 80, 199 iterations down to 1e-4 (113, 34, 51, 94, 47, 41, 88 s).  With eq 4.14's
# weights (8 points, tol 1e-4) the warm steps with mu_init 1e-6 did not finish a step in 5 min
# (re-solving 0.1 m/s from its own solution); from mu_init = tol = 1e-4: 0.03 in 31, 0.01 in 72
# iterations.
FRICTION_VELOCITIES = (0.1, 0.03, 0.01, 0.003, 0.001, 3e-4)


def friction_steps(model, problem: GaitProblem, guess, p=None,
                   velocities=FRICTION_VELOCITIES) -> Iterator[Solution]:
    """Solve with eq 4.4-4.5's v0 at each of ``velocities`` (those above p's own and, from a
    Solution, below the v0 it was solved with), then with ``p``
    (default model.p0) itself, each solve from the previous one and yielded as it ends; a start at a
    solution with the warm-start settings, the barrier from the problem's tol (the previous step
    stopped there; as :func:`mesh_stages`' fine stage), a cold guess with the problem's own.  For a
    model whose v0 is in p (`Gait3D.with_friction_velocity`).  Stops after the first failed solve."""
    p = model.p0 if p is None else np.asarray(p, dtype=float)
    block = model.param_layout.slices()["friction_velocity_m_per_s"]
    own = float(p[block][0])
    solved = float(guess.model_p[block][0]) if isinstance(guess, Solution) else np.inf
    steps = [model.with_friction_velocity(v0, p) for v0 in velocities if own < v0 < solved] + [p]
    warm = warm_settings(problem, mu_init=max(problem.solver.tol, WARM_START["mu_init"]))
    start = guess
    for step in steps:
        settings = warm if starts_at_solution(start) else problem
        start = solve_gait(model, settings, guess=start, p=step)
        yield start
        if not start.success:
            return


def friction_continuation(model, problem: GaitProblem, guess, p=None,
                          velocities=FRICTION_VELOCITIES) -> list[Solution]:
    """The whole chain of :func:`friction_steps`, ending at the first failed solve."""
    return list(friction_steps(model, problem, guess, p=p, velocities=velocities))
