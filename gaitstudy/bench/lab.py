"""``gaitstudy bench lab``: one trial of the bundled lab example (gaitstudy/data/lab_example, subject
S03 at 1.3 m/s) through section 5.2.1 on one core: reading and Winter's method (process s), then the
muscle-state problem of eqs 5.7-5.10 at 100 points (goal: solve ≤ 5 s), then the seven metabolic
models.  Columns: step, seconds, IPOPT iterations, ms per iteration, the muscle-state objective."""

from __future__ import annotations

import time
from importlib import resources
from pathlib import Path

from ..lab.synthetic import PLATE_OF_SIDE, marker_names
from ..lab.trial import TrialSource, average_cycle, trial_dynamics
from ..ocp.muscle_states import solve_muscle_states
from ..ocp.problem import SolverSettings
from ..outcomes import cycle_metabolic_summaries
from ..tasks.lab_trial import _model
from ..tasks.options.lab_trial import MuscleStateOptions

TRIAL = ("S03", "normal", 1.80, 75.0, 1.3)  # subject, trial, height m, mass kg, speed m/s


def run() -> list[dict]:
    subject, trial, height, mass, speed = TRIAL
    folder = Path(str(resources.files("gaitstudy") / "data" / "lab_example" / subject))
    source = TrialSource(name=f"{subject} {trial}", mass_kg=mass, height_m=height, plates=PLATE_OF_SIDE,
                         markers=folder / f"{trial}.c3d", marker_names=marker_names(), forward="+X", up="+Z")
    start = time.perf_counter()
    cycle = average_cycle(source, trial_dynamics(source), speed)
    process = time.perf_counter() - start
    model = _model(height, mass)
    defaults = MuscleStateOptions()
    settings = SolverSettings(max_iter=defaults.max_iter, tol=defaults.tol, mu_init=defaults.mu_init)
    states = solve_muscle_states(model, cycle.measured, settings, passive_moments=defaults.passive_moments)
    start = time.perf_counter()
    signals = {**states.signals, "joint_velocities": cycle.measured.velocities_rad_per_s}
    cycle_metabolic_summaries(signals, model.p0, mass, states.step_s, speed)
    metabolic = time.perf_counter() - start
    return [{"step": "read + Winter's method + cycles", "s": process},
            {"step": "muscle states: build NLP", "s": states.build_time_s},
            {"step": "muscle states: IPOPT (goal <= 5 s)", "s": states.wall_time_s, "status": states.status,
             "iterations": states.iterations, "ms per iteration": 1e3 * states.wall_time_s / max(states.iterations, 1),
             "objective": states.objective},
            {"step": "seven metabolic models", "s": metabolic}]
