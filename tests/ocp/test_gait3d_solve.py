"""A 3D gait solved through the collocation core: 8 points, eq 4.14's objective (tracking of the 3D
reference, volume-weighted effort, trunk and shoulder terms) and a small regularisation, from the
reference data, with the friction smoothed (v0 = 0.1 m/s in p), in CasADi's virtual
machine; then one step of the friction continuation.  About a minute on one core."""

import dataclasses

import numpy as np
import pytest

from gaitstudy.model.osim.gait3d import Gait3D
from gaitstudy.ocp.continuation import friction_continuation
from gaitstudy.ocp.nlp import NOMINAL_CYCLE_S, residual_row_scale
from gaitstudy.ocp.problem import GaitProblem, SolverSettings
from gaitstudy.ocp.solve import gait_nlp, make_guess, solve_gait

NODES = 8
SPEED = 1.13


@pytest.fixture(scope="module")
def model():
    return Gait3D()


@pytest.fixture(scope="module")
def problem():
    solver = dataclasses.replace(SolverSettings(), compile=False, tol=1e-4)
    return GaitProblem(nodes=NODES, weights={"tracking": 1.0, "effort": 150.0, "trunk": 0.5, "shoulder": 10.0,
                                                "regularisation": 1e-3},
                       speed_m_per_s=SPEED, solver=solver)


@pytest.fixture(scope="module")
def smooth(model):
    return model.with_friction_velocity(0.1)


@pytest.fixture(scope="module")
def solution(model, problem, smooth):
    return solve_gait(model, problem, guess="reference_data", p=smooth)


def _residuals(model, sol, p):
    """The model's residual at every point of the backward-Euler cycle (pelvis_tx one cycle back at
    point 0), each row scaled as the NLP scales it."""
    X, h = sol.X, sol.T / NODES
    previous = np.roll(X, 1, axis=1)
    previous[model.coordinates.index("pelvis_tx"), 0] -= SPEED * sol.T
    scale = residual_row_scale(model.collocation_spec(), NOMINAL_CYCLE_S / NODES)
    return np.column_stack([model.residual(X[:, i], (X[:, i] - previous[:, i]) / h, sol.U[:, i], p) * scale
                            for i in range(NODES)])


def test_the_3d_gait_solves_and_satisfies_the_model(model, solution, smooth):
    assert solution.success, solution.status
    assert np.max(np.abs(_residuals(model, solution, smooth))) < 1e-4
    assert solution.model["mass_kg"] == pytest.approx(model.model_mass_kg)
    np.testing.assert_array_equal(solution.model_p, smooth)


def test_the_mean_vertical_ground_reaction_is_body_weight(model, solution, smooth):
    """Over a periodic cycle the vertical momentum returns to its start, so the mean vertical GRF is
    the weight; on 8 backward-Euler points only to about 2 % (measured 0.982), since the pelvis_ty
    row holds M(q_i) dv/dt + C(q_i, v_i) v_i at each point, which does not telescope as the momentum's
    difference would."""
    grf = solution.signals["grf_bw"]
    assert np.mean(grf[1] + grf[4]) == pytest.approx(1.0, abs=0.03)


def test_the_solve_tracks_better_than_its_start(model, problem, solution, smooth):
    view = gait_nlp(model, problem, "reference_data")
    start = make_guess(model, problem, "reference_data")
    from gaitstudy.ocp.nlp import parameter_vector
    z = view.built.decision.pack(start.X, start.U, None, start.T)
    terms = view.built.term_function(z=z, P=parameter_vector(view.built, model, problem, p=smooth))
    assert solution.terms["tracking"] < 0.5 * float(terms["tracking"])


def test_the_friction_continuation_reaches_the_velocity_of_p(model, problem, solution):
    target = model.with_friction_velocity(0.03)
    chain = friction_continuation(model, problem, solution, p=target, velocities=(0.1, 0.05))
    assert [s.success for s in chain] == [True, True]  # 0.1, the start's own, is not solved again
    v0 = [float(s.model_p[model.param_layout.slices()["friction_velocity_m_per_s"]][0]) for s in chain]
    assert v0 == [0.05, 0.03]
    assert chain[0].problem["solver"]["mu_init"] == problem.solver.tol
    assert np.max(np.abs(_residuals(model, chain[-1], target))) < 1e-4
