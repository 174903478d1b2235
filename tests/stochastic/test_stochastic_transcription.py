"""The episodes transcription (gaitstudy.ocp.stochastic) on a double integrator, by hand.

p' = v, v' = u + e with u = u0 + Kp p + Kd v, T = 2 s on N = 3 nodes (h = 1 s).  The trajectory
p = [0, 1, 3], v = [0, 2, 2] with u0 = [2, 3, 0], Kp = 0.5, Kd = -1 and noise e = [0.25, -0.5] solves
the midpoint scheme exactly:
  interval 0: p_mid = 0.5, v_mid = 1, u_mid = 2.5 + 0.25 - 1 = 1.75, v_1 - v_0 = u_mid + e = 2
  interval 1: p_mid = 2,   v_mid = 2, u_mid = 1.5 + 1 - 2 = 0.5,    v_2 - v_1 = u_mid + e = 0
and the node controls are u = u0 + Kp p + Kd v = [2, 1.5, -0.5].
"""

import casadi as ca
import numpy as np
import pytest

from gaitstudy.ocp.stochastic import EpisodeNLP, EpisodeProblem, Feedback, noise_parameter, sample_noise

X_HAND = np.array([[0.0, 1.0, 3.0], [0.0, 2.0, 2.0]])
U0_HAND = np.array([[2.0, 3.0, 0.0]])
K_HAND = np.array([0.5, -1.0])
NOISE_HAND = np.array([0.25, -0.5])


def integrator(implicit=False):
    x, u, e = ca.SX.sym("x", 2), ca.SX.sym("u", 1), ca.SX.sym("e", 1)
    f = ca.vertcat(x[1], u + e)
    if implicit:
        xd = ca.SX.sym("xd", 2)
        return ca.Function("F", [x, xd, u, e], [xd - f])
    return ca.Function("f", [x, u, e], [f])


def effort():
    x, u, c = ca.SX.sym("x", 2), ca.SX.sym("u", 1), ca.SX.sym("c", 0)
    return ca.Function("L", [x, u, c], [0.5 * ca.sumsqr(u)])


def problem(episodes=1, scheme="midpoint", implicit=False, **kw):
    base = {"dynamics": integrator(implicit), "cost": effort(), "feedback": Feedback("shared", (0,), (1,)),
            "nodes": 3, "episodes": episodes, "duration_s": 2.0, "scheme": scheme}
    return EpisodeProblem(**{**base, **kw})


def evaluate(nlp, X, U0, K, noise):
    f, g = nlp.function(nlp.pack(X, U0, K), nlp.parameters(noise))
    return float(f), np.asarray(g).ravel()


def test_midpoint_defects_vanish_on_the_hand_trajectory_and_shift_by_hand_values():
    nlp = EpisodeNLP(problem())
    noise = NOISE_HAND.reshape(1, 2, 1)
    _, g = evaluate(nlp, X_HAND[:, :, None], U0_HAND, K_HAND, noise)
    assert g == pytest.approx(np.zeros(4), abs=1e-12)
    U0 = U0_HAND.copy()
    U0[0, 1] += 1.0  # enters both intervals with weight h/2: velocity defects -0.5
    _, g = evaluate(nlp, X_HAND[:, :, None], U0, K_HAND, noise)
    assert g == pytest.approx([0.0, -0.5, 0.0, -0.5])
    _, g = evaluate(nlp, X_HAND[:, :, None], U0_HAND, K_HAND + [1.0, 0.0], noise)
    assert g == pytest.approx([0.0, -0.5, 0.0, -2.0])  # -h Kp-change * p_mid


def test_backward_euler_defects_by_hand():
    """x_b - x_a - h f(x_b, u_b, e): u_1 = 1.5, u_2 = -0.5 (module docstring)."""
    nlp = EpisodeNLP(problem(scheme="backward_euler"))
    _, g = evaluate(nlp, X_HAND[:, :, None], U0_HAND, K_HAND, NOISE_HAND.reshape(1, 2, 1))
    assert g == pytest.approx([1 - 0 - 2, 2 - 0 - (1.5 + 0.25), 3 - 1 - 2, 2 - 2 - (-0.5 - 0.5)])


def test_implicit_residual_times_h_equals_the_explicit_defect():
    rng = np.random.default_rng(3)
    X, U0, K, noise = rng.normal(size=(2, 3, 2)), rng.normal(size=(1, 3)), rng.normal(size=2), rng.normal(size=(2, 2, 1))
    for scheme in ("midpoint", "backward_euler"):
        explicit = EpisodeNLP(problem(2, scheme, x_scale=(1.0, 2.0)))
        implicit = EpisodeNLP(problem(2, scheme, implicit=True, x_scale=(1.0, 2.0), residual_scale=(1.0, 0.5)))
        assert evaluate(implicit, X, U0, K, noise)[1] == pytest.approx(evaluate(explicit, X, U0, K, noise)[1])


def test_feedback_law_controls_and_objective():
    """u = u0 + Kp p + Kd v at the nodes; J = (1/N_s) sum_j sum_n u^2 / 2 (eq 6.14)."""
    nlp = EpisodeNLP(problem(episodes=2))
    X = np.stack([X_HAND, X_HAND + [[1.0], [0.0]]], axis=2)  # episode 2: p shifted by 1
    z = nlp.pack(X, U0_HAND, K_HAND)
    U = np.asarray(nlp.controls_function(z)).reshape(2, 3).T  # (node, episode)
    assert U[:, 0] == pytest.approx([2.0, 1.5, -0.5])
    assert U[:, 1] == pytest.approx(U[:, 0] + 0.5)
    f, _ = evaluate(nlp, X, U0_HAND, K_HAND, np.zeros((2, 2, 1)))
    assert f == pytest.approx((np.sum(U[:, 0] ** 2) + np.sum(U[:, 1] ** 2)) / 2 / 2)


def test_feedback_structures_sign_and_reference():
    x = np.array([1.0, 2.0, 3.0, 4.0])
    shared = Feedback("shared", (0, 1), (2, 3), sign=(1.0, -1.0), reference=(0.5, 0.0, 1.0, 0.0))
    assert shared.control(x, np.array([0.1, 0.2]), np.array([2.0, 3.0])) == pytest.approx(
        [0.1 + 2 * 0.5 + 3 * 2.0, 0.2 - (2 * 2.0 + 3 * 4.0)])
    per = Feedback("per_actuator", (0, 1), (2, 3))
    assert per.control(x, np.zeros(2), np.array([1.0, 2.0, 3.0, 4.0])) == pytest.approx(
        [1 * 1 + 3 * 3, 2 * 2 + 4 * 4])
    assert Feedback("none", (0,), (1,)).control(x, np.array([0.7]), np.zeros(0)) == pytest.approx([0.7])
    assert [Feedback(s, (0, 1), (2, 3)).n_gains(2) for s in ("none", "shared", "per_actuator")] == [0, 2, 4]


def test_task_constraints_mean_end_state_periodicity_and_consensus():
    """Rows after the defects: consensus (u0, k copies of episode 2 minus episode 1), partial sums,
    the mean end state minus its target, then x_j(N-1) - x_j(0)."""
    nlp = EpisodeNLP(problem(episodes=2, final_mean_state=(np.nan, 1.0), periodic=True))
    X = np.stack([X_HAND, X_HAND * 2], axis=2)
    z = nlp.pack(X, U0_HAND, K_HAND)
    g = np.asarray(nlp.function(z, nlp.parameters(np.zeros((2, 2, 1))))[1]).ravel()[8:]
    consensus, sums, mean, periodic = g[:5], g[5:7], g[7], g[8:]
    assert consensus == pytest.approx(np.zeros(5)) and sums == pytest.approx([0.0, 0.0])
    assert mean == pytest.approx((2.0 + 4.0) / 2 - 1.0)  # mean end velocity - 1
    assert periodic == pytest.approx([3.0, 2.0, 6.0, 4.0])
    z[nlp.n_x_vars + nlp.n_block] += 1.0  # episode 2's copy of u0(0)
    g = np.asarray(nlp.function(z, nlp.parameters(np.zeros((2, 2, 1))))[1]).ravel()[8:]
    assert g[0] == pytest.approx(1.0) and np.count_nonzero(g[:5]) == 1


def unit_vector():
    x = ca.SX.sym("x", 2)
    return ca.Function("unit_vector", [x], [ca.vertcat(ca.cos(x[0]), ca.sin(x[0]))])


def test_final_mean_function_bounds_the_episode_mean_of_phi_through_partial_sums():
    """Two episodes ending at p = 3 pi/2 and -pi/2 (mean pi/2, which the plain mean accepts): rows
    after defects (8) and consensus (5) are the velocity partial sums (2) and mean (1), the phi
    partial sums (2 x 2) and the mean [cos p, sin p] = [0, -1], bounded by [0, cos 0.1] .. [0, inf]."""
    spread = 0.1
    nlp = EpisodeNLP(problem(episodes=2, final_mean_state=(np.nan, 0.0), final_mean_function=unit_vector(),
                             final_mean_bounds=((0.0, np.cos(spread)), (0.0, np.inf))))
    X = np.zeros((2, 3, 2))
    X[0, -1] = [1.5 * np.pi, -0.5 * np.pi]
    z = nlp.pack(X, U0_HAND, K_HAND)
    sums = z[nlp.n_x_vars:].reshape(2, nlp.n_block)[:, -3:]  # [omega, cos, sin] partial sums per episode
    assert sums == pytest.approx(np.array([[0.0, 0.0, -1.0], [0.0, 0.0, -2.0]]), abs=1e-12)
    assert nlp.scale[nlp.n_x_vars:].reshape(2, nlp.n_block)[:, -2:] == pytest.approx(np.array([[1.0, 1.0], [2.0, 2.0]]))
    g = np.asarray(nlp.function(z, nlp.parameters(np.zeros((2, 2, 1))))[1]).ravel()
    assert g.size == nlp.n_constraints == 22
    assert g[13:20] == pytest.approx(np.zeros(7), abs=1e-12)
    assert g[20:] == pytest.approx([0.0, -1.0], abs=1e-12)
    lower, upper = nlp.constraint_bounds
    assert lower[:20] == pytest.approx(np.zeros(20)) and upper[:20] == pytest.approx(np.zeros(20))
    assert lower[20:] == pytest.approx([0.0, np.cos(spread)]) and list(upper[20:]) == [0.0, np.inf]
    assert lower[21] - g[21] == pytest.approx(np.cos(spread) + 1.0)  # violated by 1.995
    plain = EpisodeNLP(problem(episodes=2, final_mean_state=(np.pi / 2, 0.0)))
    g_plain = np.asarray(plain.function(plain.pack(X, U0_HAND, K_HAND), plain.parameters(np.zeros((2, 2, 1))))[1])
    assert g_plain.ravel()[13:] == pytest.approx(np.zeros(6), abs=1e-12)  # the raw mean is satisfied
    z[nlp.n_x_vars + 2 * nlp.n_block - 1] += 1.0  # episode 2's partial sum of sin p
    g = np.asarray(nlp.function(z, nlp.parameters(np.zeros((2, 2, 1))))[1]).ravel()
    assert g[19] == pytest.approx(1.0) and g[21] == pytest.approx(-0.5)
    lo, hi = nlp.bounds()
    phi_lo = lo[nlp.n_x_vars:].reshape(2, nlp.n_block)[:, -2:]
    assert np.all(phi_lo == -np.inf) and np.all(hi[nlp.n_x_vars:].reshape(2, nlp.n_block)[:, -2:] == np.inf)


def test_final_mean_function_must_map_the_state_to_a_column():
    x = ca.SX.sym("x", 3)
    with pytest.raises(ValueError, match="final_mean_function"):
        problem(final_mean_function=ca.Function("wrong", [x], [x[0]]))



def test_solve_respects_the_bounds_of_a_final_mean_function():
    """Least effort from rest with phi = p(T): u = 0 (p(T) = 0) when phi is free or inside its bounds,
    p(T) on the bound 1 when phi >= 1 is required."""
    x = ca.SX.sym("x", 2)
    end_position = ca.Function("p", [x], [x[0]])
    ends = []
    for bounds in ((-np.inf, np.inf), (-1.0, 1.0), (1.0, np.inf)):
        nlp = EpisodeNLP(problem(feedback=Feedback("none", (0,), (1,)), initial_state=(0.0, 0.0),
                                 final_mean_function=end_position, final_mean_bounds=bounds))
        sol = nlp.solve(nlp.pack(np.zeros((2, 3, 1)), np.zeros((1, 3)), []), np.zeros((1, 2, 1)))
        assert sol.success
        ends.append(sol.X[0, -1, 0])
    assert ends == pytest.approx([0.0, 0.0, 1.0], abs=1e-6)


def test_pack_unpack_and_bounds():
    nlp = EpisodeNLP(problem(episodes=2, initial_state=(-1.0, np.nan), state_bounds=((-5, -6), (5, 6)),
                             gain_bounds=(0.0, (10.0, 20.0))))
    X = np.arange(12.0).reshape(2, 3, 2)
    back = nlp.unpack(nlp.pack(X, U0_HAND, K_HAND))
    assert back[0] == pytest.approx(X) and back[1] == pytest.approx(U0_HAND) and back[2] == pytest.approx(K_HAND)
    lo, hi = (nlp.unpack(b) for b in nlp.bounds())
    assert lo[0][0, 0, :] == pytest.approx([-1.0, -1.0]) and hi[0][0, 0, :] == pytest.approx([-1.0, -1.0])
    assert lo[0][1, 0, :] == pytest.approx([-6.0, -6.0]) and hi[0][0, 1, :] == pytest.approx([5.0, 5.0])
    assert lo[2] == pytest.approx([0.0, 0.0]) and hi[2] == pytest.approx([10.0, 20.0])


def test_solve_recovers_the_hand_trajectory_as_the_unique_feasible_point():
    """With the initial state, u0 and K fixed by bounds, the dynamics leave only the hand trajectory
    (a square system); IPOPT must find it."""
    nlp = EpisodeNLP(problem(initial_state=(0.0, 0.0), open_loop_bounds=(U0_HAND, U0_HAND),
                             gain_bounds=(K_HAND, K_HAND)))
    sol = nlp.solve(nlp.pack(np.zeros((2, 3, 1)), U0_HAND, K_HAND), NOISE_HAND.reshape(1, 2, 1))
    assert sol.success
    assert sol.X[:, :, 0] == pytest.approx(X_HAND, abs=1e-6)
    assert sol.U[0, :, 0] == pytest.approx([2.0, 1.5, -0.5], abs=1e-6)


def test_noise_is_reproducible_from_the_seed_and_differs_across_seeds():
    a, b = sample_noise(7, 4, 5, 1, "gaussian"), sample_noise(7, 4, 5, 1, "gaussian")
    assert np.array_equal(a, b)
    assert not np.allclose(a, sample_noise(8, 4, 5, 1, "gaussian"))
    assert np.array_equal(sample_noise(7, 2, 5, 1, "gaussian"), a[:2])  # first episodes fixed by the seed
    u = sample_noise(1, 50, 200, 1, "uniform")
    assert u.min() >= -1 and u.max() <= 1 and abs(u.std() - 1 / np.sqrt(3)) < 0.01
    g = sample_noise(1, 50, 200, 1, "gaussian")
    assert abs(g.std() - 1.0) < 0.02
    assert noise_parameter(a)[:5] == pytest.approx(a[0, :, 0])  # E column j (N-1) + n
    with pytest.raises(ValueError, match="distribution"):
        sample_noise(0, 1, 1, 1, "cauchy")


def test_noise_enters_the_intervals_in_the_documented_order():
    """Episode j, interval n gets noise[j, n]: with zero noise elsewhere, only that defect moves."""
    nlp = EpisodeNLP(problem(episodes=2))
    X = np.stack([X_HAND, X_HAND], axis=2)
    _, base = evaluate(nlp, X, U0_HAND, K_HAND, np.zeros((2, 2, 1)))
    noise = np.zeros((2, 2, 1))
    noise[1, 0, 0] = 1.0
    _, moved = evaluate(nlp, X, U0_HAND, K_HAND, noise)
    change = (moved - base)[:8]
    assert change == pytest.approx([0, 0, 0, 0, 0, -1.0, 0, 0])  # episode 2, interval 0, velocity row


def test_closed_loop_matrix_and_equilibrium_of_the_integrator():
    """A = [[0, 1], [Kp, Kd]]; at rest v = 0 and u0 + Kp p = 0."""
    for implicit in (False, True):
        nlp = EpisodeNLP(problem(implicit=implicit, open_loop="constant"))
        A = nlp.closed_loop_matrix(np.array([0.3, 0.1]), np.array([[1.0]]), np.array([-4.0, -2.0]))
        assert A == pytest.approx(np.array([[0.0, 1.0], [-4.0, -2.0]]))
        rest = nlp.equilibrium(np.array([0.0, 0.5]), np.array([[1.0]]), np.array([-4.0, -2.0]))
        assert rest == pytest.approx([0.25, 0.0])


def test_ad_derivatives_match_central_differences():
    """Objective gradient, constraint Jacobian and Lagrangian Hessian of a small nonlinear episodes
    NLP (pendulum dynamics) along random directions."""
    x, u, e, c = ca.SX.sym("x", 2), ca.SX.sym("u", 1), ca.SX.sym("e", 1), ca.SX.sym("c", 1)
    f = ca.Function("f", [x, u, e], [ca.vertcat(x[1], -16.35 * ca.cos(x[0]) + u / 0.72 + e)])
    L = ca.Function("L", [x, u, c], [c[0] * ca.sin(x[0]) ** 2 + ca.sumsqr(u) * (1 + x[1] ** 2)])
    nlp = EpisodeNLP(EpisodeProblem(dynamics=f, cost=L, feedback=Feedback("shared", (0,), (1,)), nodes=5,
                                    episodes=3, duration_s=1.0, final_mean_state=(1.0, 0.0), x_scale=(1.0, 3.0)))
    rng = np.random.default_rng(0)
    z = rng.normal(size=nlp.size)
    P = nlp.parameters(rng.normal(size=(3, 4, 1)), [2.0])
    lam = rng.normal(size=nlp.n_constraints)
    zs = ca.SX.sym("z", nlp.size)
    fz, gz = nlp.function(zs, P)
    lagrangian = fz + ca.dot(ca.DM(lam), gz)
    derivs = ca.Function("d", [zs], [ca.gradient(fz, zs), ca.jacobian(gz, zs), ca.hessian(lagrangian, zs)[0]])
    grad, jac, hess = (np.asarray(m) for m in derivs(z))
    grad_lag = ca.Function("gl", [zs], [ca.gradient(lagrangian, zs)])
    step = 1e-6
    for _ in range(3):
        d = rng.normal(size=nlp.size)
        fp, gp = (np.asarray(v).ravel() for v in nlp.function(z + step * d, P))
        fm, gm = (np.asarray(v).ravel() for v in nlp.function(z - step * d, P))
        assert grad.ravel() @ d == pytest.approx((fp - fm)[0] / (2 * step), rel=1e-6)
        assert jac @ d == pytest.approx((gp - gm) / (2 * step), rel=1e-6, abs=1e-7)
        hd = (np.asarray(grad_lag(z + step * d)) - np.asarray(grad_lag(z - step * d))).ravel() / (2 * step)
        assert hess @ d == pytest.approx(hd, rel=1e-5, abs=1e-6)
