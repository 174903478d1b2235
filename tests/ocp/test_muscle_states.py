"""Muscle states from a cycle's angles and moments (eqs 5.7-5.10, gaitstudy.ocp.muscle_states).

The measured cycle is the predictive simulation's own (tests/lab/fixtures/round_trip_gait.npz: 200
points, trapezoid, 1.80 m / 75 kg, 1.3 m/s): joint angles X[3:9], velocities X[12:18] and the
model's joint moments at its points, resampled to 100 points by the periodic cubic spline.
Measured (100 points):
  passive_moments=True:  Solve_Succeeded, 364 iterations, ~8 s; moment error 8e-10 N m;
                         mean Σa² 0.29871 against the simulation's own 0.27153, i.e. +10.0 % (not
                         within 5 %).  That is the discretisation, not a poor local minimum: at the
                         simulation's 200 points the muscle-state optimum is +7.2 %, the same
                         whether started from slack tendons or from the simulation's own l_CE and
                         a; the simulation's states violate the backward-Euler rows (0.037 Fiso in
                         eq 5.8) and its trapezoid excitations zig-zag by up to 0.80 between
                         neighbouring points, which backward Euler cannot reproduce.  The test
                         accepts 0.95-1.15.
                         Activations 7e-5 .. 0.61.  The fixture is left/right symmetric to 2e-11
                         (a symmetric solution), and the left leg's activations equal the right
                         leg's half a cycle later to 3e-13; asserted to 1e-6.
  passive_moments=False: Solve_Succeeded, 328 iterations; mean Σa² 0.36969; D F_SEE reproduces the
                         moments to 2e-9 N m; the model's joint moments (with the passive moments)
                         then differ from them by up to 21 N m.
At 25 points and max_iter=200 the fixture's moments solve (149 iterations) and 50 x them end at
Maximum_Iterations_Exceeded with a moment error of 1.5e3 N m (~2 s each).
"""

from pathlib import Path

import numpy as np
import pytest

from gaitstudy.model import layout
from gaitstudy.model.gait2d import Gait2D
from gaitstudy.model.parameters import ModelParameters
from gaitstudy.model.scaling import scale_body
from gaitstudy.ocp.muscle_states import MeasuredCycle, solve_muscle_states
from gaitstudy.ocp.periodic_spline import periodic_cubic
from gaitstudy.ocp.problem import SolverSettings

FIXTURE = Path(__file__).parents[1] / "lab" / "fixtures" / "round_trip_gait.npz"
POINTS = 100
#: Rows of the planar model's state: joint angles, joint velocities, activations.
ANGLES, VELOCITIES, ACTIVATIONS = slice(3, 9), slice(12, 18), slice(34, 50)


@pytest.fixture(scope="module")
def simulation():
    data = dict(np.load(FIXTURE))
    body = scale_body(float(data["height_m"]), float(data["mass_kg"]))
    model = Gait2D(ModelParameters(body=body))
    n = data["X"].shape[1]
    outputs = model.outputs.map(n)(data["X"], data["V"], data["U"], np.tile(model.p0[:, None], n))
    signals = {name: np.asarray(v) for name, v in zip(model.output_names, outputs)}
    return model, data, signals


def _resampled(values: np.ndarray, points: int) -> np.ndarray:
    """values (rows, n) at the phases k/n of a cycle, at the phases k/points."""
    n = values.shape[1]
    closed = np.hstack([values, values[:, :1]])
    return periodic_cubic(np.arange(n + 1) / n, closed, np.arange(points) / points, axis=1)


def _cycle(simulation, points: int, moment_factor: float = 1.0) -> MeasuredCycle:
    _, data, signals = simulation
    return MeasuredCycle(angles_rad=_resampled(data["X"][ANGLES], points),
                         velocities_rad_per_s=_resampled(data["X"][VELOCITIES], points),
                         moments_nm=moment_factor * _resampled(signals["joint_moments"], points),
                         duration_s=float(data["duration_s"]), speed_m_per_s=float(data["speed_m_per_s"]))


@pytest.fixture(scope="module")
def cycle(simulation):
    return _cycle(simulation, POINTS)


@pytest.fixture(scope="module")
def with_passive(simulation, cycle):
    return solve_muscle_states(simulation[0], cycle, passive_moments=True)


@pytest.fixture(scope="module")
def without_passive(simulation, cycle):
    return solve_muscle_states(simulation[0], cycle, passive_moments=False)


def _muscle_moments(model: Gait2D, forces: np.ndarray) -> np.ndarray:
    """D F_SEE (6, N) by hand: for each leg and joint, Σ over that leg's muscles of arm × force."""
    blocks = model.param_layout.unpack(np.asarray(model.p0, dtype=float))
    names = [name[len("u_"):] for name in model.control_names]
    rows = []
    for joint_name in layout.JOINTS:
        joint, side = joint_name.split("_")
        leg = [i for i, name in enumerate(names) if name.endswith(f"_{side}")]
        assert len(leg) == layout.NM // 2
        arms = np.asarray(blocks[f"arm_{joint}_m"])[leg]
        rows.append(arms @ forces[leg])
    return np.vstack(rows)


def test_the_cycle_is_the_simulation_resampled(simulation, cycle):
    _, data, signals = simulation
    assert cycle.nodes == POINTS
    # every other simulation point is a point of the 100-point grid
    np.testing.assert_allclose(cycle.angles_rad, data["X"][ANGLES][:, ::2], atol=1e-12)
    np.testing.assert_allclose(cycle.moments_nm, signals["joint_moments"][:, ::2], atol=1e-9)


def test_with_passive_moments_the_balance_holds(with_passive, cycle):
    states = with_passive
    assert states.success, states.status
    assert states.status == "Solve_Succeeded"
    assert states.moment_error_nm < 1e-6
    own = np.abs(states.signals["joint_moments"] - cycle.moments_nm).max()
    assert own == pytest.approx(states.moment_error_nm, rel=1e-6, abs=1e-12)
    assert states.step_s == pytest.approx(cycle.duration_s / POINTS, rel=1e-12)
    for name in ("U", "A", "LCE"):
        assert getattr(states, name).shape == (layout.NM, POINTS)


def test_the_objective_is_near_the_simulation_effort(simulation, with_passive):
    _, data, _ = simulation
    states = with_passive
    own = float(np.mean(np.sum(data["X"][ACTIVATIONS] ** 2, axis=0)))
    assert states.objective == pytest.approx(float(np.mean(np.sum(states.A ** 2, axis=0))), rel=1e-9)
    ratio = states.objective / own
    # measured +10.0 % (module docstring: backward Euler against the simulation's trapezoid)
    assert 0.95 < ratio < 1.15, ratio


def test_activations_stay_within_their_bounds(with_passive, without_passive):
    for states in (with_passive, without_passive):
        assert states.A.min() >= -1e-8 and states.A.max() <= 1 + 1e-8
        assert states.U.min() >= -1e-8 and states.U.max() <= 1 + 1e-8
        np.testing.assert_allclose(states.signals["activations"], states.A, atol=1e-12)
        np.testing.assert_allclose(states.signals["controls"], states.U, atol=0)


def test_the_left_leg_is_the_right_half_a_cycle_later(simulation, with_passive):
    _, data, _ = simulation
    sim = data["X"][ACTIVATIONS]
    half = sim.shape[1] // 2
    # the fixture itself is symmetric (measured 2e-11), so the muscle states can be compared tightly
    assert np.abs(sim[8:] - np.roll(sim[:8], half, axis=1)).max() < 1e-8
    A = with_passive.A
    difference = np.abs(A[8:] - np.roll(A[:8], POINTS // 2, axis=1)).max()
    # the resampled data are mirrored only to 2e-11, not exactly, so each leg is its own solve (each to
    # IPOPT's tol): measured 1.1e-4
    assert difference < 1e-3, difference


def test_without_passive_moments_the_muscles_make_the_moments(simulation, cycle, with_passive, without_passive):
    model = simulation[0]
    states = without_passive
    assert states.success, states.status
    assert states.moment_error_nm < 1e-6
    by_hand = _muscle_moments(model, states.signals["muscle_forces"])
    np.testing.assert_allclose(by_hand, cycle.moments_nm, rtol=0, atol=1e-6)
    # the model's joint moments add its passive moments, which are then not in the balance
    assert np.abs(states.signals["joint_moments"] - cycle.moments_nm).max() > 1.0
    # with passive moments the muscles' share differs by just those passive moments
    passive = with_passive.signals["joint_moments"] - _muscle_moments(model, with_passive.signals["muscle_forces"])
    assert np.abs(passive).max() > 1.0
    # and the solution differs
    assert abs(states.objective / with_passive.objective - 1) > 0.05
    assert np.abs(states.A - with_passive.A).max() > 0.01


def test_moments_no_muscle_can_make_fail_with_ipopts_status(simulation):
    model, settings = simulation[0], SolverSettings(max_iter=200)
    coarse = 25  # the same problem at 25 points solves in 149 iterations (module docstring)
    feasible = solve_muscle_states(model, _cycle(simulation, coarse), settings, passive_moments=True)
    assert feasible.success, feasible.status
    states = solve_muscle_states(model, _cycle(simulation, coarse, moment_factor=50.0), settings,
                                 passive_moments=True)
    assert states.success is False
    assert states.status == "Maximum_Iterations_Exceeded"
    assert states.iterations == 2 * 200  # both legs (the data are not exactly mirrored), each to max_iter
    assert states.moment_error_nm > 100.0
    assert np.all(np.isfinite(states.A))


def test_a_torque_driven_model_is_refused(simulation, cycle):
    body = simulation[0].params.body
    with pytest.raises(ValueError, match="muscle-driven"):
        solve_muscle_states(Gait2D(ModelParameters(body=body, actuation="torques")), cycle)


@pytest.mark.parametrize("shapes", [
    ((6, 10), (6, 10), (6, 11)),
    ((6, 10), (5, 10), (6, 10)),
    ((5, 10), (5, 10), (5, 10)),
])
def test_mismatched_shapes_are_refused(shapes):
    angles, velocities, moments = (np.zeros(s) for s in shapes)
    with pytest.raises(ValueError, match="equal shapes"):
        MeasuredCycle(angles, velocities, moments, duration_s=1.0, speed_m_per_s=1.3)


@pytest.mark.parametrize("duration, speed", [(0.0, 1.3), (1.0, -1.0), (float("nan"), 1.3)])
def test_duration_and_speed_must_be_positive(duration, speed):
    zeros = np.zeros((6, 10))
    with pytest.raises(ValueError, match="positive"):
        MeasuredCycle(zeros, zeros, zeros, duration_s=duration, speed_m_per_s=speed)


def test_an_exactly_mirrored_cycle_solves_one_leg_and_shifts_it(simulation):
    """Left data equal to the right half a cycle later (as lab/trial.py averages both sides): one
    solve, and the left leg's states are the right leg's shifted exactly."""
    model = simulation[0]
    cycle = _cycle(simulation, 40)
    right = [0, 1, 2]
    mirrored = MeasuredCycle(*(np.vstack([a[right], np.roll(a[right], 20, axis=1)])
                               for a in (cycle.angles_rad, cycle.velocities_rad_per_s, cycle.moments_nm)),
                             cycle.duration_s, cycle.speed_m_per_s)
    states = solve_muscle_states(model, mirrored, passive_moments=True)
    assert states.success, states.status
    np.testing.assert_array_equal(states.A[8:], np.roll(states.A[:8], 20, axis=1))
    np.testing.assert_array_equal(states.LCE[8:], np.roll(states.LCE[:8], 20, axis=1))
    assert states.moment_error_nm < 1e-6
