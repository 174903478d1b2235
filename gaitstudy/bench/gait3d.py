"""``gaitstudy bench gait3d``: predictive 3D gait (chapter IV's model) through the collocation core.

Cases (full cycle, 1 m/s as section 4.2.3 and studies/alignment_3d.yaml; tracking + 150 effort + 0.5
trunk + 10 shoulder + 1e-3 regularisation, eq 4.14; IPOPT tol 1e-4; one process, BLAS threads pinned
to 1):
  per iteration              ITERATIONS iterations of a cold start from the reference data (eq 4.4-4.5's
                             v0 = 0.1 m/s in p) on PROFILE_NODES points, with the point blocks compiled
                             and in CasADi's virtual machine: where an iteration's time goes
  ABLE                       the able-bodied gait on NODES points from the shipped 20-point solution
                             (start.guess reference_20, v0 = 1e-3 m/s) resampled, down the friction steps
                             FRICTION_STEPS to its v0 with the warm-start settings, one row per step:
                             the alignment studies' first job as far as v0 = 1e-3 m/s (the 60-point study
                             goes on to 1e-4 m/s)
  TTA/REF, TTA/INR2          the right transtibial prosthesis warm from ABLE down the same friction
                             steps, one row per step, then 10 deg internal rotation of the socket warm
                             from TTA/REF at v0 (a misalignment job)
Each row: status, iterations, solve s, s per iteration, setup s (NLP build, with a cold cache the
compile of the model's point blocks, about 7 min for each of ABLE and TTA), objective, the process's
peak memory so far (the issue's goal: one 3D job within 4 GB), and the split of
the solve time into function evaluations (objective, gradient, constraints, Jacobian, Hessian) and
IPOPT's own (linear algebra and bookkeeping), as ``bench gait``.  The point blocks are compiled except
in the virtual-machine row (the 3D Jacobian and Hessian in column blocks:
ocp.point_blocks.MAX_COMPILED_INSTRUCTIONS).
"""

from __future__ import annotations

import resource
import time
from dataclasses import replace
from typing import Iterator

from ..ocp.continuation import FRICTION_VELOCITIES, friction_steps
from ..ocp.guess import Trajectory
from ..ocp.nlp_store import built_nlp
from ..ocp.problem import GaitProblem, SolverSettings
from ..ocp.solution import Solution
from ..ocp.solve import solve_gait
from ..tasks.options.standing3d import AlignmentOptions
from .gait import split

NODES = 60
PROFILE_NODES = 20
SPEED = 1.0
ITERATIONS = 100
WEIGHTS = {"tracking": 1.0, "effort": 150.0, "trunk": 0.5, "shoulder": 10.0, "regularisation": 1e-3}
#: The ABLE and TTA/REF rows' friction velocities above the shipped solution's v0 (m/s; the alignment
#: studies' start.friction_velocities_m_per_s and start.warm_friction_velocities_m_per_s).
FRICTION_STEPS = (0.01, 0.003)
#: The TTA/INR2 row's alignment (Table III: 10 deg internal rotation).
INR2 = {"rotation_deg": 10.0}


def _row(case: str, sol, setup_s: float = 0.0) -> dict:
    return {"case": case, "status": sol.status, "iterations": sol.iterations, "solve s": sol.wall_time_s,
            "s per iteration": sol.wall_time_s / max(sol.iterations, 1), "setup s": setup_s,
            "objective": sol.objective, "peak memory GB": peak_memory_gb(), **split(sol.stats, sol.wall_time_s)}


def peak_memory_gb() -> float:
    """The process's peak resident memory so far (GB; getrusage's ru_maxrss, kB on Linux): after a row,
    what the benchmark's largest job up to it needed."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6


def _built(model, problem: GaitProblem) -> float:
    """Build (or load) the NLP of (model, problem); the seconds it took."""
    start = time.perf_counter()
    built_nlp(model, problem)
    return time.perf_counter() - start


def _warm(model, problem: GaitProblem, guess, p, velocities=()) -> Iterator[tuple[float, Solution]]:
    """(setup s, solve) for each solve of ocp.continuation.friction_steps from ``guess`` (a Solution or
    Trajectory) at ``velocities`` and then at the body and v0 of p, as it ends; the setup, the NLP's
    build, is in the first."""
    setup_s = _built(model, problem)
    for k, sol in enumerate(friction_steps(model, problem, guess, p=p, velocities=velocities)):
        yield (setup_s if k == 0 else 0.0), sol


def run(nodes: int = NODES, profile_nodes: int = PROFILE_NODES) -> Iterator[dict]:
    """The rows of the module docstring, each yielded as it is measured (the whole run takes more than
    an hour at 60 points)."""
    from ..tasks.gait3d import REFERENCE_SOLUTIONS, friction_velocity
    from ..tasks.standing3d import model_of

    able = model_of(None)
    profile = GaitProblem(nodes=profile_nodes, weights=WEIGHTS, speed_m_per_s=SPEED,
                          solver=replace(SolverSettings(), tol=1e-4))
    for compiled in (True, False):
        capped = replace(profile, solver=replace(profile.solver, compile=compiled, max_iter=ITERATIONS))
        setup_s = _built(able, capped)
        sol = solve_gait(able, capped, guess="reference_data", p=able.with_friction_velocity(FRICTION_VELOCITIES[0]))
        yield _row(f"per iteration, {'compiled' if compiled else 'virtual machine'}, {profile_nodes} points",
                   sol, setup_s)
    problem = replace(profile, nodes=nodes)
    shipped = Solution.load(REFERENCE_SOLUTIONS["reference_20"])
    # plain trajectories, as the gait3d task's carried starts: friction_steps cuts a Solution's steps at its v0
    for setup_s, able_sol in _warm(able, problem, Trajectory.of(shipped), shipped.model_p, FRICTION_STEPS):
        yield _row(f"ABLE, {nodes} points, from the shipped 20-point solution, v0 {friction_velocity(able_sol):g} m/s",
                   able_sol, setup_s)
    if not able_sol.success:
        return
    tta = model_of("r")
    ref_p = tta.with_friction_velocity(friction_velocity(able_sol))
    for setup_s, ref in _warm(tta, problem, Trajectory.of(able_sol), ref_p, FRICTION_STEPS):
        yield _row(f"TTA/REF, {nodes} points, warm from ABLE, v0 {friction_velocity(ref):g} m/s", ref, setup_s)
    if ref.success:
        values = tta.param_layout.unpack(ref_p.copy())
        values.update(AlignmentOptions(**INR2).blocks())
        for setup_s, inr2 in _warm(tta, problem, ref, tta.pack(values)):
            yield _row(f"TTA/INR2, {nodes} points, warm from TTA/REF", inr2, setup_s)

