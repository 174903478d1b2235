"""Make the bundled lab example (gaitstudy/data/lab_example/) and its study (studies/metabolic_models.yaml).

Everything in it is SYNTHETIC, made here from stated assumptions:
- Four virtual subjects (SUBJECTS: height, mass, a metabolic factor) walk level at three speeds
  (SPEEDS).  Each trial is a predictive simulation of the planar model scaled to the subject
  (100 points, trapezoid, tracking of Winter's data + effort of the activations), chained from the
  shipped reference gait through 1.3, 1.05 and 0.8 m/s, walked for 3 cycles on a split-belt
  treadmill by gaitstudy.lab.synthetic (markers on the model's points, 1 mm noise; one force plate
  per foot from the contact model, 2 N noise), written as C3D (markers 100 Hz, plates 500 Hz).
- Gas exchange (breath-by-breath CSV, a breath every 2.5-3.5 s): a 3-minute resting trial per subject
  and a 6-minute trial per walk.  Rest: 1.2 W/kg x the subject's factor (RER 0.82).  Walk: a net
  cost of transport C(v) = 2.0 + 2.0 (v - 1.3)^2 J/kg/m (the U shape of level walking with its
  minimum at 1.3 m/s; numbers chosen, not fitted to data) x the subject's factor, RER 0.85, reached
  with a first-order on-kinetics of time constant 30 s; VO2 from eq 5.11 inverted; 5 % noise on VO2
  and 0.02 on RER per breath.  So the measured costs are independent of the seven models.
About 10 minutes on two cores.  Run:  .venv/bin/python tools/lab_example/make_lab_example.py
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
from joblib import Parallel, delayed

from gaitstudy.lab.c3d import write_c3d
from gaitstudy.lab.calorimetry import metabolic_rate_w_per_kg
from gaitstudy.lab.synthetic import PLATE_OF_SIDE, CycleTrajectory, marker_names, synthesize_trial
from gaitstudy.model.gait2d import Gait2D
from gaitstudy.model.parameters import ModelParameters
from gaitstudy.model.scaling import scale_body
from gaitstudy.ocp.problem import GaitProblem
from gaitstudy.ocp.solve import solve_gait

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "gaitstudy" / "data" / "lab_example"
STUDY = ROOT / "studies" / "metabolic_models.yaml"
#: name: (height m, mass kg, metabolic factor)
SUBJECTS = {"S01": (1.65, 60.0, 0.95), "S02": (1.72, 68.0, 1.08), "S03": (1.80, 75.0, 1.00),
            "S04": (1.88, 85.0, 0.90)}
SPEEDS = {"slow": 0.8, "medium": 1.05, "normal": 1.3}  # m/s, solved in reverse order (chain)
REST_W_PER_KG, RER_REST, RER_WALK, ON_KINETICS_S = 1.2, 0.82, 0.85, 30.0
REST_S, WALK_S = 180.0, 360.0


def net_cost(speed: float) -> float:
    """Assumed net cost of transport of level walking (J/kg/m) before the subject's factor."""
    return 2.0 + 2.0 * (speed - 1.3) ** 2


def vo2_of(rate_w_per_kg: float, rer: float) -> float:
    """Eq 5.11 inverted: VO2 (mL/min/kg) of a metabolic rate (W/kg) at a respiratory ratio."""
    return rate_w_per_kg / float(metabolic_rate_w_per_kg(1.0, rer))


def write_gas(path: Path, duration_s: float, start_vo2: float, steady_vo2: float, rer: float,
              rng: np.random.Generator) -> None:
    """Breath-by-breath CSV: time_s, vo2_ml_per_min_per_kg, rer (module docstring)."""
    times = np.cumsum(rng.uniform(2.5, 3.5, int(duration_s / 2.5) + 2))
    times = times[times <= duration_s]
    vo2 = steady_vo2 + (start_vo2 - steady_vo2) * np.exp(-times / ON_KINETICS_S)
    vo2 *= 1.0 + rng.normal(0.0, 0.05, times.size)
    rers = rer + rng.normal(0.0, 0.02, times.size)
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["time_s", "vo2_ml_per_min_per_kg", "rer"])
        writer.writerows(zip(np.round(times, 2), np.round(vo2, 3), np.round(rers, 3)))


def simulate_subject(name: str) -> list[tuple[str, str, float]]:
    """Solve, synthesise and write the three trials of one subject; returns (trial, status, objective)."""
    height, mass, factor = SUBJECTS[name]
    model = Gait2D(ModelParameters(body=scale_body(height, mass)))
    folder = DATA / name
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(sorted(SUBJECTS).index(name))
    rest_vo2 = vo2_of(REST_W_PER_KG * factor, RER_REST)
    write_gas(folder / "rest_gas.csv", REST_S, rest_vo2, rest_vo2, RER_REST, rng)
    guess, report = "reference", []
    for trial, speed in sorted(SPEEDS.items(), key=lambda item: -item[1]):
        problem = GaitProblem(nodes=100, scheme="trapezoid", speed_m_per_s=speed,
                              weights={"tracking": 1.0, "effort": 10.0}, effort_of="activations")
        sol = solve_gait(model, problem, guess)
        report.append((f"{name} {trial}", sol.status, sol.objective))
        if not sol.success:
            raise SystemExit(f"{name} {trial}: {sol.status}")
        guess = sol
        markers, plates = synthesize_trial(model, CycleTrajectory(sol.X, sol.T, speed), cycles=3,
                                           marker_rate_hz=100.0, analog_rate_hz=500.0, marker_noise_m=0.001,
                                           force_noise_n=2.0, seed=int(rng.integers(1 << 30)))
        write_c3d(folder / f"{trial}.c3d", markers, plates)
        walk_vo2 = vo2_of((REST_W_PER_KG + net_cost(speed) * speed) * factor, RER_WALK)
        write_gas(folder / f"{trial}_gas.csv", WALK_S, rest_vo2, walk_vo2, RER_WALK, rng)
    return report


def study_text() -> str:
    """studies/metabolic_models.yaml: one level of the trial factor per subject and speed."""
    names = marker_names()
    lines = [
        "# Chapter V's comparison of seven metabolic models with measured energy expenditure (section 5.2)",
        "# on the bundled SYNTHETIC example (gaitstudy/data/lab_example/README.md): 4 subjects x 3 speeds.",
        "# Made by tools/lab_example/make_lab_example.py; `gaitstudy report` writes Table V and figures 29-31.",
        "name: metabolic_models",
        "description: Seven metabolic models against measured cost (section 5.2), bundled synthetic example",
        "task: lab_trial",
        "options:",
        "  data_folder: ../gaitstudy/data/lab_example",
        "  trial:",
        f"    plates: {{r: {PLATE_OF_SIDE['r']}, l: {PLATE_OF_SIDE['l']}}}",
        "    axes: {forward: +X, up: +Z}",
        "    marker_names:",
        *[f"      {k}: {v}" for k, v in names.items()],
        "  processing: {cutoff_hz: 6, segments: winter, points: 100}",
        "factors:",
        "  - name: trial",
        "    levels:",
    ]
    for subject, (height, mass, _) in SUBJECTS.items():
        for trial, speed in SPEEDS.items():
            lines += [
                f"      - name: {subject}_{trial}",
                "        options:",
                "          trial:",
                f"            subject: {subject}",
                f"            type: {speed:g} m/s level",
                f"            height_m: {height:g}",
                f"            mass_kg: {mass:g}",
                f"            speed_m_per_s: {speed:g}",
                f"            markers: {subject}/{trial}.c3d",
                f"            gas: {subject}/{trial}_gas.csv",
                f"            rest_gas: {subject}/rest_gas.csv",
            ]
    return "\n".join(lines) + "\n"


def main() -> None:
    reports = Parallel(n_jobs=2)(delayed(simulate_subject)(name) for name in SUBJECTS)
    for report in reports:
        for trial, status, objective in report:
            print(f"{trial}: {status}, objective {objective:.5f}")
    STUDY.write_text(study_text())
    print(f"wrote {DATA} and {STUDY}")


if __name__ == "__main__":
    main()
