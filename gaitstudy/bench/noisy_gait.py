"""The noisy gait of section 6.5 for ``gaitstudy bench stochastic``: time against the number of
half cycles N_s.

Torque-driven model, 30 points per half cycle, tracking + 0.001 effort (eq 6.30), uniform noise on
the six joint moments (seed 0), shared feedback.  The deterministic half cycle is solved once (from
the shipped reference kinematics); for each N_s it is repeated and solved through the amplitudes
0 -> 1 -> 10 N m (each from the last), once with IPOPT's default barrier start and once with the
warm-start settings ocp.problem.WARM_START (a small initial barrier parameter and little push into
the interior, so a step starts at the previous optimum instead of being moved away from it).
Columns per N_s and start: NLP variables, build s, iterations and solve s of the three steps
together, ms per iteration, evaluation / IPOPT split of the 10 N m step (bench.gait.split), the
objective and the lowest swing clearance at 10 N m.
"""

from __future__ import annotations

import time
from dataclasses import replace

from .. import walk
from ..model import Gait2D, layout
from ..ocp import multicycle
from ..ocp.problem import WARM_START
from ..ocp.solve import solve_gait
from ..ocp.stochastic import sample_noise
from ..tasks.options import parse
from ..tasks.options.gait import GaitOptions
from .gait import EVALUATIONS, split

CYCLES = (1, 2, 5, 10)
AMPLITUDES_NM = (0.0, 1.0, 10.0)
STARTS = {"IPOPT default": {}, "warm": WARM_START}
OPTIONS = {"model": {"actuation": "torques"},
           "problem": {"nodes": 30, "cycle": "half", "weights": {"tracking": 1.0, "effort": 0.001}}}


def rows() -> list[dict]:
    opts = parse(GaitOptions, OPTIONS)
    model, problem = Gait2D(opts.parameters()), opts.gait_problem()
    start = solve_gait(model, problem, guess="reference")
    out = []
    for (start_name, settings), cycles in ((s, c) for s in STARTS.items() for c in CYCLES):
        step = replace(problem, solver=replace(problem.solver, **settings))
        began = time.perf_counter()
        nlp = multicycle.build(multicycle.multicycle_structure(model, step, cycles, layout.JOINTS,
                                                               "shared"), model)
        build_s = time.perf_counter() - began
        z = multicycle.tile(nlp.structure, start.X, start.U, [start.T], problem.speed_m_per_s)
        xi = sample_noise(0, 1, nlp.structure.nodes, 6, "uniform")[0].T
        iterations, solve_s = 0, 0.0
        for amplitude in AMPLITUDES_NM:
            limits = [1000.0, 100.0] if amplitude else [0.0, 0.0]
            res = multicycle.solve(nlp, model, step, z, amplitude * xi, limits)
            iterations, solve_s = iterations + res.iterations, solve_s + res.wall_time_s
            if not res.success:
                break
            z = res.z
        X, U0, T, k = nlp.decision.unpack(res.z)
        sols = walk.interval_solutions(replace(start, signals={}), cycles, X, res.signals["controls"], T, res.signals)
        times = split(res.stats, res.wall_time_s)
        out.append({"problem": f"noisy gait, {start_name} start", "cycles": cycles,
                    "variables": nlp.decision.size, "build s": build_s,
                    "status": res.status, "iterations": iterations, "solve s": solve_s,
                    "ms per iteration": 1e3 * solve_s / max(iterations, 1),
                    "eval s (10 N m)": sum(times[f"{k} s"] for k in EVALUATIONS), "ipopt s (10 N m)": times["ipopt s"],
                    "objective": res.objective,
                    "min clearance mm": 1e3 * walk.walk_outcomes(sols)["swing_clearance_m_min"]})
    return out
