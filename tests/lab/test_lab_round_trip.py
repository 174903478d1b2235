"""A lab trial synthesised from a predictive simulation comes back through the lab pipeline.

The simulation (tests/lab/fixtures/round_trip_gait.npz, made by tools/lab_example/
make_round_trip_fixture.py: 200 points, trapezoid, tracking + effort of the activations, 1.3 m/s,
1.80 m / 75 kg) is walked for three cycles on a split-belt treadmill (lab/synthetic.py), with 1 mm
marker noise and 2 N force noise, written as C3D and as TRC + GRF .mot, and processed as a lab
trial (6 Hz, Winter's method with the model's own segments).  Measured (seed 1):
  moments, RMS error / peak-to-peak range:  hip 4.2 %, knee 2.7 %, ankle 1.4 %
           (RMS error / RMS of the moment:   hip 21 %, knee 11 %, ankle 4.0 %; the error sits at heel
            strike and late swing, where the 6 Hz filter cannot follow the simulation)
  cost of transport from the muscle states (eqs 5.7-5.10, 100 points) against the simulation's own:
           umberger -0.3 %, bhargava -2.1 %, houdijk -2.8 %, lichtwark +1.8 %, minetti +4.1 %,
           margaria +3.5 %; kim (joint based, from the filtered velocities and moments) -7.6 %.
"""

from pathlib import Path

import numpy as np
import pytest

from gaitstudy.lab.c3d import write_c3d
from gaitstudy.lab.forceplates import plates_to_mot
from gaitstudy.lab.sto import write_sto
from gaitstudy.lab.synthetic import PLATE_OF_SIDE, CycleTrajectory, marker_names, synthesize_trial
from gaitstudy.lab.trc import write_trc
from gaitstudy.lab.trial import TrialSource, average_cycle, trial_dynamics
from gaitstudy.model.gait2d import Gait2D
from gaitstudy.model.parameters import ModelParameters
from gaitstudy.model.scaling import scale_body
from gaitstudy.ocp.muscle_states import solve_muscle_states
from gaitstudy.ocp.periodic_spline import periodic_cubic
from gaitstudy.outcomes import cycle_metabolic_summaries

FIXTURE = Path(__file__).parent / "fixtures" / "round_trip_gait.npz"
POINTS = 100


@pytest.fixture(scope="module")
def simulation():
    data = dict(np.load(FIXTURE))
    model = Gait2D(ModelParameters(body=scale_body(float(data["height_m"]), float(data["mass_kg"]))))
    n = data["X"].shape[1]
    outputs = model.outputs.map(n)(data["X"], data["V"], data["U"], np.tile(model.p0[:, None], n))
    signals = {name: np.asarray(v) for name, v in zip(model.output_names, outputs)}
    signals.update(controls=data["U"], joint_velocities=data["X"][12:18])
    return model, data, signals


@pytest.fixture(scope="module")
def trial(simulation, tmp_path_factory):
    model, data, _ = simulation
    markers, plates = synthesize_trial(
        model, CycleTrajectory(data["X"], float(data["duration_s"]), float(data["speed_m_per_s"])),
        cycles=3, marker_noise_m=0.001, force_noise_n=2.0, seed=1)
    folder = tmp_path_factory.mktemp("round_trip")
    write_c3d(folder / "walk.c3d", markers, plates)
    write_trc(folder / "walk.trc", markers)
    write_sto(folder / "walk_grf.mot", plates_to_mot(plates), in_degrees=False, name="walk_grf")
    common = dict(mass_kg=float(data["mass_kg"]), height_m=float(data["height_m"]),
                  plates={s: PLATE_OF_SIDE[s] for s in ("r", "l")}, marker_names=marker_names(),
                  forward="+X", up="+Z", segments="gait2d")
    c3d = TrialSource(name="walk_c3d", markers=folder / "walk.c3d", **common)
    trc = TrialSource(name="walk_trc", markers=folder / "walk.trc", forces=folder / "walk_grf.mot", **common)
    return c3d, trc


@pytest.fixture(scope="module")
def processed(simulation, trial):
    _, data, _ = simulation
    c3d, _ = trial
    dynamics = trial_dynamics(c3d)
    return dynamics, average_cycle(c3d, dynamics, float(data["speed_m_per_s"]), n_points=POINTS)


def _at_cycle_phases(data, values, start_s):
    """values (rows, N) of the simulation's points at the phases of a cycle starting at start_s."""
    n, duration = values.shape[1], float(data["duration_s"])
    phase0 = (start_s % duration) / duration
    closed = np.hstack([values, values[:, :1]])
    return periodic_cubic(np.arange(n + 1) / n, closed, phase0 + np.arange(POINTS) / POINTS, axis=1)


def test_every_cycle_is_found_and_used(processed):
    dynamics, cycle = processed
    assert cycle.skipped == [] and sum(cycle.used.values()) >= 3
    assert len(dynamics.heel_strikes_s["r"]) >= 2 and len(dynamics.heel_strikes_s["l"]) >= 2


def test_joint_moments_come_back_within_five_percent(simulation, processed):
    _, data, signals = simulation
    dynamics, cycle = processed
    assert cycle.average.duration_s == pytest.approx(float(data["duration_s"]), rel=2e-3)
    true = _at_cycle_phases(data, signals["joint_moments"][:3], dynamics.heel_strikes_s["r"][0])
    for row, joint in enumerate(("hip", "knee", "ankle")):
        error = cycle.measured.moments_nm[row] - true[row]
        assert np.sqrt(np.mean(error ** 2)) < 0.05 * np.ptp(true[row]), joint


def test_trc_and_mot_give_the_moments_of_the_c3d(trial):
    c3d, trc = trial
    from_c3d, from_trc = trial_dynamics(c3d), trial_dynamics(trc)
    for side in ("r", "l"):
        for joint in ("hip", "knee", "ankle"):
            np.testing.assert_allclose(from_trc.sides[side].moments[joint], from_c3d.sides[side].moments[joint],
                                       atol=0.02)


def test_muscle_states_give_the_simulation_metabolic_cost(simulation, processed):
    model, data, signals = simulation
    _, cycle = processed
    states = solve_muscle_states(model, cycle.measured, passive_moments=True)
    assert states.success, states.status
    assert states.moment_error_nm < 1e-4
    mass, speed = float(data["mass_kg"]), float(data["speed_m_per_s"])
    own = cycle_metabolic_summaries(signals, model.p0, mass, float(data["duration_s"]) / data["X"].shape[1], speed)
    recovered = cycle_metabolic_summaries({**states.signals, "joint_velocities": cycle.measured.velocities_rad_per_s},
                                          model.p0, mass, states.step_s, speed)
    for name in own:
        ratio = recovered[name].cost_of_transport / own[name].cost_of_transport
        tolerance = 0.10 if name == "kim" else 0.05  # kim: filtered velocity and power peaks (docstring)
        assert abs(ratio - 1) < tolerance, (name, ratio)
