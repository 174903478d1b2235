"""Solve one gait problem: pick or build the NLP of its structure, make the initial guess, run IPOPT,
derive signals.

The built NLP (``nlp.BuiltNLP``) is shared by every job of one structure (``nlp_store.built_nlp``:
per process and on disk); everything else comes from this call's model and problem.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, replace

import casadi as ca
import numpy as np

from ..model.gait2d import Gait2D
from . import guess as guesses
from .guess import Trajectory
from .nlp import BuiltNLP, parameter_vector, run_ipopt, variable_bounds
from .nlp_store import built_nlp
from .problem import GaitProblem
from .solution import Solution
from .transcription import step_and_previous


@dataclass(frozen=True)
class GaitNLP:
    """One problem's view of the shared built NLP (made per call, never cached)."""

    built: BuiltNLP
    problem: GaitProblem


def gait_nlp(model: Gait2D, problem: GaitProblem, start="standing") -> GaitNLP:
    """The shared built NLP that a solve of (model, problem) from ``start`` uses, with ``problem``
    (its ``hessian: auto`` resolved for ``start``)."""
    problem = replace(problem, solver=problem.solver.for_start(start, model.muscle_driven))
    return GaitNLP(built_nlp(model, problem), problem)


def make_guess(model: Gait2D, problem: GaitProblem, kind, seed: int = 0,
               speed: float | None = None) -> Trajectory:
    """'standing', 'winter', 'reference_data', 'random' or 'random_gait' (seeded by ``seed``),
    'reference' (the shipped solution, scaled), a Trajectory or a Solution (resampled to the problem's
    nodes), at ``speed`` (m/s, default problem.speed_m_per_s)."""
    speed = problem.speed_m_per_s if speed is None else speed
    if isinstance(kind, Solution):
        kind = Trajectory.of(kind)
    if isinstance(kind, Trajectory):
        forward = model.collocation_spec().forward_index
        return guesses.resample(kind, problem.nodes, speed, problem.cycle == "half", (forward, model.nq + forward))
    if kind in guesses.RANDOM_GUESSES:
        return getattr(guesses, kind)(model, problem, speed, seed)
    makers = {"standing": guesses.standing, "winter": guesses.winter, "reference": guesses.reference,
              "reference_data": guesses.reference_data}
    if kind not in makers:
        raise ValueError(f"unknown initial guess {kind!r}; use standing, winter, reference_data, random, "
                         "random_gait, reference or a solution")
    return makers[kind](model, problem, speed)


def solve_gait(model: Gait2D, problem: GaitProblem, guess="standing", seed: int = 0,
               speed: float | None = None, weights: dict | None = None,
               upper_bounds: dict | None = None, p: np.ndarray | None = None) -> Solution:
    """Solve ``problem`` for ``model`` (its p: subject, prosthesis, alignment; ``p`` replaces model.p0)
    from ``guess``, at ``speed`` (default problem.speed_m_per_s), with problem.weights / upper_bounds
    updated by ``weights`` / ``upper_bounds``.  A ``hessian: auto`` is resolved for ``guess`` first."""
    view = gait_nlp(model, problem, guess)
    nlp, problem = view.built, view.problem
    speed = problem.speed_m_per_s if speed is None else speed
    start = make_guess(model, problem, guess, seed, speed)
    V = _derivative_guess(nlp, problem, start, speed) if nlp.decision.has_derivatives else None
    p = model.p0 if p is None else np.asarray(p, dtype=float)
    P = parameter_vector(nlp, model, problem, speed, weights, upper_bounds, p=p)
    result = run_ipopt(nlp, nlp.decision.pack(start.X, start.U, V, start.T), P,
                       variable_bounds(nlp, model, problem, p))
    X, U, V, T = nlp.decision.unpack(result.z)
    signals = {k: np.asarray(v) for k, v in nlp.signal_function(z=result.z, P=P).items()}
    used = {**problem.weights, **(weights or {})}
    return Solution(
        X=X, U=U, V=V, T=float(np.asarray(T).ravel()[0]), status=result.status, success=result.success,
        iterations=result.iterations, wall_time_s=result.wall_time_s, objective=result.objective,
        terms=result.terms, weights={t: float(used[t]) for t in nlp.structure.weighted},
        problem=json.loads(json.dumps(asdict(problem))),
        model=model.description(p),
        model_p=p, speed_m_per_s=float(speed), signals=signals, stats=result.stats)


def _derivative_guess(nlp: BuiltNLP, problem: GaitProblem, traj: Trajectory, speed: float) -> np.ndarray:
    """State derivatives of a guess by backward differences (for the trapezoid scheme)."""
    h, x_prev = step_and_previous(problem, nlp.periodicity, ca.DM(traj.X), traj.T, speed)
    return (traj.X - np.asarray(x_prev)) / float(h)
