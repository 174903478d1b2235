"""The gait3d task: one predictive gait cycle of the 3D model of chapter IV (section 4.2; Gait3D, able-
bodied or with a transtibial prosthesis and a knee alignment, Table III) for one body, through the
collocation core (`gaitstudy.ocp.solve.solve_gait`).

Options: :class:`gaitstudy.tasks.options.gait3d.Gait3DOptions` (model, subject, problem, start,
solver; their field descriptions are the reference).  The body: the job's study subject if it has one
(mass, height; BMI = mass / height^2, and the 3D muscle factors of :func:`muscle_factors`), else
options.subject.  Starts: a job with a guess job solves from that job's solution (carried to this
body by `standing3d.rescale`, a no-op within one subject, and resampled to the job's points and speed
by `ocp.guess.resample`) at each of start.warm_friction_velocities_m_per_s above the model's friction
velocity v0 (none by default) and then at v0, with IPOPT's warm-start settings (measured on the pilot's
subject 0, 20 points: TTA/REF from its ABLE at v0 1e-3 ended in restoration failures, on both retries
too; via 0.01 -> 0.003 -> 1e-3 m/s it solved in 552, 235 and 527 iterations).  A job without one
starts from the 3D reference data, from the body's standing posture (`standing_start`, section 4.2.3's
start of ABLE), or from a shipped solution of REFERENCE_SOLUTIONS carried to the body in the same way
(start.guess), and goes down the friction continuation
(`ocp.continuation.friction_continuation`: start.friction_velocities_m_per_s above the model's v0, then
the model's v0).  From a shipped solution the continuation is not cut at the v0 it was solved at: on
another body the stiff contact has to be smoothed again (measured on the pilot's subject 1, 20 points:
the 20-point solution at v0 1e-3 m/s carried to the body ended in IPOPT's restoration failure at 1e-3,
also with IPOPT's cold barrier, while 0.01 -> 0.003 -> 1e-3 m/s from it solved in 326, 207 and 478
iterations).  ``seed`` and ``random_start`` are unused (the starts are deterministic).  A failed solve
(or a chain that stops at a failed step) is a JobResult with success False, never an exception; bad
options, a subject or a guess solution the task cannot use raise TaskError.

IPOPT's tol defaults to 1e-4 here (the planar gait's 1e-8 is out of reach in time): measured at 20
points (0.35 s an iteration in the VM then; studies/alignment_3d_pilot.yaml has the figures), the warm
jobs took 1000-2200 iterations at 1e-4; at 1e-6 one job solved that ended in a restoration failure at 1e-4
(TTA/ADD2: 973 iterations) and one that solved at 1e-4 ran into 3000 iterations (TTA/FLE2), so the
tighter tol is a study's retry, not the default.

Outcomes (units in the names; s is r or l; angles are the model's coordinates, OpenSim signs: hip
flexion, adduction and internal rotation positive; taken at the collocation points over the cycle):
  peak_hip_{flexion,adduction,internal_rotation}_s_deg   max of hip_flexion, hip_adduction, hip_rotation
  peak_hip_{extension,abduction,external_rotation}_s_deg min of the same (negative beyond neutral, as
                                        in Table IV)
  peak_{hip,knee}_force_s_n_per_kg      max of the resultant intersegmental force / body mass (N/kg,
                                        Table IV's "N/BW"; `model.osim.joint_loads`).  These are the total
                                        loads across the joint, muscle forces included (the muscles act as
                                        generalized forces), not OpenSim's JointReaction loads of the text,
                                        which leave the muscles' path forces out (Table IV: 22-25 N/kg)
  peak_knee_abduction_moment_s_nm_per_kg_m  max of the knee abduction (valgus) moment on the tibia about
                                        the femur's x axis / (mass x height) (N m/(kg m); x 100 is Table
                                        IV's unit)
  peak_grf_{vertical,propulsive,braking,medial,lateral}_s_bw  max of Fy, Fx, -Fx and of the medial and
                                        lateral components (medial: -Fz on the right foot, +Fz on the left;
                                        ground z points right) of the ground's force on foot s (BW)
  tracking_rms_<angle>_deg              root mean square over the points of the angle minus the 3D
                                        reference (eq 4.14b's 17 angles; deg)
  activation_mean, activation_peak, activation_mean_square  mean, max and mean square of the
                                        activations of the muscles the model has (80 with a prosthesis)
  metabolic_rate_<m>_w_per_kg, cost_of_transport_<m>_j_per_kg_m  mean metabolic rate over the cycle
                                        (W/kg) and eq 5.1's cost of transport (J/kg/m), basal rate
                                        excluded, for each muscle model m of appendix A (Table IV's
                                        model is not named in the text; the alignment studies analyse
                                        umberger, OpenSim's probe; fibre types: `model.osim.fibre_types`).
                                        An outcome only: the 3D collocation spec refuses the metabolic
                                        objective
  duration_s, speed_m_per_s, stride_length_m (= speed x duration), mass_kg, height_m
The trajectory file is `Solution.save`'s.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Mapping, Optional

import casadi as ca
import numpy as np

from .. import metabolics
from ..model.osim.fibre_types import metabolic_properties
from ..model.osim.reference_gait3d import shipped_reference
from ..ocp.continuation import friction_continuation
from ..ocp.guess import Trajectory
from ..ocp.problem import SolverSettings
from ..ocp.solution import Solution
from ..ocp.transcription import Periodicity, collocate
from ..study.subjects import FACTOR_NAMES, SubjectError, pair_factors
from .base import JobResult, TaskError
from .options import parse
from .options.gait3d import Gait3DOptions
from .standing3d import model_of, rescale

SIDES = ("r", "l")
#: (positive peak, negative peak, hip coordinate) per plane.
HIP_PLANES = (("flexion", "extension", "hip_flexion"), ("adduction", "abduction", "hip_adduction"),
              ("internal_rotation", "external_rotation", "hip_rotation"))
#: The model outputs the load outcomes read, per side.
LOAD_OUTPUTS = ("hip_force_per_kg", "knee_force_per_kg", "knee_abduction_moment_per_kg_m")
#: The Gait3D parameter block each subject factor (study.subjects.FACTOR_NAMES) multiplies.
FACTOR_BLOCKS = dict(zip(FACTOR_NAMES, ("fiso_n", "lceopt_m", "vmax_lceopt_per_s", "t_act_s", "t_deact_s",
                                        "width_sq")))
#: The pelvis translations a warm start carries to another body (pelvis_tx is the walking progression,
#: fixed by the speed and the periodicity).
BODY_TRANSLATIONS = ("pelvis_ty", "pelvis_tz")
#: The shipped 3D able-bodied solutions a job without a guess job can start from (start.guess): 8 points
#: at v0 0.1 m/s and 20 points at v0 1e-3 m/s, both at 1 m/s on the unscaled body (how they were made:
#: tools/gait3d_reference/make_reference_solution.py).
REFERENCE_SOLUTIONS = {name: Path(__file__).resolve().parents[1] / "data" / file for name, file in
                       (("reference", "reference_gait3d.npz"), ("reference_20", "reference_gait3d_20.npz"))}


def solve(options: dict, seed: int, guess: Optional[Path], subject: Optional[dict] = None,
          random_start: bool = False) -> JobResult:
    """Solve one 3D gait cycle (module docstring)."""
    opts = parse(Gait3DOptions, options)
    problem = opts.gait_problem()
    started = time.perf_counter()
    chain, label = [], "solution of the guess job" if guess is not None else "reference_data"
    try:
        model = model_of(opts.model.side)
        p = parameters(model, opts, subject)
        v0 = opts.model.friction_velocity_m_per_s
        if guess is not None:
            start, velocities = warm_start(model, guess, p), opts.start.warm_friction_velocities_m_per_s
        else:
            velocities = opts.start.friction_velocities_m_per_s
            if opts.start.guess in REFERENCE_SOLUTIONS:
                path, what = REFERENCE_SOLUTIONS[opts.start.guess], f"start.guess: {opts.start.guess}"
                shipped = load_solution(path, what)
                start = carried(model, shipped, p, f"{what} ({path.name})")
                label = f"shipped solution {path.name} (v0 {friction_velocity(shipped):g} m/s)"
            elif opts.start.guess == "standing":
                start, label = standing_start(model, p, problem), "standing posture"
            else:
                start = "reference_data"
        label = " -> ".join([label] + [f"v0 {v:g} m/s" for v in velocities if v > v0] + [f"v0 {v0:g} m/s"])
        chain = friction_continuation(model, problem, start, p=p, velocities=velocities)
        sol = chain[-1]
        found = outcomes(model, sol, problem) if sol.success else {}
    except TaskError:
        raise
    except Exception as exc:  # a numerical failure is a failed job, not a crash of the study
        return JobResult(status=f"error: {type(exc).__name__}: {exc}", success=False,
                         iterations=sum(s.iterations for s in chain), wall_time_s=time.perf_counter() - started,
                         objective=math.nan, attempts=[_attempt(label, chain)])
    return JobResult(
        status=sol.status, success=sol.success, iterations=sum(s.iterations for s in chain),
        wall_time_s=time.perf_counter() - started, objective=sol.objective, terms=dict(sol.terms),
        weights=dict(sol.weights), outcomes=found, attempts=[_attempt(label, chain)],
        solver={"ipopt_options": SolverSettings(**sol.problem["solver"]).ipopt_options(),  # of the last step
                "nodes": problem.nodes, "scheme": problem.scheme, "model": "gait3d",
                "prosthesis_side": model.prosthesis_side},
        save=sol.save)


def standing_start(model, p: np.ndarray, problem) -> Trajectory:
    """Section 4.2.3's start of ABLE: the body's static standing posture (`model.osim.standing`) at every
    point, moving forward at the problem's speed over the 3D reference's cycle duration (or the
    problem's), lowered at each point until the vertical ground reaction is 1 BW, activations and
    stimulations 0.05, fibres isometric (`model.osim.gait_guess.gait_guess`).  RuntimeError (a failed
    job) when standing does not solve."""
    from ..model.osim.gait_guess import gait_guess
    from ..model.osim.standing import solve_standing

    standing = solve_standing(model, p)
    if not standing.success:
        raise RuntimeError(f"the standing posture of the start did not solve: {standing.status}")
    T = shipped_reference().duration_s if problem.duration_s is None else problem.duration_s
    angles = {name: np.full(problem.nodes, standing.x[i]) for i, name in enumerate(model.coordinates)
              if name not in ("pelvis_tx", "pelvis_ty")}
    X, U = gait_guess(model, p, angles, T, problem.speed_m_per_s)
    return Trajectory(X, U, T, problem.speed_m_per_s)


def _attempt(label: str, chain: list) -> dict:
    """The start and its chain of solves (friction velocity, status, iterations, time, objective)."""
    return {"start": label, "chain": [{"friction_velocity_m_per_s": friction_velocity(s), "status": s.status,
                                       "iterations": s.iterations, "wall_time_s": s.wall_time_s,
                                       "objective": s.objective} for s in chain]}


def friction_velocity(sol) -> float:
    """Eq 4.4-4.5's v0 (m/s) in a solution's p."""
    return float(sol.model_p[sol.model["parameter_names"].index("friction_velocity_m_per_s")])


# ------------------------------------------------------------------------------ body
def parameters(model, opts: Gait3DOptions, subject: Optional[dict] = None) -> np.ndarray:
    """p of the job's body (the study subject, else options.subject) with the options' alignment and
    friction velocity."""
    if subject is None:
        mass, bmi, factors = opts.subject.mass_kg, opts.subject.bmi_kg_per_m2, None
    else:
        mass, bmi = subject["mass_kg"], subject["mass_kg"] / subject["height_m"] ** 2
        factors = muscle_factors(model, subject)
    alignment = opts.model.alignment.blocks() if model.prosthesis_side else None
    p = model.subject_parameters(mass, bmi, factors, alignment=alignment)
    return model.with_friction_velocity(opts.model.friction_velocity_m_per_s, p)


def muscle_pairs(muscles) -> tuple[list[str], list[int]]:
    """The muscle pairs (names without the side suffix _r/_l, in order of first appearance) and each
    muscle's pair index."""
    bases = [m[:-2] if m.endswith(("_r", "_l")) else m for m in muscles]
    pairs = list(dict.fromkeys(bases))
    return pairs, [pairs.index(b) for b in bases]


def muscle_factors(model, subject: dict) -> dict[str, np.ndarray]:
    """Gait3D factor blocks of a study subject (section 4.2.3: F_iso, l_CE,opt, v_max, activation and
    deactivation time and width^2 each ~ N(1, muscle_sd)): one draw per muscle pair
    (`study.subjects.pair_factors` from the subject's own stream (seed, index), so every condition of
    a subject has the same factors and a muscle's _r and _l share one, as the planar legs do)."""
    if "seed" not in subject or "muscle_sd" not in subject:
        raise TaskError("subject: a gait3d subject needs the study's seed and muscle_sd (a study expanded "
                        "for task gait3d carries them)")
    pairs, which = muscle_pairs(model.muscles)
    try:
        drawn = pair_factors(subject["seed"], subject["index"], len(pairs), subject["muscle_sd"])
    except SubjectError as exc:  # a non-positive factor: subjects.muscle_sd near its limit
        raise TaskError(f"subject: {exc}") from None
    return {FACTOR_BLOCKS[name]: np.asarray(values)[which] for name, values in drawn.items()}


def warm_start(model, path: Path, p: np.ndarray):
    """The guess job's solution (a `Solution.save` file) as a start for the body p (:func:`carried`)."""
    return carried(model, load_solution(path, "guess"), p, "guess: the guess job's solution")


def load_solution(path: Path, what: str) -> Solution:
    """A `Solution.save` file; TaskError naming ``what`` and the file if it is not one."""
    try:
        return Solution.load(path)
    except (KeyError, ValueError, OSError) as exc:
        raise TaskError(f"{what}: {path} is not a gait solution ({exc})") from None


def carried(model, sol: Solution, p: np.ndarray, what: str) -> Trajectory:
    """``sol`` as a start for the body p: states and controls carried by `standing3d.rescale`
    (BODY_TRANSLATIONS), at the solution's own points and speed (the solve resamples them to the
    problem's: `ocp.guess.resample`); TaskError naming ``what`` if it is not a solution of this model's
    size."""
    if sol.X.shape[0] != model.nx or sol.U.shape[0] != model.nu or sol.model_p.shape != (model.np,):
        raise TaskError(f"{what} is a solution of another model (states {sol.X.shape[0]}, "
                        f"controls {sol.U.shape[0]}; gait3d: {model.nx}, {model.nu})")
    X, U = rescale(model, sol.X, sol.U, sol.model_p, p, translations=BODY_TRANSLATIONS)
    return Trajectory(X, U, sol.T, sol.speed_m_per_s)


# ------------------------------------------------------------------------------ outcomes
def outcomes(model, sol, problem) -> dict:
    """The outcomes of the module docstring, from the solution's collocation points."""
    per = Periodicity.of(model.collocation_spec(), False)
    Xc, Xdc, Uc, _ = collocate(problem, per, ca.DM(sol.X), ca.DM(sol.U),
                               None if sol.V is None else ca.DM(sol.V), sol.T, sol.speed_m_per_s)
    values = model.outputs.map(sol.nodes)(Xc, Xdc, Uc, sol.model_p)
    signals = {name: np.asarray(v) for name, v in zip(model.output_names, values)}
    X = np.asarray(Xc)
    angles = {name: X[i] for i, name in enumerate(model.coordinates)}
    ref = shipped_reference().at(sol.phases)
    present = model.control_bounds()[1][:model.nm] > 0
    out = cycle_outcomes(sol.T, sol.speed_m_per_s, sol.model["mass_kg"], sol.model["height_m"])
    out.update(hip_angle_peaks(angles))
    out.update(joint_load_peaks({f"{name}_{s}": signals[f"{name}_{s}"].ravel() for name in LOAD_OUTPUTS
                                 for s in SIDES}))
    out.update(grf_peaks(signals["grf_bw"]))
    out.update(tracking_rms(angles, dict(zip(ref.angle_names, ref.angles_mean_rad))))
    out.update(activation_summary(signals["activations"], present))
    out.update(metabolic_costs(model, sol, signals, np.asarray(Uc)))
    return out


def cycle_outcomes(duration_s: float, speed_m_per_s: float, mass_kg: float, height_m: float) -> dict:
    """duration_s, speed_m_per_s, stride_length_m = speed x duration (m), mass_kg, height_m."""
    return {"duration_s": float(duration_s), "speed_m_per_s": float(speed_m_per_s),
            "stride_length_m": float(speed_m_per_s * duration_s), "mass_kg": float(mass_kg),
            "height_m": float(height_m)}


def hip_angle_peaks(angles: Mapping[str, np.ndarray]) -> dict:
    """peak_hip_<positive>_s_deg = max and peak_hip_<negative>_s_deg = min of each hip coordinate
    (HIP_PLANES; ``angles``: coordinate name -> values over the cycle in rad), in deg."""
    out = {}
    for s in SIDES:
        for positive, negative, coordinate in HIP_PLANES:
            deg = np.degrees(np.asarray(angles[f"{coordinate}_{s}"], dtype=float))
            out[f"peak_hip_{positive}_{s}_deg"] = float(deg.max())
            out[f"peak_hip_{negative}_{s}_deg"] = float(deg.min())
    return out


def joint_load_peaks(loads: Mapping[str, np.ndarray]) -> dict:
    """The maxima over the cycle of ``loads`` (Gait3D outputs <LOAD_OUTPUTS>_s -> values):
    peak_hip_force_s_n_per_kg, peak_knee_force_s_n_per_kg, peak_knee_abduction_moment_s_nm_per_kg_m."""
    names = {"hip_force_per_kg": "hip_force_{}_n_per_kg", "knee_force_per_kg": "knee_force_{}_n_per_kg",
             "knee_abduction_moment_per_kg_m": "knee_abduction_moment_{}_nm_per_kg_m"}
    return {f"peak_{names[name].format(s)}": float(np.max(loads[f"{name}_{s}"])) for name in LOAD_OUTPUTS
            for s in SIDES}


def grf_peaks(grf_bw: np.ndarray) -> dict:
    """Per foot (``grf_bw`` rows R Fx Fy Fz, L Fx Fy Fz in BW, ground axes x forward, y up, z right):
    the maxima of Fy (vertical), Fx (propulsive), -Fx (braking), the lateral component (+Fz right, -Fz
    left) and the medial one (its negative)."""
    grf_bw = np.asarray(grf_bw, dtype=float)
    out = {}
    for k, s in enumerate(SIDES):
        fx, fy, fz = grf_bw[3 * k:3 * k + 3]
        lateral = fz if s == "r" else -fz
        out.update({f"peak_grf_vertical_{s}_bw": fy.max(), f"peak_grf_propulsive_{s}_bw": fx.max(),
                    f"peak_grf_braking_{s}_bw": (-fx).max(), f"peak_grf_lateral_{s}_bw": lateral.max(),
                    f"peak_grf_medial_{s}_bw": (-lateral).max()})
    return {k: float(v) for k, v in out.items()}


def tracking_rms(angles: Mapping[str, np.ndarray], reference: Mapping[str, np.ndarray]) -> dict:
    """tracking_rms_<name>_deg = sqrt(mean((angle - reference)^2)) in deg for every angle of
    ``reference`` (name -> values at the same points, rad)."""
    return {f"tracking_rms_{name}_deg": float(np.degrees(np.sqrt(np.mean((np.asarray(angles[name]) - ref) ** 2))))
            for name, ref in reference.items()}


def metabolic_costs(model, sol, signals: Mapping[str, np.ndarray], controls: np.ndarray) -> dict:
    """metabolic_rate_<model>_w_per_kg and cost_of_transport_<model>_j_per_kg_m (eq 5.1: the mean rate
    over the cycle / speed; basal rate excluded, as chapter IV's Table IV) for each muscle model of
    appendix A (metabolics.MUSCLE_MODELS), from the stimulations ``controls`` (rows: the 92 muscles
    first), activations, fibre lengths and velocities, contractile forces and force-length factors at
    the collocation points, by the rectangle rule of step sol.step_s; muscle properties and fibre types
    of `model.osim.fibre_types`, the muscles a prosthesis removes left out."""
    props, present = metabolic_properties(model, sol.model_p)
    rows = {"a": signals["activations"], "lce": signals["lce_m"], "vce": signals["vce_m_per_s"],
            "fce": signals["ce_forces"], "fl": signals["force_length"], "u": controls[:model.nm]}
    sample = metabolics.MuscleSample(**{k: np.asarray(v, dtype=float)[present].T for k, v in rows.items()})
    out = {}
    summaries = metabolics.muscle_model_summaries(sample, props, sol.model["mass_kg"], sol.step_s, sol.speed_m_per_s)
    for name, summary in summaries.items():
        out[f"metabolic_rate_{name}_w_per_kg"] = summary.total
        out[f"cost_of_transport_{name}_j_per_kg_m"] = summary.cost_of_transport
    return out


def activation_summary(activations: np.ndarray, present: np.ndarray) -> dict:
    """Mean, max and mean square of the activations (muscles x points) of the muscles ``present``."""
    a = np.asarray(activations, dtype=float)[np.asarray(present, dtype=bool)]
    return {"activation_mean": float(a.mean()), "activation_peak": float(a.max()),
            "activation_mean_square": float(np.mean(a ** 2))}
