"""The standing3d task: static standing of the 3D model of chapter IV (Gait3D, section 4.2.1) for one
model variant (able-bodied or a transtibial prosthesis with a knee alignment, Table III) and one
body (section 4.2.3 scaling), solved with IPOPT by `gaitstudy.model.osim.standing.solve_standing`.

Options: :class:`gaitstudy.tasks.options.standing3d.Standing3DOptions` (model, subject, start,
solver; their field descriptions are the reference).  Starts: the guess job's posture if the job has
one (scaled to this body), then ``start.guess`` (reference_body: the unscaled body with the same model
and alignment solved from the default posture, then scaled to the subject and solved again; default:
`standing.initial_guess` of the subject), then the other of the two.  ``start.keep: lowest`` (the
default) solves from each and keeps the successful solve of lowest objective (standing has local
optima: a TTA start from the default posture can end leaning on the intact leg at 4 x the sum a^2);
``first`` stops at the first success.  ``attempts`` lists every solve (start, status, iterations,
objective, wall time); ``iterations`` sums them.

What standing minimises (standing.py): sum a^2 plus a small regularisation of the rotational
coordinates and the arm torques; ``objective`` is that total, ``terms`` has sum a^2 alone.

Outcomes (units in the names; angles are the model's coordinates, OpenSim signs: hip flexion +,
hip adduction +, hip internal rotation +, knee_angle negative in flexion, ankle dorsiflexion +):
  grf_vertical_{right,left,total}_bw   vertical ground reaction per foot and both (body weights)
  grf_vertical_right_share              right foot's fraction of the total vertical force (-)
  grf_{ap,ml}_{right,left}_bw           forward (+x) and rightward (+z) ground reaction (body weights)
  pelvis_height_m, com_height_m         pelvis_ty and the centre of mass above the ground (m)
  {hip_flexion,hip_adduction,hip_rotation,knee_angle,ankle_angle}_{r,l}_deg
  pelvis_{tilt,list}_deg, lumbar_{extension,bending}_deg
  trunk_lean_sagittal_deg, trunk_lean_frontal_deg  pelvis_tilt + lumbar_extension and pelvis_list +
                                        lumbar_bending (the global trunk angles of eq 4.14d)
  sum_activation_squared                sum a^2 over the 92 muscles (-)
  residual_max                          largest |f| of the model's residual at the posture (rows in
                                        N m, N, 1/s and -: eq 4.1, 4.7, 4.6)
  equilibrium_residual_max_bw           largest |eq 4.1 row| / body weight (m for moments, - for forces)
  mass_kg, height_m                     the body
The trajectory file (npz, `gaitstudy.npz.write_npz`) holds x (the state, v = 0), u and p, with a JSON
header naming the coordinates, states, controls and the body.
"""

from __future__ import annotations

import json
import math
import time
from functools import lru_cache
from pathlib import Path
from typing import Optional

import numpy as np

from ..npz import write_npz
from .base import JobResult, TaskError
from .options import parse
from .options.standing3d import Standing3DOptions

ANGLES = ("hip_flexion", "hip_adduction", "hip_rotation", "knee_angle", "ankle_angle")
TRANSLATIONS = ("pelvis_tx", "pelvis_ty", "pelvis_tz")


@lru_cache(maxsize=3)
def model_of(side: Optional[str]):
    """The Gait3D of ``side`` (None, 'r', 'l'), built once per process (its Functions take seconds)."""
    from ..model.osim.gait3d import Gait3D
    return Gait3D(side)


def parameters(model, opts: Standing3DOptions, reference_body: bool = False) -> np.ndarray:
    """p of the options' subject (or of the unscaled model) with the options' alignment."""
    alignment = opts.model.alignment.blocks() if model.prosthesis_side else {}
    if reference_body:
        mass, bmi = model.model_mass_kg, model.model_mass_kg / model.reference_height_m ** 2
    else:
        mass, bmi = opts.subject.mass_kg, opts.subject.bmi_kg_per_m2
    return model.subject_parameters(mass, bmi, alignment=alignment)


def _scales(model, p) -> tuple[float, float]:
    P = model.param_layout.unpack(np.asarray(p, dtype=float))
    return float(P["mass_scale"][0]), float(P["length_scale"][0])


def rescale(model, x, u, p_from, p_to, translations=TRANSLATIONS) -> tuple[np.ndarray, np.ndarray]:
    """A posture (x, u), or a trajectory (their columns), of the body p_from carried to the body p_to:
    the ``translations`` (pelvis coordinates) and their velocities by the length ratio, fibre lengths by
    the ratio of l_CE,opt (per muscle: the length ratio times that of any muscle factors), arm torques
    by mass x length."""
    mu0, lam0 = _scales(model, p_from)
    mu1, lam1 = _scales(model, p_to)
    lceopt = [model.param_layout.unpack(np.asarray(p, dtype=float))["lceopt_m"] for p in (p_from, p_to)]
    x, u = np.array(x, dtype=float), np.array(u, dtype=float)
    for name in translations:
        i = model.coordinates.index(name)
        x[[i, model.nq + i]] *= lam1 / lam0
    x[model.S] *= (lceopt[1] / lceopt[0]).reshape((-1,) + (1,) * (x.ndim - 1))
    u[model.nm:] *= (mu1 * lam1) / (mu0 * lam0)
    return x, u


def load_posture(path: Path, model, p) -> tuple[np.ndarray, np.ndarray]:
    """(x, u) of a standing3d trajectory file, scaled to the body p; TaskError if it is not one of this
    model's size."""
    with np.load(path) as data:
        if not {"x", "u", "p"} <= set(data.files):
            raise TaskError(f"guess: {path} is not a standing3d trajectory (needs x, u, p)")
        x, u, p_from = data["x"], data["u"], data["p"]
    if x.shape != (model.nx,) or u.shape != (model.nu,) or p_from.shape != (model.np,):
        raise TaskError(f"guess: {path} holds a posture of another model size")
    return rescale(model, x, u, p_from, p)


def solve(options: dict, seed: int, guess: Optional[Path], subject: Optional[dict] = None,
          random_start: bool = False) -> JobResult:
    """Solve static standing (see the module docstring); ``seed`` and ``random_start`` are unused (the
    standing NLP has one deterministic start per kind).  A failed solve is a JobResult with success
    False, never an exception; bad options raise TaskError naming the field."""
    opts = parse(Standing3DOptions, options)
    if subject is not None:
        raise TaskError("subject: the standing3d task takes no virtual subject (set options.subject)")
    started = time.perf_counter()
    attempts: list[dict] = []
    try:
        model = model_of(opts.model.side)
        p = parameters(model, opts)
        best = _solve_starts(model, opts, p, guess, attempts)
    except TaskError:
        raise
    except Exception as exc:  # a numerical failure is a failed job, not a crash of the study
        return JobResult(status=f"error: {type(exc).__name__}: {exc}", success=False,
                         iterations=sum(a.get("iterations", 0) for a in attempts),
                         wall_time_s=time.perf_counter() - started, objective=math.nan, attempts=attempts)
    solver = {"ipopt_options": {"tol": opts.solver.tol, "max_iter": opts.solver.max_iter,
                                "mu_strategy": "adaptive"},
              "model": "gait3d", "prosthesis_side": model.prosthesis_side}
    result = JobResult(
        status=best.status, success=best.success, iterations=sum(a["iterations"] for a in attempts),
        wall_time_s=time.perf_counter() - started, objective=best.objective,
        terms={"sum_activation_squared": float(np.sum(best.x[model.A] ** 2))},
        outcomes=outcomes(model, best, opts) if best.success else {}, attempts=attempts, solver=solver,
        save=_writer(model, best, opts))
    return result


def _solve_starts(model, opts: Standing3DOptions, p, guess: Optional[Path], attempts: list):
    """Solve from the starts (module docstring): the kept solve (the lowest successful objective, or with
    keep: first the first success), else the last attempt; every solve is appended to ``attempts``."""
    from ..model.osim.standing import solve_standing

    def run(label: str, start_xu, p_run=p):
        t = time.perf_counter()
        r = solve_standing(model, p_run, print_level=opts.solver.print_level, tol=opts.solver.tol,
                           max_iter=opts.solver.max_iter, guess=start_xu)
        attempts.append({"start": label, "status": r.status, "success": r.success, "iterations": r.iterations,
                         "objective": r.objective, "wall_time_s": time.perf_counter() - t,
                         "grf_vertical_right_bw": float(r.grf_bw[1]), "kept": False})
        index[id(r)] = len(attempts) - 1
        return r

    index: dict = {}

    def reference_body():
        p_ref = parameters(model, opts, reference_body=True)
        if np.allclose(_scales(model, p_ref), _scales(model, p), rtol=1e-12, atol=0):
            return run("default", None)  # the subject is the reference body
        first = run("reference body (default posture)", None, p_ref)
        if not first.success:
            return first
        return run("reference body, scaled to the subject", rescale(model, first.x, first.u, p_ref, p))

    def default():
        done = [a for a in attempts if a["start"] == "default"]
        return run("default", None) if not done else None  # None: the same solve was tried

    kinds = {"reference_body": reference_body, "default": default}
    order = [opts.start.guess] + [k for k in kinds if k != opts.start.guess]
    starts = []
    if guess is not None:
        starts.append(lambda: run("posture of the guess job", load_posture(Path(guess), model, p)))
    starts += [kinds[k] for k in order]
    results = []
    for start in starts:
        result = start()
        if result is None:
            continue
        results.append(result)
        if opts.start.keep == "first" and (result.success or not opts.start.fallback):
            break
    succeeded = [r for r in results if r.success]
    best = min(succeeded, key=lambda r: r.objective) if succeeded else results[-1]
    attempts[index[id(best)]]["kept"] = True
    return best


def outcomes(model, r, opts: Standing3DOptions) -> dict:
    """The scalar outcomes of the module docstring (units in the names)."""
    q = {name: float(r.x[i]) for i, name in enumerate(model.coordinates)}
    deg = {name: math.degrees(v) for name, v in q.items()}
    grf = np.asarray(r.grf_bw, dtype=float)
    total = grf[1] + grf[4]
    out = {"mass_kg": opts.subject.mass_kg, "height_m": opts.subject.height_m,
           "grf_vertical_right_bw": grf[1], "grf_vertical_left_bw": grf[4], "grf_vertical_total_bw": total,
           "grf_vertical_right_share": grf[1] / total if total else math.nan,
           "grf_ap_right_bw": grf[0], "grf_ml_right_bw": grf[2], "grf_ap_left_bw": grf[3], "grf_ml_left_bw": grf[5],
           "pelvis_height_m": q["pelvis_ty"]}
    ev = model.evaluate(r.x, np.zeros(model.nx), r.u, r.p)
    out["com_height_m"] = float(ev["com"][1])
    for side in ("r", "l"):
        for name in ANGLES:
            out[f"{name}_{side}_deg"] = deg[f"{name}_{side}"]
    for name in ("pelvis_tilt", "pelvis_list", "lumbar_extension", "lumbar_bending"):
        out[f"{name}_deg"] = deg[name]
    out["trunk_lean_sagittal_deg"] = deg["pelvis_tilt"] + deg["lumbar_extension"]
    out["trunk_lean_frontal_deg"] = deg["pelvis_list"] + deg["lumbar_bending"]
    out["sum_activation_squared"] = float(np.sum(r.x[model.A] ** 2))
    residual = model.residual(r.x, np.zeros(model.nx), r.u, r.p)
    out["residual_max"] = float(np.max(np.abs(residual)))
    out["equilibrium_residual_max_bw"] = float(np.max(np.abs(residual[model.nq:2 * model.nq]))
                                               / model.body_weight(r.p))
    return {k: float(v) for k, v in out.items()}


def _writer(model, r, opts: Standing3DOptions):
    mu, lam = _scales(model, r.p)
    header = {"task": "standing3d", "prosthesis_side": model.prosthesis_side, "success": bool(r.success),
              "status": r.status, "mass_kg": opts.subject.mass_kg, "bmi_kg_per_m2": opts.subject.bmi_kg_per_m2,
              "mass_scale": mu, "length_scale": lam,
              "alignment": opts.model.alignment.model_dump() if model.prosthesis_side else None,
              "coordinates": list(model.coordinates), "state_names": list(model.state_names),
              "control_names": list(model.control_names), "parameter_names": model.param_layout.names()}

    def save(path) -> Path:
        return write_npz(path, json.dumps(header), x=np.asarray(r.x), u=np.asarray(r.u), p=np.asarray(r.p))
    return save
