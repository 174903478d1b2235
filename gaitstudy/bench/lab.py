"""``gaitstudy bench lab``: one trial of the bundled lab example (gaitstudy/data/lab_example, subject
S03 at 1.3 m/s, the options of studies/metabolic_models.yaml) through section 5.2.1 on one core:
reading and Winter's method (process s), then the muscle-state problem of eqs 5.7-5.10 at 100 points
(goal: solve ≤ 5 s), then the seven metabolic models.  Columns: step, seconds, IPOPT iterations, ms
per iteration, the muscle-state objective."""

from __future__ import annotations

import time
from importlib import resources

from ..lab.synthetic import PLATE_OF_SIDE, marker_names
from ..lab.trial import average_cycle, trial_dynamics
from ..ocp.muscle_states import solve_muscle_states
from ..outcomes import cycle_metabolic_summaries
from ..tasks.lab_trial import _model, _settings, _source
from ..tasks.options import parse
from ..tasks.options.lab_trial import LabTrialOptions

TRIAL = {"subject": "S03", "height_m": 1.80, "mass_kg": 75.0, "speed_m_per_s": 1.3,
         "markers": "S03/normal.c3d", "plates": PLATE_OF_SIDE, "marker_names": marker_names(),
         "axes": {"forward": "+X", "up": "+Z"}}


def run() -> list[dict]:
    opts = parse(LabTrialOptions, {"data_folder": str(resources.files("gaitstudy") / "data" / "lab_example"),
                                   "trial": TRIAL})
    t = opts.trial
    source = _source(opts)
    start = time.perf_counter()
    cycle = average_cycle(source, trial_dynamics(source), t.speed_m_per_s, n_points=opts.processing.points)
    process = time.perf_counter() - start
    model = _model(t.height_m, t.mass_kg)
    states = solve_muscle_states(model, cycle.measured, _settings(opts),
                                 passive_moments=opts.muscle_states.passive_moments)
    start = time.perf_counter()
    signals = {**states.signals, "joint_velocities": cycle.measured.velocities_rad_per_s}
    cycle_metabolic_summaries(signals, model.p0, t.mass_kg, states.step_s, t.speed_m_per_s)
    metabolic = time.perf_counter() - start
    return [{"step": "read + Winter's method + cycles", "s": process},
            {"step": "muscle states: build NLP", "s": states.build_time_s},
            {"step": "muscle states: IPOPT (goal <= 5 s)", "s": states.wall_time_s, "status": states.status,
             "iterations": states.iterations, "ms per iteration": 1e3 * states.wall_time_s / max(states.iterations, 1),
             "objective": states.objective},
            {"step": "seven metabolic models", "s": metabolic}]
