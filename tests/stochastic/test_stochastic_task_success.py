"""The swing-up's task constraints (mean of eq 6.17, circular_mean) and the task_success_fraction
outcome of both pendulum tasks, on hand-built data and one short noise continuation."""

import math

import numpy as np
import pytest

from gaitstudy.ocp.stochastic import EpisodeSolution
from gaitstudy.tasks.options import parse
from gaitstudy.tasks.options.pendulum import MuscleOptions, SwingupOptions
from gaitstudy.tasks.pendulum import (
    SUCCESS_TOLERANCE_RAD,
    UPRIGHT,
    _muscle_key,
    _swingup_key,
    muscle_nlp,
    muscle_outcomes,
    noise_continuation,
    solve_swingup,
    swingup_nlp,
    swingup_outcomes,
    upright_deviation,
)

SMALL = {"sigma": 1.0, "episodes": 3, "nodes": 10}


def constraints(nlp, X, U0, gains):
    z = nlp.pack(X, U0, gains)
    return np.asarray(nlp.function(z, nlp.parameters(np.zeros((nlp.Ns, nlp.N - 1, 1))))[1]).ravel()


def ends_at(theta_end, omega_end=0.0, nodes=10):
    """X (2, nodes, N_s) resting at -pi/2 until the last node, which holds theta_end, omega_end."""
    X = np.zeros((2, nodes, len(theta_end)))
    X[0] = -UPRIGHT
    X[0, -1], X[1, -1] = theta_end, omega_end
    return X


def test_default_task_constraint_is_the_episode_mean_of_eq_6_17():
    """Rows after defects (2 x 9 x 3) and consensus (12 x 2): partial sums (2 x 3), then
    mean theta(T) - pi/2 and mean omega(T) / 3 (x_scale), all equalities."""
    opts = parse(SwingupOptions, SMALL)
    assert opts.task_constraint == "mean"
    nlp = swingup_nlp(_swingup_key(opts))
    assert nlp.n_phi == 0 and nlp.mean_rows == [0, 1] and nlp.n_constraints == 86
    assert not np.any(nlp.constraint_bounds[0]) and not np.any(nlp.constraint_bounds[1])
    g = constraints(nlp, ends_at([1.0, 2.0, 4.0], [0.3, 0.6, 0.9]), np.zeros((1, 10)), np.zeros(2))
    assert g[78:84] == pytest.approx(np.zeros(6), abs=1e-12)
    assert g[84:] == pytest.approx([7.0 / 3 - UPRIGHT, 0.6 / 3])


def test_circular_mean_rejects_episodes_hanging_on_both_sides_that_the_mean_accepts():
    """Episodes at 3 pi/2 and -pi/2 (both hanging) and pi/2: mean theta = pi/2, so every row of the
    'mean' constraint is met; mean [cos, sin] = [0, -1/3] violates mean sin >= cos(s)."""
    theta = [1.5 * math.pi, -0.5 * math.pi, UPRIGHT]
    X = ends_at(theta)
    plain = swingup_nlp(_swingup_key(parse(SwingupOptions, SMALL)))
    assert constraints(plain, X, np.zeros((1, 10)), np.zeros(2))[78:] == pytest.approx(np.zeros(8), abs=1e-12)
    opts = parse(SwingupOptions, {**SMALL, "task_constraint": "circular_mean", "circular_spread_rad": 0.2})
    nlp = swingup_nlp(_swingup_key(opts))
    g = constraints(nlp, X, np.zeros((1, 10)), np.zeros(2))
    assert nlp.n_phi == 2 and nlp.mean_rows == [1] and g.size == 78 + 3 + 1 + 6 + 2
    assert g[78:88] == pytest.approx(np.zeros(10), abs=1e-12)  # omega sums and mean, phi sums
    assert g[88:] == pytest.approx([np.mean(np.cos(theta)), np.mean(np.sin(theta))], abs=1e-12)
    assert g[88:] == pytest.approx([0.0, -1.0 / 3.0], abs=1e-12)
    lower, upper = (b[88:] for b in nlp.constraint_bounds)
    assert lower == pytest.approx([0.0, math.cos(0.2)]) and list(upper) == [0.0, math.inf]
    assert g[89] < lower[1]
    up = constraints(nlp, ends_at([UPRIGHT, UPRIGHT + 2 * math.pi, UPRIGHT - 2 * math.pi]), np.zeros((1, 10)),
                     np.zeros(2))
    assert up[88:] == pytest.approx([0.0, 1.0], abs=1e-12)  # full turns are upright


def test_upright_deviation_wraps_full_turns():
    assert upright_deviation([UPRIGHT, 2.5 * math.pi, -1.5 * math.pi, 1.5 * math.pi, 0.0]) == pytest.approx(
        [0.0, 0.0, 0.0, -math.pi, -UPRIGHT])


def test_swingup_success_fraction_counts_episodes_within_the_tolerance_mod_2_pi():
    """Of six episodes, four end within 0.2 rad of upright: pi/2, pi/2 + 0.19, 5 pi/2 + 0.1 (one turn
    further) and -3 pi/2; pi/2 - 0.21 and 3 pi/2 (hanging) do not."""
    assert SUCCESS_TOLERANCE_RAD == 0.2
    theta = [UPRIGHT, UPRIGHT + 0.19, UPRIGHT - 0.21, 2.5 * math.pi + 0.1, -1.5 * math.pi, 1.5 * math.pi]
    nlp = swingup_nlp(_swingup_key(parse(SwingupOptions, {**SMALL, "episodes": 6})))
    X = ends_at(theta)
    U = np.zeros((1, 10, 6))
    sol = EpisodeSolution(X=X, U0=np.zeros((1, 10)), gains=np.zeros(2), U=U, objective=0.0, status="Solve_Succeeded",
                          success=True, iterations=0, wall_time_s=0.0)
    assert swingup_outcomes(sol, nlp)["task_success_fraction"] == pytest.approx(4 / 6)


def test_muscle_success_fraction_counts_episodes_held_within_the_tolerance_at_every_node():
    """Episode 1 upright throughout, episode 2 leaves by 0.25 rad at one node, episode 3 stays 0.15 rad
    off: two of three are held."""
    nlp = muscle_nlp(_muscle_key(parse(MuscleOptions, {"sigma": 1.0, "episodes": 3, "nodes": 10})))
    X = np.zeros((6, 10, 3))
    X[0], X[2:4], X[4:6] = UPRIGHT, 0.1, 1.0
    X[0, 4, 1] += 0.25
    X[0, :, 2] -= 0.15
    sol = EpisodeSolution(X=X, U0=np.full((2, 1), 0.1), gains=np.zeros(4), U=np.full((2, 10, 3), 0.1), objective=0.0,
                          status="Solve_Succeeded", success=True, iterations=0, wall_time_s=0.0)
    assert muscle_outcomes(sol, nlp)["task_success_fraction"] == pytest.approx(2 / 3)


def test_circular_mean_keeps_the_episodes_up_where_the_mean_lets_them_hang(tmp_path):
    """Noise continuation to sigma = 1 rad/s^2 with 8 episodes: the IPOPT solution meets the circular
    rows (mean cos = 0, mean sin >= cos 0.05, the default s, mean omega = 0) and most episodes end upright, while the
    raw mean leaves most of them elsewhere."""
    fractions = {}
    for constraint in ("mean", "circular_mean"):
        chain = noise_continuation(solve_swingup, {"episodes": 8, "task_constraint": constraint}, [0.1, 1.0], 0,
                                   tmp_path / constraint)
        assert all(r.success for _, r, _ in chain)
        fractions[constraint] = chain[-1][1].outcomes["task_success_fraction"]
        theta, omega = np.load(chain[-1][2])["X_episodes"][:, -1]
    assert np.cos(theta).mean() == pytest.approx(0.0, abs=1e-6) and omega.mean() == pytest.approx(0.0, abs=1e-6)
    assert np.sin(theta).mean() >= math.cos(0.05) - 1e-6
    assert fractions["circular_mean"] >= 0.75 and fractions["mean"] <= 0.25  # measured: 1 and 0.125
