"""``gaitstudy bench gait3d``: predictive 3D gait (chapter IV's model) through the collocation core.

Cases (full cycle, 1 m/s as section 4.2.3 and studies/alignment_3d.yaml; tracking + 150 effort + 0.5
trunk + 10 shoulder + 1e-3 regularisation, eq 4.14; IPOPT tol 1e-4; one process, BLAS threads pinned
to 1):
  per iteration              ITERATIONS iterations of the cold start below, with the point blocks
                             compiled and in CasADi's virtual machine: where an iteration's time goes
  reference data, v0 0.1     a cold start from the reference data with the friction smoothed
                             (eq 4.4-4.5's v0 = 0.1 m/s in p), on NODES_3D points
  friction continuation      from that solution down to the model's v0 = 1e-4 m/s
                             (ocp.continuation.FRICTION_VELOCITIES), one row per step
Each row: status, iterations, solve s, s per iteration, objective, and the split of the solve time
into function evaluations (objective, gradient, constraints, Jacobian, Hessian) and IPOPT's own
(linear algebra and bookkeeping), as ``bench gait``.  The point blocks are compiled except in the
virtual-machine row (the 3D Jacobian and Hessian in column blocks:
ocp.point_blocks.MAX_COMPILED_INSTRUCTIONS); with a cold cache the first row's setup includes their
compile (about 7 min).
"""

from __future__ import annotations

import time
from dataclasses import replace

from ..ocp.continuation import FRICTION_VELOCITIES, friction_continuation
from ..ocp.nlp_store import built_nlp
from ..ocp.problem import GaitProblem, SolverSettings
from ..ocp.solve import solve_gait
from .gait import split

NODES_3D = 20
SPEED = 1.0
ITERATIONS = 100
WEIGHTS = {"tracking": 1.0, "effort": 150.0, "trunk": 0.5, "shoulder": 10.0, "regularisation": 1e-3}


def _row(case: str, sol, setup_s: float = 0.0) -> dict:
    return {"case": case, "status": sol.status, "iterations": sol.iterations, "solve s": sol.wall_time_s,
            "s per iteration": sol.wall_time_s / max(sol.iterations, 1), "setup s": setup_s,
            "objective": sol.objective, **split(sol.stats, sol.wall_time_s)}


def run(nodes: int = NODES_3D) -> list[dict]:
    """The rows of the module docstring."""
    from ..model.osim.gait3d import Gait3D

    start = time.perf_counter()
    model = Gait3D()
    model_s = time.perf_counter() - start
    problem = GaitProblem(nodes=nodes, weights=WEIGHTS, speed_m_per_s=SPEED,
                          solver=replace(SolverSettings(), tol=1e-4))
    cold_p = model.with_friction_velocity(FRICTION_VELOCITIES[0])
    rows = []
    for compiled in (True, False):
        capped = replace(problem, solver=replace(problem.solver, compile=compiled, max_iter=ITERATIONS))
        start = time.perf_counter()
        built_nlp(model, capped)
        setup_s = time.perf_counter() - start
        sol = solve_gait(model, capped, guess="reference_data", p=cold_p)
        rows.append(_row(f"per iteration, {'compiled' if compiled else 'virtual machine'}, {nodes} points", sol,
                         setup_s))
    start = time.perf_counter()
    built_nlp(model, problem)
    setup_s = model_s + time.perf_counter() - start
    first = solve_gait(model, problem, guess="reference_data", p=cold_p)
    rows.append(_row(f"reference data, v0 {FRICTION_VELOCITIES[0]:g} m/s, {nodes} points", first, setup_s))
    if not first.success:
        return rows
    chain = friction_continuation(model, problem, first, velocities=FRICTION_VELOCITIES[1:])
    for sol in chain:
        v0 = float(sol.model_p[model.param_layout.slices()["friction_velocity_m_per_s"]][0])
        rows.append(_row(f"friction continuation, v0 {v0:g} m/s", sol))
    total = [first, *chain]
    rows.append({"case": "total", "status": chain[-1].status, "iterations": sum(s.iterations for s in total),
                 "solve s": sum(s.wall_time_s for s in total),
                 "s per iteration": sum(s.wall_time_s for s in total) / max(sum(s.iterations for s in total), 1),
                 "objective": chain[-1].objective})
    return rows
