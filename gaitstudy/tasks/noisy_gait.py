"""The noisy_gait task: gait over N_s consecutive intervals under joint-moment noise, with shared
open-loop controls and feedback (sections 6.5 and 6.6; :mod:`gaitstudy.ocp.multicycle`).

Start: a guess job's trajectory (a noisy_gait file, or a gait solution of one interval with the same
points per interval), repeated to the series (``multicycle.tile``); without one, the deterministic
gait of one interval is solved as the gait task would (options.start, speed continuation) and
repeated.  The noise (``stochastic.sample_noise``, one sample per point and joint, times the
amplitude) is drawn from options.noise.seed, or from the job's seed when that is null: with a fixed
noise seed a chained amplitude sweep only scales one sample; with the job's seed (replicates) each
job has its own.
At amplitude 0 the gains are held at 0 (without noise they are undetermined, as in the pendulum).
Solver options apply to every solve, except that the warm-start settings (``solver.mu_init``,
``bound_push``, ``bound_frac``) apply only to the series solve, which always starts at an optimum (the
repeated deterministic interval or the guess job's walk); the deterministic start chain from
``options.start`` runs as the gait task's does (IPOPT's own barrier start from a cold guess, the
warm-start settings of ocp.continuation.warm_settings for its first solve from the reference).

Trajectory file (.npz, docs/results-format.md "Noisy gait"): arrays X (n_x, C n), U (total controls,
n_u, C n), U0 (n_u, n), durations (C, full-cycle durations T_c, s), gains ([Kp, Kd]), noise (n_w, C n,
N m), model_p, signal_<name> (name: joint_angles, joint_velocities, controls, joint_moments, grf_bw,
contact_positions, activations) over the series, and curve_<name> (intervals, sides, rows, 101)
from :func:`gaitstudy.walk.curves` with curve_phase; JSON ``header``: task, options, seed, status,
success, objective, terms, weights, outcomes, cycles, nodes, cycle, speed_m_per_s, noise_joints,
interval (the template Solution header of one interval).
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, replace
from pathlib import Path
from typing import Callable, Optional

import casadi as ca
import numpy as np

from .. import walk
from ..model import Gait2D
from ..npz import write_npz
from ..ocp import multicycle
from ..ocp.problem import WARM_START, GaitProblem
from ..ocp.solution import Solution
from ..ocp.stochastic import sample_noise
from .base import JobResult, TaskError
from .gait import start_chain, subject_parameters
from .options import parse
from .options.noisy_gait import NoisyGaitOptions

TASK = "noisy_gait"


def load_start(path: Path, nlp: multicycle.BuiltMultiCycle, speed: float) -> np.ndarray:
    """z for ``nlp`` from a noisy_gait trajectory or a one-interval gait solution (TaskError if the
    file is unreadable or has another number of points per interval)."""
    try:
        with np.load(Path(path), allow_pickle=False) as data:
            header = json.loads(str(data["header"]))
            if header.get("task") == TASK:
                X, U0, T, k = data["X"], data["U0"], data["durations"], data["gains"]
            else:
                sol = Solution.load(path)
                X, U0, T, k = sol.X, sol.U, [sol.T], None
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise TaskError(f"task guess '{path}' is not a readable gait or noisy_gait trajectory: {err}") from None
    try:
        return multicycle.tile(nlp.structure, X, U0, T, speed, k)
    except ValueError as err:
        raise TaskError(f"task guess '{path}': {err}") from None


def cold_start(problem: GaitProblem) -> GaitProblem:
    """``problem`` without the warm-start settings (the fields of WARM_START: IPOPT's defaults)."""
    return replace(problem, solver=replace(problem.solver, **dict.fromkeys(WARM_START)))


def solve(options: dict, seed: int, guess: Optional[Path], subject: Optional[dict] = None,
          random_start: bool = False) -> JobResult:
    """Solve the noisy series of ``options`` under the noise of ``seed`` (module docstring)."""
    opts = parse(NoisyGaitOptions, options)
    model = Gait2D(subject_parameters(opts, subject))
    problem, noise_opts = opts.gait_problem(), opts.noise
    nlp = multicycle.built_multicycle(model, problem, noise_opts.cycles, noise_opts.joints, noise_opts.feedback)
    s = nlp.structure
    attempts, chain = [], []
    if guess is not None:
        z0, source = load_start(guess, nlp, problem.speed_m_per_s), "trajectory of the guess job"
    else:
        chain, source = start_chain(model, cold_start(problem), opts.start.guess, opts.start.speeds, seed,
                                    random_start, opts.start.coarse_nodes)
        last = chain[-1]
        attempts.append({"deterministic_interval": [{"speed_m_per_s": c.speed_m_per_s, "nodes": c.nodes,
                                                    "status": c.status,
                                                    "iterations": c.iterations, "wall_time_s": c.wall_time_s}
                                                   for c in chain]})
        if not last.success:
            return _failed(chain, attempts, source)
        z0 = multicycle.tile(s, last.X, last.U, [last.T], problem.speed_m_per_s)
    noise_seed = seed if noise_opts.seed is None else noise_opts.seed
    xi = sample_noise(noise_seed, 1, s.nodes, s.n_noise, noise_opts.distribution)[0].T
    noise = noise_opts.amplitude_nm * xi
    limits = ([noise_opts.max_gain_p, noise_opts.max_gain_d] if noise_opts.amplitude_nm > 0
              else [0.0, 0.0])[:s.n_gains]
    res = multicycle.solve(nlp, model, problem, z0, noise, limits)
    X, U0, T, k = nlp.decision.unpack(res.z)
    template = _template(model, problem, res)
    sols = walk.interval_solutions(template, s.cycles, X, res.signals["controls"], T, res.signals)
    outcomes = _outcomes(res, sols, k, noise) if res.success else {}
    attempts.append({"start": source, "status": res.status, "iterations": res.iterations,
                     "wall_time_s": res.wall_time_s, "objective": res.objective})
    header = {"task": TASK, "options": opts.model_dump(mode="json"), "seed": seed, "noise_seed": noise_seed,
              "status": res.status, "success": res.success, "objective": res.objective, "terms": res.terms,
              "weights": dict(problem.weights), "outcomes": outcomes, "cycles": s.cycles,
              "nodes": s.gait.nodes, "cycle": s.gait.cycle, "speed_m_per_s": problem.speed_m_per_s,
              "noise_joints": list(s.noise_joints), "gains": ["kp", "kd"][:s.n_gains],
              "interval": {"problem": template.problem, "model": template.model}}
    arrays = {"X": X, "U": res.signals["controls"], "U0": U0, "durations": T, "gains": k, "noise": noise,
              "model_p": model.p0, **{f"signal_{name}": v for name, v in res.signals.items()},
              "curve_phase": walk.CURVE_GRID,
              **{f"curve_{name}": v for name, v in walk.curves(sols).items()}}
    solver = {"name": "ipopt", "casadi_version": ca.__version__, "cycles": s.cycles, "nodes": s.gait.nodes,
              "variables": nlp.decision.size, "constraints": nlp.n_dynamics + nlp.n_path,
              "build_time_s": nlp.setup_s, "ipopt_options": problem.solver.ipopt_options()}
    return JobResult(status=res.status, success=res.success,
                     iterations=res.iterations + sum(c.iterations for c in chain),
                     wall_time_s=res.wall_time_s + sum(c.wall_time_s for c in chain),
                     objective=res.objective, terms=res.terms, weights=dict(problem.weights),
                     outcomes=outcomes, attempts=attempts, solver=solver, save=_writer(arrays, header))


def _template(model: Gait2D, problem, res: multicycle.MultiCycleResult) -> Solution:
    """The fields every interval's Solution shares (X, U, T and signals are set per interval)."""
    return Solution(
        X=np.zeros((0, 0)), U=np.zeros((0, 0)), T=math.nan, status=res.status, success=res.success,
        iterations=res.iterations, wall_time_s=res.wall_time_s, objective=res.objective, terms=res.terms,
        weights=dict(problem.weights), problem=json.loads(json.dumps(asdict(problem))),
        model={"actuation": model.params.actuation, "prosthesis_side": model.prosthesis_side,
               "height_m": model.params.body.height_m, "mass_kg": model.params.body.total_mass_kg},
        model_p=np.asarray(model.p0), speed_m_per_s=problem.speed_m_per_s)


def _outcomes(res: multicycle.MultiCycleResult, sols: list, k: np.ndarray, noise: np.ndarray) -> dict:
    """walk.walk_outcomes plus the gains, the terms and the noise actually applied (RMS, N m)."""
    out = walk.walk_outcomes(sols)
    out.update({"gain_p": float(k[0]) if k.size else 0.0, "gain_d": float(k[1]) if k.size else 0.0,
                "noise_rms_nm": float(np.sqrt(np.mean(noise ** 2))) if noise.size else 0.0})
    out.update({f"term_{name}": value for name, value in res.terms.items()})
    return out


def _failed(chain: list, attempts: list, start: str) -> JobResult:
    """The result of a series that could not start: its deterministic interval failed."""
    last = chain[-1]
    return JobResult(status=f"deterministic interval: {last.status}", success=False,
                     iterations=sum(c.iterations for c in chain), wall_time_s=sum(c.wall_time_s for c in chain),
                     objective=last.objective, terms=dict(last.terms),
                     attempts=attempts + [{"start": start}])


def _writer(arrays: dict, header: dict) -> Callable[[Path], Path]:
    def save(path) -> Path:
        return write_npz(path, json.dumps(header, default=float), **arrays)
    return save
