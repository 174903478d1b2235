"""The lab_trial task: one lab trial through section 5.2.1 and the seven metabolic models.

1. Joint angles and Winter's moments of the trial, its average cycle (gaitstudy.lab.trial).
2. Muscle states of the planar model scaled to the subject (height, mass) from the cycle's angles
   and moments (eqs 5.7-5.10, gaitstudy.ocp.muscle_states; backward Euler, ``processing.points``).
3. The metabolic cost of the six muscle models from those states and of Kim & Roberts from the
   measured angular velocities and moments (outcomes.cycle_metabolic_summaries, eq 5.1), in total
   and per joint (figure 29); the measured cost from the gas exchange (eqs 5.11-5.12).

Options: :class:`gaitstudy.tasks.options.lab_trial.LabTrialOptions`.  Bad data found while
processing (a NaN-filled marker, no complete cycle, ...) is a failed job whose status names file,
trial and field; a failed muscle-state solve is a failed job with IPOPT's status.

Outcomes (units in the names):
  cost_of_transport_<model>_j_per_kg_m               eq 5.1 for each of metabolics.MODELS
  cost_of_transport_<model>_<hip|knee|ankle>_j_per_kg_m   its joint shares (they add up to the total)
  metabolic_rate_<model>_w_per_kg                     the mean rate (without basal rate)
  measured_cost_j_per_kg_m                            eq 5.12 (NaN without gas files)
  measured_rate_walk_w_per_kg, measured_rate_rest_w_per_kg   eq 5.11 of the walk and the rest
  vo2_walk_ml_per_min_per_kg, rer_walk                the walk's steady-state means
  speed_m_per_s, incline_pct, cycle_duration_s, cycles_right, cycles_left, cycles_refused
  peak_moment_<hip|knee|ankle>_extensor_n_m_per_kg    largest moment against flexion (hip: −M,
                                                      knee: +M, ankle plantarflexion: −M), per kg
  sum_activation_squared                              the muscle-state objective (mean over points)
  moment_error_nm                                     largest |model moment − Winter's| at the points
The trajectory file (npz) holds the average cycle (mean and SD of every signal), the muscle states
and the model vector, with a JSON header naming the trial.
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
from .options.lab_trial import LabTrialOptions

JOINT_GROUPS = ("hip", "knee", "ankle")


@lru_cache(maxsize=8)
def _model(height_m: float, mass_kg: float):
    """The muscle-driven planar model scaled to a subject (its Functions are reused per process)."""
    from ..model.gait2d import Gait2D
    from ..model.parameters import ModelParameters
    from ..model.scaling import scale_body
    return Gait2D(ModelParameters(body=scale_body(height_m, mass_kg)))


def _source(opts: LabTrialOptions):
    from ..lab.trial import TrialSource
    t, p = opts.trial, opts.processing
    return TrialSource(
        name=f"{t.subject} {t.label}", mass_kg=t.mass_kg, height_m=t.height_m, plates=dict(t.plates),
        markers=opts.path(t.markers), forces=opts.path(t.forces), kinematics=opts.path(t.kinematics),
        model=opts.path(t.model), marker_names=dict(t.marker_names), forward=t.axes.forward, up=t.axes.up,
        cutoff_hz=p.cutoff_hz, max_gap_s=p.max_gap_s, filter_forces=p.filter_forces,
        contact_threshold_n=p.contact_threshold_n, segments=p.segments)


def _settings(opts: LabTrialOptions):
    """IPOPT settings of the muscle-state problem."""
    from ..ocp.problem import SolverSettings
    ms = opts.muscle_states
    return SolverSettings(max_iter=ms.max_iter, tol=ms.tol, mu_init=ms.mu_init, print_level=0)


def _measured(opts: LabTrialOptions, name: str) -> dict:
    """Measured cost outcomes (NaN without gas files)."""
    from ..lab.calorimetry import measured_cost
    from ..lab.gas import read_gas_exchange
    keys = ("measured_cost_j_per_kg_m", "measured_rate_walk_w_per_kg", "measured_rate_rest_w_per_kg",
            "vo2_walk_ml_per_min_per_kg", "rer_walk")
    t = opts.trial
    if t.gas is None:
        return dict.fromkeys(keys, math.nan)
    walk = read_gas_exchange(opts.path(t.gas), mass_kg=t.mass_kg)
    rest = read_gas_exchange(opts.path(t.rest_gas), mass_kg=t.mass_kg)
    m = measured_cost(walk, rest, t.speed_m_per_s, trial=name, walk_discard_s=opts.gas.walk_discard_s,
                      rest_discard_s=opts.gas.rest_discard_s, min_window_s=opts.gas.min_window_s)
    return dict(zip(keys, (m.cost_j_per_kg_m, m.w_walk, m.w_rest, m.vo2_walk, m.rer_walk)))


def solve(options: dict, seed: int, guess: Optional[Path], subject: Optional[dict] = None,
          random_start: bool = False) -> JobResult:
    """Process one lab trial (module docstring); ``seed``, ``guess`` and ``random_start`` are unused
    (the muscle-state problem has one deterministic start)."""
    from ..lab.errors import LabDataError
    from ..lab.trial import average_cycle, trial_dynamics
    from ..ocp.muscle_states import solve_muscle_states
    from ..outcomes import cycle_metabolic_summaries

    opts = parse(LabTrialOptions, options)
    if subject is not None:
        raise TaskError("subject: the lab_trial task takes no virtual subject (set options.trial)")
    started = time.perf_counter()
    t = opts.trial
    source = _source(opts)
    try:
        measured = _measured(opts, source.name)
        dynamics = trial_dynamics(source)
        cycle = average_cycle(source, dynamics, t.speed_m_per_s, n_points=opts.processing.points)
    except LabDataError as exc:
        return JobResult(status=f"lab data: {exc}", success=False, iterations=0,
                         wall_time_s=time.perf_counter() - started, objective=math.nan)
    model = _model(t.height_m, t.mass_kg)
    ms = opts.muscle_states
    states = solve_muscle_states(model, cycle.measured, _settings(opts), passive_moments=ms.passive_moments)
    signals = {**states.signals, "joint_velocities": cycle.measured.velocities_rad_per_s}
    summaries = cycle_metabolic_summaries(signals, model.p0, t.mass_kg, states.step_s, t.speed_m_per_s)
    outcomes = {}
    for name, summary in summaries.items():
        outcomes[f"cost_of_transport_{name}_j_per_kg_m"] = summary.cost_of_transport
        for group, value in summary.groups_cost_of_transport.items():
            outcomes[f"cost_of_transport_{name}_{group}_j_per_kg_m"] = value
        outcomes[f"metabolic_rate_{name}_w_per_kg"] = summary.total
    outcomes.update(measured)
    mean = cycle.average.mean
    outcomes.update(
        speed_m_per_s=t.speed_m_per_s, incline_pct=t.incline_pct, cycle_duration_s=cycle.average.duration_s,
        cycles_right=cycle.used["r"], cycles_left=cycle.used["l"], cycles_refused=len(cycle.skipped),
        peak_moment_hip_extensor_n_m_per_kg=float(np.max(-mean["moment_hip"])) / t.mass_kg,
        peak_moment_knee_extensor_n_m_per_kg=float(np.max(mean["moment_knee"])) / t.mass_kg,
        peak_moment_ankle_extensor_n_m_per_kg=float(np.max(-mean["moment_ankle"])) / t.mass_kg,
        sum_activation_squared=states.objective, moment_error_nm=states.moment_error_nm)
    header = {"trial": source.name, "subject": t.subject, "type": t.label, "speed_m_per_s": t.speed_m_per_s,
              "incline_pct": t.incline_pct, "height_m": t.height_m, "mass_kg": t.mass_kg,
              "duration_s": cycle.average.duration_s, "skipped_cycles": cycle.skipped,
              "muscles": list(model.control_names), "status": states.status}

    def save(path: Path):
        arrays = {f"mean_{k}": v for k, v in mean.items()}
        arrays.update({f"sd_{k}": v for k, v in cycle.average.sd.items()})
        arrays.update(U=states.U, A=states.A, LCE=states.LCE, model_p=np.asarray(model.p0),
                      moments_nm=cycle.measured.moments_nm, angles_rad=cycle.measured.angles_rad)
        arrays.update({f"signal_{k}": v for k, v in states.signals.items()})
        return write_npz(path, json.dumps(header), **arrays)

    return JobResult(
        status=states.status, success=states.success, iterations=states.iterations,
        wall_time_s=time.perf_counter() - started, objective=states.objective,
        terms={"sum_activation_squared": states.objective}, outcomes=outcomes,
        attempts=[{"start": "slack tendons", "status": states.status, "success": states.success,
                   "iterations": states.iterations, "objective": states.objective,
                   "wall_time_s": states.wall_time_s}],
        solver={"ipopt_options": {"tol": ms.tol, "max_iter": ms.max_iter, "mu_init": ms.mu_init},
                "model": "gait2d", "problem": "muscle_states", "nodes": opts.processing.points},
        save=save)
