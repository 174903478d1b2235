"""The pendulum tasks of chapter VI: options, trajectory files, noise continuation, and the
chapter's findings (the swing-up at reduced size: 10 episodes, 3 noise seeds)."""

import json

import casadi as ca
import numpy as np
import pytest

from gaitstudy.bench import BENCHMARKS
from gaitstudy.tasks.base import TaskError
from gaitstudy.tasks.pendulum import (
    convergence_table,
    load_trajectory,
    muscle_dynamics,
    noise_continuation,
    solve_muscle_pendulum,
    solve_swingup,
)
from gaitstudy.tasks import task_module
from gaitstudy.tasks.options import parse
from gaitstudy.tasks.options.pendulum import MuscleOptions, SwingupOptions

MUSCLE = {"nodes": 600}


@pytest.mark.parametrize("options, named", [
    ({"nodes": 5}, "nodes"), ({"episodes": 0}, "episodes"), ({"sigma": -1.0}, "sigma"),
    ({"sigma": "big"}, "sigma"), ({"feedback": "pid"}, "feedback"), ({"noise": "cauchy"}, "noise"),
    ({"nodes": 60.5}, "nodes"), ({"episodes": True}, "episodes"), ({"sigmas": [1]}, "sigmas"),
    ({"task_constraint": "median"}, "task_constraint"), ({"circular_spread_rad": 1.5}, "circular_spread_rad"),
    ({"circular_spread_rad": -0.1}, "circular_spread_rad"),
])
def test_bad_swingup_options_name_the_option(options, named):
    with pytest.raises(TaskError, match=named):
        parse(SwingupOptions, options)


def test_bad_muscle_options_and_subjects_are_rejected():
    with pytest.raises(TaskError, match="weight"):
        parse(MuscleOptions, {"weight": -5})
    with pytest.raises(TaskError, match="max_open_loop_input"):
        parse(MuscleOptions, {"max_open_loop_input": 0})
    with pytest.raises(TaskError, match="subject"):
        task_module("pendulum_swingup").validate({}, {"height_m": 1.8})
    assert parse(MuscleOptions, {"sigma": 1, "weight": 50000}).sigma == 1.0


def test_trajectory_file_round_trip_and_continuation_guess(tmp_path):
    """The deterministic solution (one episode) warm-starts 4 noisy episodes; the file holds the
    episode mean, SD and per-episode arrays, is written atomically, and a foreign or mismatched
    guess is a TaskError."""
    det = solve_swingup({"sigma": 0.0}, 0, None)
    assert det.success and det.objective == pytest.approx(29.10, abs=0.01)
    first = det.save(tmp_path / "det.npz")
    noisy = solve_swingup({"sigma": 0.1, "episodes": 4}, 3, first)
    assert noisy.success and noisy.attempts[0]["guess"] == str(first)
    path = noisy.save(tmp_path / "noisy.npz")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["det.npz", "noisy.npz"]
    data = load_trajectory(path)
    assert data["X_episodes"].shape == (2, 60, 4) and data["U_episodes"].shape == (1, 60, 4)
    assert data["X"] == pytest.approx(data["X_episodes"].mean(axis=2))
    assert data["X_sd"][0, -1] == pytest.approx(noisy.outcomes["final_angle_sd_rad"])
    assert data["noise"].shape == (4, 59, 1) and np.abs(data["noise"]).max() > 0
    assert data["header"]["task"] == "swingup" and data["header"]["seed"] == 3
    assert data["header"]["states"] == ["theta", "omega"] and data["gains"].shape == (2,)
    assert data["U_episodes"][0, :, 0] == pytest.approx(
        data["U0"][0] + data["gains"][0] * data["X_episodes"][0, :, 0] + data["gains"][1] * data["X_episodes"][1, :, 0])
    json.dumps(noisy.outcomes)
    with pytest.raises(TaskError, match="nodes"):
        solve_swingup({"sigma": 0.1, "episodes": 4, "nodes": 30}, 0, path)
    with pytest.raises(TaskError, match="swingup"):
        solve_muscle_pendulum({**MUSCLE, "sigma": 0.1}, 0, path)


def test_noise_continuation_reuses_the_seed_and_the_previous_level(tmp_path):
    chain = noise_continuation(solve_swingup, {"episodes": 4}, [0.5, 0.1], 2, tmp_path)
    assert [s for s, _, _ in chain] == [0.0, 0.1, 0.5]
    assert all(r.success for _, r, _ in chain)
    assert chain[2][1].attempts[0]["guess"] == str(chain[1][2])
    xi = [load_trajectory(p)["noise"] / s for s, _, p in chain[1:]]
    assert xi[0] == pytest.approx(xi[1])  # one realisation, scaled by sigma


@pytest.fixture(scope="module")
def swingup_chains(tmp_path_factory):
    """Noise continuation 0 -> 0.1 -> 0.5 -> 1 rad/s^2 with 10 episodes, three noise seeds, with the
    feedback of eq 6.18 and with K fixed to 0."""
    root = tmp_path_factory.mktemp("swingup")
    out = {}
    for feedback in ("shared", "none"):
        for seed in range(3):
            chain = noise_continuation(solve_swingup, {"episodes": 10, "feedback": feedback}, [0.1, 0.5, 1.0],
                                       seed, root / f"{feedback}{seed}")
            assert all(r.success for _, r, _ in chain)
            out[feedback, seed] = {s: r.outcomes for s, r, _ in chain}
    return out


def test_final_swing_up_happens_later_with_noise(swingup_chains):
    """Section 6.3: "the final swing-up ... occurred later for a larger noise amplitude"."""
    for seed in range(3):
        chain = swingup_chains["shared", seed]
        assert chain[1.0]["swingup_time_s"] > chain[0.0]["swingup_time_s"] + 0.05


def test_feedback_reduces_the_spread_against_the_same_noise_without_feedback(swingup_chains):
    ratios = []
    for seed in range(3):
        closed, open_ = swingup_chains["shared", seed][1.0], swingup_chains["none", seed][1.0]
        assert closed["final_angle_sd_rad"] < open_["final_angle_sd_rad"]
        assert open_["control_sd_mean_nm"] < 1e-12 and closed["control_sd_mean_nm"] > 0.05
        ratios.append(closed["final_angle_sd_rad"] / open_["final_angle_sd_rad"])
    assert np.mean(ratios) < 0.7


def test_objective_spread_across_noise_seeds_shrinks_with_the_number_of_episodes():
    """Figure 40's convergence at sigma = 0.1 rad/s^2: the SD of the optimal objective over noise
    seeds falls at least twofold from 2 to 32 episodes and the means agree within 1 %."""
    rows = convergence_table(episodes=(2, 32), seeds=range(4), sigma=0.1, levels=())
    few, many = rows
    assert few["successes"] == many["successes"] == 4
    assert many["objective_sd_nm2"] < 0.5 * few["objective_sd_nm2"]
    assert abs(few["change_vs_largest_percent"]) < 1.0 and many["change_vs_largest_percent"] == 0.0


@pytest.fixture(scope="module")
def muscle_chain(tmp_path_factory):
    root = tmp_path_factory.mktemp("muscle")
    chain = noise_continuation(solve_muscle_pendulum, {**MUSCLE, "weight": 1000.0}, [0.3, 1.0], 0, root / "w1000")
    strong = solve_muscle_pendulum({**MUSCLE, "weight": 50000.0, "sigma": 1.0}, 0, chain[2][2])
    assert all(r.success for _, r, _ in chain) and strong.success
    return {s: r.outcomes for s, r, _ in chain}, strong.outcomes


def test_no_open_loop_input_without_noise(muscle_chain):
    det = muscle_chain[0][0.0]
    assert max(det["u0_muscle1"], det["u0_muscle2"]) < 5e-3  # zero to IPOPT's barrier tolerance
    assert det["angle_sd_deg"] == pytest.approx(0.0, abs=1e-9)


def test_cocontraction_appears_with_noise_and_grows_with_sigma_and_weight(muscle_chain):
    chain, strong = muscle_chain
    low, high = chain[0.3], chain[1.0]
    assert low["cocontraction_u0"] > 10 * chain[0.0]["u0_muscle1"]
    assert high["cocontraction_u0"] > 2 * low["cocontraction_u0"]
    assert strong["cocontraction_u0"] > 1.1 * high["cocontraction_u0"]
    for out in (low, high, strong):
        assert out["cocontraction_index"] > 0.9  # both muscles get (nearly) the same input
        assert out["rate_sign_fraction"] == 0.0
        assert out["closed_loop_max_real_eig_per_s"] < 0
    assert strong["angle_sd_deg"] < high["angle_sd_deg"]


def test_muscle_residual_derivatives_match_central_differences():
    f = muscle_dynamics()
    rng = np.random.default_rng(1)
    x = np.array([1.6, 0.3, 0.3, 0.2, 0.98, 1.01])
    xd, u, e = np.r_[0.3, -1.0, 2.0, -1.0, 0.2, -0.3], np.array([0.4, 0.1]), np.array([0.5])
    xs, xds = ca.SX.sym("x", 6), ca.SX.sym("xd", 6)
    jac = ca.Function("j", [xs, xds], [ca.jacobian(f(xs, xds, u, e), ca.vertcat(xs, xds))])
    J = np.asarray(jac(x, xd))
    step = 1e-7
    for _ in range(3):
        d = rng.normal(size=12)
        hi = np.asarray(f(x + step * d[:6], xd + step * d[6:], u, e)).ravel()
        lo = np.asarray(f(x - step * d[:6], xd - step * d[6:], u, e)).ravel()
        assert J @ d == pytest.approx((hi - lo) / (2 * step), rel=1e-5, abs=1e-5)


def test_the_stochastic_benchmark_is_registered():
    assert "stochastic" in BENCHMARKS and callable(BENCHMARKS["stochastic"])
