"""The noisy multi-cycle gait NLP (gaitstudy.ocp.multicycle) against the one-interval gait NLP and
hand computations: the same terms and residuals for a repeated solution (eq 6.32 through the mirror
for odd series), noise entering one equation-of-motion row, and the controls of eq 6.29."""

import numpy as np
import pytest

from gaitstudy.model import Gait2D, layout
from gaitstudy.ocp import multicycle
from gaitstudy.model.gait2d import planar_collocation_spec
from gaitstudy.ocp.nlp import NOMINAL_CYCLE_S, parameter_vector, residual_row_scale
from gaitstudy.ocp.solve import gait_nlp, solve_gait
from gaitstudy.tasks.options import parse
from gaitstudy.tasks.options.gait import GaitOptions

NODES = 12
OPTIONS = {"model": {"actuation": "torques"}, "solver": {"tol": 1e-6, "constraint_tol": 1e-8},
           "problem": {"nodes": NODES, "cycle": "half",
                       "weights": {"tracking": 1.0, "effort": 0.001, "regularisation": 1e-4}}}


@pytest.fixture(scope="module")
def setup():
    opts = parse(GaitOptions, OPTIONS)
    model = Gait2D(opts.parameters())
    problem = opts.gait_problem()
    sol = solve_gait(model, problem, guess="reference")
    assert sol.success
    return model, problem, sol


def _series(setup, cycles, joints=("hip_r",), feedback="none"):
    model, problem, sol = setup
    nlp = multicycle.built_multicycle(model, problem, cycles, joints, feedback)
    z = multicycle.tile(nlp.structure, sol.X, sol.U, [sol.T], problem.speed_m_per_s)
    return nlp, z


def _evaluate(nlp, model, problem, z, noise=None):
    s = nlp.structure
    noise = np.zeros((s.n_noise, s.nodes)) if noise is None else noise
    P = multicycle.parameter_vector(nlp, model, problem, noise)
    f, g = nlp.nlp_function(z, P)
    terms = {k: float(v) for k, v in nlp.term_function(z=z, P=P).items()}
    return float(f), np.asarray(g).ravel(), terms


def test_one_interval_without_noise_is_the_periodic_gait(setup):
    """C = 1: every term equals the gait NLP's for the same trajectory."""
    model, problem, sol = setup
    view = gait_nlp(model, problem, "reference")
    P = parameter_vector(view.built, model, problem)
    expected = {k: float(v) for k, v in view.built.term_function(
        z=view.built.decision.pack(sol.X, sol.U, None, sol.T), P=P).items()}
    nlp, z = _series(setup, 1)
    _, g, terms = _evaluate(nlp, model, problem, z)
    assert terms == pytest.approx(expected, rel=1e-12)
    assert np.abs(g).max() < 1e-6  # the gait solution solves the series of one interval


@pytest.mark.parametrize("cycles", [2, 3])
def test_a_repeated_solution_solves_the_series(setup, cycles):
    """The solution repeated over C half cycles (mirrored in the odd ones, closed through S^C: the
    mirror only for odd C) has the same terms and satisfies every residual row."""
    model, problem, sol = setup
    nlp1, z1 = _series(setup, 1)
    _, _, single = _evaluate(nlp1, model, problem, z1)
    nlp, z = _series(setup, cycles)
    f, g, terms = _evaluate(nlp, model, problem, z)
    assert terms == pytest.approx(single, rel=1e-9)
    assert f == pytest.approx(sol.objective, rel=1e-9)
    assert np.abs(g).max() < 1e-6
    X, U0, T, k = nlp.decision.unpack(z)
    assert X[0, NODES] - X[0, 0] == pytest.approx(problem.speed_m_per_s * T[0] / 2)
    X = X.copy()
    X[3, 2 * NODES - 1] += 0.1  # the hip angle at the last point of the second interval
    assert np.abs(_evaluate(nlp, model, problem, nlp.decision.pack(X, U0, T, k))[1]).max() > 1e-3


def test_noise_enters_one_equation_of_motion_row(setup):
    """A noise e at point i and joint knee_l changes only residual row (9 + 3 + 4) of point i, by
    -e times that row's scale."""
    model, problem, _ = setup
    nlp, z = _series(setup, 2, joints=("hip_r", "knee_l"))
    _, g0, _ = _evaluate(nlp, model, problem, z)
    noise = np.zeros((2, 2 * NODES))
    noise[1, 7] = 5.0
    _, g1, _ = _evaluate(nlp, model, problem, z, noise)
    scale = residual_row_scale(planar_collocation_spec("torques"), NOMINAL_CYCLE_S / 2 / NODES)
    row = 7 * 18 + layout.NQ + 3 + layout.JOINTS.index("knee_l")
    diff = g1 - g0
    assert diff[row] == pytest.approx(-5.0 * scale[layout.NQ + 3 + 4], rel=1e-12)
    assert np.count_nonzero(np.abs(diff) > 1e-14) == 1


def test_controls_are_the_mirrored_open_loop_plus_shared_feedback(setup):
    """u = u0_c + Kp theta + Kd omega per joint (eq 6.29), u0 mirrored in the odd half cycle."""
    model, problem, _ = setup
    nlp, z = _series(setup, 2, feedback="shared")
    rng = np.random.default_rng(3)
    X, U0, T, _ = nlp.decision.unpack(z)
    U0 = rng.normal(size=U0.shape)
    k = np.array([-30.0, 4.0])
    z = nlp.decision.pack(X, U0, T, k)
    P = multicycle.parameter_vector(nlp, model, problem, np.zeros((1, 2 * NODES)))
    U = np.asarray(nlp.signal_function(z=z, P=P)["controls"])
    mirror = layout.mirror_permutation(False)["u"]
    open_loop = np.hstack([U0, U0[mirror]])
    expected = open_loop + k[0] * X[3:9] + k[1] * X[12:18]
    assert U == pytest.approx(expected, rel=1e-12)


def test_muscle_feedback_is_the_stretch_in_optimal_fibre_lengths():
    """A_mj = -d_mj / Lceopt_m on the muscle's own leg, zero rows for the muscles a prosthesis removes."""
    model = Gait2D(parse(GaitOptions, {"model": {"prosthesis": {"side": "right"}}}).parameters())
    problem = parse(GaitOptions, {"problem": {"nodes": 4, "weights": {"effort": 1.0}}}).gait_problem()
    s = multicycle.multicycle_structure(model, problem, 1, ("hip_r",), "shared")
    A = np.asarray(multicycle._feedback_matrix(s, model, model.p0))
    blocks = model.param_layout.unpack(model.p0)
    m = layout.MUSCLES.index("hamstrings_l")
    assert A[m, 3] == pytest.approx(-blocks["arm_hip_m"][m] / blocks["lceopt_m"][m])
    assert A[m, 4] == pytest.approx(-blocks["arm_knee_m"][m] / blocks["lceopt_m"][m])
    assert A[m, :3] == pytest.approx(0.0)
    assert A[layout.MUSCLES.index("soleus_r")] == pytest.approx(0.0)
    assert np.abs(A[layout.MUSCLES.index("vasti_r"), 1]) > 0


def test_muscle_excitations_are_bounded_through_the_total_control():
    """With a right prosthesis: path rows hold the total u of the 13 muscles present in [0, 1]; their
    u0 may leave [0, 1] (OPEN_LOOP_RANGE), the removed muscles' u0 is 0."""
    model = Gait2D(parse(GaitOptions, {"model": {"prosthesis": {"side": "right"}}}).parameters())
    problem = parse(GaitOptions, {"problem": {"nodes": 4, "weights": {"effort": 1.0}}}).gait_problem()
    nlp = multicycle.built_multicycle(model, problem, 2, ("hip_r",), "shared")
    assert nlp.n_path == 13 * 8
    lo, hi = multicycle.constraint_bounds(nlp)
    assert (lo[nlp.n_dynamics:] == 0).all() and (hi[nlp.n_dynamics:] == 1).all()
    zlo, zhi = multicycle.variable_bounds(nlp, model, problem, [1.0, 1.0])
    U0lo, U0hi = (nlp.decision.unpack(b)[1] for b in (zlo, zhi))
    removed = [layout.MUSCLES.index(f"{m}_r") for m in layout.PROSTHESIS_REMOVED_MUSCLES]
    assert (U0lo[removed] == 0).all() and (U0hi[removed] == 0).all()
    present = [m for m in range(layout.NM) if m not in removed]
    assert (U0lo[present] == multicycle.OPEN_LOOP_RANGE[0]).all()
    assert (U0hi[present] == multicycle.OPEN_LOOP_RANGE[1]).all()
