"""Synthetic but format-true study folders (docs/results-format.md) for the report tests.

``make_study(root, ...)`` writes study.json, summary.csv and jobs/<id>/{spec,summary}.json and
trajectory.npz (60 points, 50 states, 16 controls, every signal the format lists) for subjects x
conditions, with chosen jobs failed (summary with success false) or missing (no job folder), and
returns the ground truth the files were written from.  Outcomes follow known formulas so that tests
can check the report's numbers against independent pandas computations.
"""

from __future__ import annotations

import csv
import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

WINTER = pd.read_csv(Path(__file__).parents[2] / "gaitstudy" / "data" / "winter_normal_walking.csv")
N_NODES = 60
G = 9.81


def canonical_id(spec: dict) -> str:
    text = json.dumps(spec, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def periodic(values: np.ndarray, phases: np.ndarray) -> np.ndarray:
    """Winter's 50-sample cycle (0..98 %) at phases (fractions), periodic linear interpolation."""
    grid = WINTER["pct_gait_cycle"].to_numpy() / 100.0
    return np.interp(np.mod(phases, 1.0), grid, values, period=1.0)


def kinematics(q: np.ndarray) -> np.ndarray:
    """(20, N) stick points [x, y] in STICK_POINTS order for q (9, N), segment angle = parent + joint."""
    def rot(phi, x, y):
        return np.array([np.cos(phi) * x - np.sin(phi) * y, np.sin(phi) * x + np.cos(phi) * y])

    hip = q[:2]
    trunk = q[2]
    points = [hip + rot(trunk, 0.0, 0.55), hip]
    for first in (3, 6):
        thigh = trunk + q[first]
        knee = hip + rot(thigh, 0.0, -0.45)
        shank = thigh + q[first + 1]
        ankle = knee + rot(shank, 0.0, -0.44)
        foot = shank + q[first + 2]
        points += [knee, ankle, ankle + rot(foot, -0.06, -0.07), ankle + rot(foot, 0.16, -0.07)]
    return np.vstack(points)


def trajectory_arrays(subject: int, level: int, nodes: int = N_NODES, cycle: str = "full",
                      scheme: str = "backward_euler", mass: float = 70.0) -> dict:
    """X, U and signals of a plausible gait: Winter's angles and GRFs plus subject/condition offsets."""
    f = 1.0 if cycle == "full" else 0.5
    offset = -0.5 if scheme == "midpoint" else 0.0
    T, speed = 1.12 + 0.01 * level + 0.001 * ((7 * subject + 3 * level) % 5), 1.325
    state_phase = np.arange(nodes) * f / nodes
    signal_phase = (np.arange(nodes) + offset) * f / nodes

    def angles(phase):
        out = []
        for shift in (0.0, 0.5):
            for name in ("hip_flexion", "knee_angle", "ankle_angle"):
                base = periodic(WINTER[f"{name}_r_mean_rad"].to_numpy(), phase + shift)
                out.append(base + 0.02 * level + 0.01 * subject)
        return np.vstack(out)

    X = np.zeros((50, nodes))
    X[0] = speed * T * state_phase
    X[1] = 0.93 + 0.02 * np.cos(4 * np.pi * state_phase)
    X[2] = 0.05 + 0.01 * level
    X[3:9] = angles(state_phase)
    X[9:18] = np.gradient(X[0:9], T * f / nodes, axis=1)
    X[18:34] = 1.0
    X[34:50] = 0.1 + 0.05 * np.sin(2 * np.pi * state_phase)
    U = X[34:50] + 0.01
    q_sig = np.zeros((9, nodes))
    q_sig[0] = speed * T * signal_phase
    q_sig[1] = 0.93 + 0.02 * np.cos(4 * np.pi * signal_phase)
    q_sig[2] = 0.05 + 0.01 * level
    q_sig[3:9] = angles(signal_phase)
    grf_bw = np.vstack([periodic(WINTER[f"GRF_{c}_r_mean_BW"].to_numpy(), signal_phase + shift)
                        for shift in (0.0, 0.5) for c in ("x", "y")])
    cyc = 2 * np.pi * signal_phase
    moments = np.vstack([(40 + 5 * level) * np.sin(cyc + j) for j in range(6)])
    muscle = np.vstack([300 + 200 * np.sin(cyc + 0.4 * j) + 50 * level for j in range(16)]).clip(0)
    jcf = np.vstack([3.5 * grf_bw[1] + 0.2 * level, 2.8 * grf_bw[1], 3.5 * grf_bw[3], 2.8 * grf_bw[3]])
    signals = {
        "joint_angles": q_sig[3:9], "joint_velocities": np.gradient(q_sig[3:9], T * f / nodes, axis=1),
        "joint_moments": moments, "grf": grf_bw * mass * G, "grf_bw": grf_bw, "muscle_forces": muscle,
        "joint_contact_forces_bw": jcf, "joint_contact_forces": jcf * mass * G,
        "points": kinematics(q_sig), "controls": U.copy(), "activations": X[34:50].copy(),
    }
    return {"X": X, "U": U, "T": T, "speed": speed, "signals": signals}


def write_trajectory(path: Path, arrays: dict, *, cycle: str, scheme: str, prosthesis_side, mass: float,
                     status: str, success: bool) -> None:
    header = {"T": arrays["T"], "status": status, "success": success, "iterations": 400,
              "wall_time_s": 12.5, "objective": 1.0, "terms": {"tracking": 0.5, "effort": 0.05},
              "weights": {"tracking": 1.0, "effort": 10.0},
              "problem": {"nodes": arrays["X"].shape[1], "scheme": scheme, "cycle": cycle,
                          "speed_m_per_s": arrays["speed"]},
              "model": {"actuation": "muscles", "prosthesis_side": prosthesis_side, "height_m": 1.75,
                        "mass_kg": mass, "parameter_names": ["mass_kg", "height_m"]},
              "speed_m_per_s": arrays["speed"]}
    with open(path, "wb") as fh:
        np.savez(fh, header=np.array(json.dumps(header)), X=arrays["X"], U=arrays["U"],
                 model_p=np.array([mass, 1.75]),
                 **{f"signal_{k}": v for k, v in arrays["signals"].items()})


@dataclass
class Study:
    """A written study folder and the truth behind it."""

    path: Path
    truth: pd.DataFrame                       # one row per job: job_id, subject, condition, state, outcomes
    ids: dict = field(default_factory=dict)   # (subject, condition) -> job id
    factors: list = field(default_factory=list)


OUTCOMES = ("peak_jcf_hip_l_bw", "metabolic_rate_umberger_w_per_kg", "cost_of_transport_umberger_j_per_kg_m",
            "asymmetry_n2m2s", "within_sd_hip_flexion_r", "duration_s", "speed_m_per_s", "mass_kg", "height_m")


def make_study(root: Path, *, name: str = "alignment", subjects=(0, 1, 2, 3, 4),
               levels=("REF", "FLE1", "EXT1"), failed=((3, "FLE1"),), missing=((4, "EXT1"),),
               cycle: str = "full", scheme: str = "backward_euler", prosthesis_side="right",
               csv_rows_for_missing: bool = True, seed: int = 1) -> Study:
    """Write a study with factors model (TTA) x alignment (``levels``); reference TTA/REF."""
    rng = np.random.default_rng(seed)
    path = root / name
    (path / "jobs").mkdir(parents=True)
    factors = ["model", "alignment"] if levels else []
    jobs, rows, truth = [], [], []
    ids = {}
    for s in subjects:
        mass, height = 60.0 + 5 * s, 1.65 + 0.03 * s
        for k, level in enumerate(levels or ("default",)):
            condition = f"TTA/{level}" if levels else "default"
            spec = {"task": "gait",
                    "subject": {"index": s, "mass_kg": mass, "height_m": height, "muscle_factors": {}},
                    "condition": condition,
                    "factors": {"model": "TTA", "alignment": level} if levels else {},
                    "options": {"nodes": N_NODES}, "seed": 1000 + s, "guess": None}
            job_id = canonical_id(spec)
            jobs.append(job_id)
            ids[(s, condition)] = job_id
            state = "failed" if (s, level) in failed else "missing" if (s, level) in missing else "ok"
            arrays = trajectory_arrays(s, k, cycle=cycle, scheme=scheme, mass=mass)
            rate = 3.0 + 0.05 * rng.standard_normal() + 0.02 * s
            outcomes = {
                "peak_jcf_hip_l_bw": 4.0 + 0.3 * k + 0.1 * s + 0.01 * rng.standard_normal(),
                "metabolic_rate_umberger_w_per_kg": rate,
                "cost_of_transport_umberger_j_per_kg_m": rate / arrays["speed"],
                "asymmetry_n2m2s": 100.0 + 20.0 * k + 5.0 * rng.standard_normal(),
                "within_sd_hip_flexion_r": (40 + k + s + int(rng.integers(0, 3))) / 60,
                "duration_s": arrays["T"], "speed_m_per_s": arrays["speed"], "mass_kg": mass, "height_m": height,
            }
            terms = {"tracking": 0.5 + 0.1 * k, "effort": 0.05 + 0.001 * s}
            weights = {"tracking": 1.0, "effort": 10.0}
            success = state == "ok"
            summary = {"id": job_id, "status": "Solve_Succeeded" if success else "Maximum_Iterations_Exceeded",
                       "success": success, "iterations": 300 + 10 * s + k if success else 3000,
                       "wall_time_s": 10.0 + s + 0.5 * k, "objective": sum(weights[t] * terms[t] for t in terms),
                       "terms": terms if success else {}, "weights": weights,
                       "outcomes": outcomes if success else {}, "attempts": [{"guess": None}],
                       "solver": {"name": "ipopt", "hessian": "exact"},
                       "versions": {"gaitstudy": "0.1.0", "casadi": "3.8.2"}}
            row = {"job_id": job_id, "task": "gait", "subject": s, "condition": condition,
                   **({"model": "TTA", "alignment": level} if levels else {})}
            if state != "missing":
                job = path / "jobs" / job_id
                job.mkdir()
                (job / "spec.json").write_text(json.dumps(spec))
                (job / "summary.json").write_text(json.dumps(summary))
                write_trajectory(job / "trajectory.npz", arrays, cycle=cycle, scheme=scheme,
                                 prosthesis_side=prosthesis_side, mass=mass, status=summary["status"],
                                 success=success)
                row.update({k2: summary[k2] for k2 in ("status", "success", "iterations", "wall_time_s",
                                                       "objective")})
                row.update({f"term_{t}": v for t, v in summary["terms"].items()})
                row.update({f"weight_{t}": v for t, v in weights.items()})
                row.update(summary["outcomes"])
                rows.append(row)
            elif csv_rows_for_missing:
                rows.append(row)
            truth.append({"job_id": job_id, "subject": s, "condition": condition, "state": state,
                          **{o: (outcomes[o] if success else np.nan) for o in OUTCOMES},
                          **{f"term_{t}": terms[t] for t in terms}})
    write_json(path / "study.json", {"name": name, "gaitstudy_version": "0.1.0",
                                     "created_utc": "2025-01-01T00:00:00Z",
                                     "reference_condition": "TTA/REF" if levels else None,
                                     "factors": factors, "jobs": jobs})
    columns = ["job_id", "task", "subject", "condition", *factors, "status", "success", "iterations",
               "wall_time_s", "objective", "term_tracking", "term_effort", "weight_tracking", "weight_effort",
               *OUTCOMES]
    write_csv(path / "summary.csv", columns, rows)
    return Study(path=path, truth=pd.DataFrame(truth), ids=ids, factors=factors)


def write_json(path: Path, data) -> None:
    path.write_text(json.dumps(data, indent=1))


def write_csv(path: Path, columns: list[str], rows: list[dict], keys: list[str] | None = None) -> None:
    """Rows as CSV; ``keys`` (default ``columns``) names the dict key behind each column."""
    keys = keys or columns
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        for row in rows:
            w.writerow(["" if row.get(k) is None else row.get(k) for k in keys])


def make_pareto_study(root: Path, able: bool = False) -> Study:
    """Two subjects (int subject in spec) x weight_effort levels; the factor column and the weight
    column share the name weight_effort in summary.csv, as the format implies.  Points per subject
    (tracking, effort): w=0.1 (1, 5), 1 (1.5, 3), 10 (2.5, 2), 30 (3, 2.2) dominated by w=10, 100 (4, 1.5).
    ``able``: one more job per subject outside the sweep (condition ABLE, no weight_effort level, as a
    ``within`` factor leaves it) that solved with effort weight 0 and terms (0.5, 0.5), dominating all."""
    path = root / "pareto"
    (path / "jobs").mkdir(parents=True)
    points = {"0.1": (1.0, 5.0), "1": (1.5, 3.0), "10": (2.5, 2.0), "30": (3.0, 2.2), "100": (4.0, 1.5)}
    if able:
        points = {"ABLE": (0.5, 0.5), **points}
    jobs, rows, truth, ids = [], [], [], {}
    for s in (0, 1):
        for level, (tracking, effort) in points.items():
            swept = level != "ABLE"
            spec = {"task": "gait", "subject": s, "condition": level,
                    "factors": {"weight_effort": level} if swept else {},
                    "options": {"weights": {"effort": float(level) if swept else 0.0}}, "seed": 7, "guess": None}
            job_id = canonical_id(spec)
            jobs.append(job_id)
            ids[(s, level)] = job_id
            terms = {"tracking": tracking * (1 + 0.1 * s), "effort": effort * (1 + 0.1 * s)}
            weights = {"tracking": 1.0, "effort": float(level) if swept else 0.0}
            summary = {"id": job_id, "status": "Solve_Succeeded", "success": True, "iterations": 200,
                       "wall_time_s": 5.0, "objective": terms["tracking"] + weights["effort"] * terms["effort"],
                       "terms": terms, "weights": weights, "outcomes": {"duration_s": 1.1 + 0.01 * tracking},
                       "attempts": [], "solver": {"name": "ipopt"}, "versions": {"casadi": "3.8.2"}}
            job = path / "jobs" / job_id
            job.mkdir()
            (job / "spec.json").write_text(json.dumps(spec))
            (job / "summary.json").write_text(json.dumps(summary))
            arrays = trajectory_arrays(s, 0)
            write_trajectory(job / "trajectory.npz", arrays, cycle="full", scheme="backward_euler",
                             prosthesis_side=None, mass=70.0, status="Solve_Succeeded", success=True)
            rows.append({"job_id": job_id, "task": "gait", "subject": s, "condition": level,
                         "factor": level if swept else None,
                         "status": "Solve_Succeeded", "success": True, "iterations": 200, "wall_time_s": 5.0,
                         "objective": summary["objective"], "term_tracking": terms["tracking"],
                         "term_effort": terms["effort"], "weight_tracking": 1.0, "weight_effort": weights["effort"],
                         "duration_s": summary["outcomes"]["duration_s"]})
            truth.append({"job_id": job_id, "subject": s, "weight": weights["effort"], **{f"term_{k}": v
                                                                                   for k, v in terms.items()}})
    write_json(path / "study.json", {"name": "pareto", "gaitstudy_version": "0.1.0",
                                     "created_utc": "2025-01-01T00:00:00Z", "reference_condition": None,
                                     "factors": ["weight_effort"], "jobs": jobs})
    columns = ["job_id", "task", "subject", "condition", "weight_effort", "status", "success", "iterations",
               "wall_time_s", "objective", "term_tracking", "term_effort", "weight_tracking", "weight_effort",
               "duration_s"]
    keys = columns[:4] + ["factor"] + columns[5:]
    write_csv(path / "summary.csv", columns, rows, keys)
    return Study(path=path, truth=pd.DataFrame(truth), ids=ids, factors=["weight_effort"])


def make_replicated_study(root: Path, results: dict, *, name: str = "random_starts", guesses: dict | None = None,
                          extra_outcomes=None, controls=None, cycle: str = "full",
                          retried: dict | None = None) -> Study:
    """A study with factor ``cost`` and replicates: ``results`` maps (subject, cost level,
    replicate 1..K) to (status, objective); 'Solve_Succeeded' and 'Solved_To_Acceptable_Level' succeed,
    None as status is a missing job.  Outcomes depend on subject, level and replicate; no reference.

    Optional: ``guesses`` maps a level to the level it warm-starts from (spec ``guess``: the job of the
    same subject and replicate, which must come earlier in ``results``); ``extra_outcomes(s, level, r)``
    returns more outcomes of a successful job (also columns of summary.csv); ``controls(s, level, r)``
    returns the (16, N) excitations written as U and signal_controls; ``cycle`` of the trajectories;
    ``retried`` maps a job's key to the status of a first attempt that failed, so the job's status is
    that of its attempt 'retry 1' (summary.json 'attempts', 'chosen_attempt')."""
    path = root / name
    (path / "jobs").mkdir(parents=True)
    levels = list(dict.fromkeys(level for _, level, _ in results))
    jobs, rows, truth, ids = [], [], [], {}
    for (s, level, r), (status, objective) in results.items():
        k = levels.index(level)
        mass, height = 60.0 + 5 * s, 1.65 + 0.03 * s
        spec = {"task": "gait", "subject": {"index": s, "mass_kg": mass, "height_m": height, "muscle_factors": {}},
                "condition": level, "factors": {"cost": level}, "options": {"nodes": N_NODES},
                "replicate": r, "seed": 100 * s + r,
                "guess": ids[(s, guesses[level], r)] if guesses and level in guesses else None}
        job_id = canonical_id(spec)
        jobs.append(job_id)
        ids[(s, level, r)] = job_id
        row = {"job_id": job_id, "task": "gait", "subject": s, "condition": level, "replicate": r, "objective": None}
        success = status in ("Solve_Succeeded", "Solved_To_Acceptable_Level")
        outcomes = {"peak_jcf_hip_l_bw": 4.0 + 0.3 * k + 0.1 * s + 0.01 * r, "duration_s": 1.1 + 0.01 * k}
        if extra_outcomes is not None:
            outcomes.update(extra_outcomes(s, level, r))
        if status is not None:
            summary = {"id": job_id, "status": status, "success": success, "iterations": 100 * r,
                       "wall_time_s": 1.0 * r, "objective": objective, "terms": {"effort": objective},
                       "weights": {"effort": 1.0}, "outcomes": outcomes if success else {},
                       "attempts": [], "solver": {"name": "ipopt"}, "versions": {"casadi": "3.8.2"}}
            if retried and (s, level, r) in retried:
                summary["attempts"] = [{"label": "start", "status": retried[(s, level, r)], "success": False},
                                       {"label": "retry 1", "status": status, "success": success}]
                summary["chosen_attempt"] = 1
            job = path / "jobs" / job_id
            job.mkdir()
            (job / "spec.json").write_text(json.dumps(spec))
            (job / "summary.json").write_text(json.dumps(summary))
            arrays = trajectory_arrays(s, k, cycle=cycle, mass=mass)
            if controls is not None:
                arrays["U"] = np.asarray(controls(s, level, r), float)
                arrays["signals"]["controls"] = arrays["U"].copy()
            write_trajectory(job / "trajectory.npz", arrays, cycle=cycle,
                             scheme="backward_euler", prosthesis_side=None, mass=mass, status=status,
                             success=success)
            row.update({key: summary[key] for key in ("status", "success", "iterations", "wall_time_s")},
                       objective=objective, term_effort=objective, weight_effort=1.0,
                       **(outcomes if success else {}))
        rows.append(row)
        truth.append({"job_id": job_id, "subject": s, "condition": level, "replicate": r, "status": status,
                      "success": success, "objective": objective, **outcomes})
    write_json(path / "study.json", {"name": name, "gaitstudy_version": "0.1.0",
                                     "created_utc": "2025-01-01T00:00:00Z", "reference_condition": None,
                                     "factors": ["cost"], "jobs": jobs})
    columns = ["job_id", "task", "subject", "condition", "replicate", "cost", "status", "success",
               "iterations", "wall_time_s", "objective", "term_effort", "weight_effort", "peak_jcf_hip_l_bw",
               "duration_s"]
    if extra_outcomes is not None:
        columns += [c for c in truth[0] if c not in columns]
    keys = columns[:5] + ["condition"] + columns[6:]
    write_csv(path / "summary.csv", columns, rows, keys)
    return Study(path=path, truth=pd.DataFrame(truth), ids=ids, factors=["cost"])
