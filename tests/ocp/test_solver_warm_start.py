"""solver.mu_init, bound_push, bound_frac (warm starts) and mu_strategy: passed to IPOPT only when set, part of the
NLP structure, checked in the study options; filled in for a start at a solution (ocp.continuation)."""

import pytest

from gaitstudy.model import Gait2D, default_parameters
from gaitstudy.ocp.continuation import speed_continuation, starts_at_solution
from gaitstudy.ocp.problem import WARM_START, GaitProblem, SolverSettings
from gaitstudy.ocp.structure import structure_of
from gaitstudy.tasks import gait
from gaitstudy.tasks.base import TaskError
from gaitstudy.tasks.gait import prepare


def test_warm_start_options_reach_ipopt_only_when_set():
    default = SolverSettings().ipopt_options()
    assert not {"ipopt.mu_init", "ipopt.bound_push", "ipopt.bound_frac"} & set(default)
    warm = SolverSettings(mu_init=1e-4, bound_push=1e-8, bound_frac=1e-7).ipopt_options()
    assert (warm["ipopt.mu_init"], warm["ipopt.bound_push"], warm["ipopt.bound_frac"]) == (1e-4, 1e-8, 1e-7)


def test_mu_init_is_a_solver_option_of_the_study_and_changes_the_structure():
    job = prepare({"solver": {"mu_init": 0.001}}, None)
    assert job.problem.solver.mu_init == 0.001
    model = Gait2D(default_parameters())
    plain = structure_of(model, GaitProblem(nodes=6))
    small = structure_of(model, GaitProblem(nodes=6, solver=SolverSettings(mu_init=1e-3)))
    assert plain.digest != small.digest
    with pytest.raises(TaskError, match="mu_init"):
        prepare({"solver": {"mu_init": 0}}, None)
    with pytest.raises(TaskError, match="bound_frac"):
        prepare({"solver": {"bound_frac": 0.7}}, None)


def test_mu_strategy_reaches_ipopt_only_when_set_and_changes_the_structure():
    assert "ipopt.mu_strategy" not in SolverSettings().ipopt_options()
    assert SolverSettings(mu_strategy="adaptive").ipopt_options()["ipopt.mu_strategy"] == "adaptive"
    job = prepare({"solver": {"mu_strategy": "adaptive"}}, None)
    assert job.problem.solver.mu_strategy == "adaptive"
    model = Gait2D(default_parameters())
    plain = structure_of(model, GaitProblem(nodes=6))
    adaptive = structure_of(model, GaitProblem(nodes=6, solver=SolverSettings(mu_strategy="adaptive")))
    assert plain.digest != adaptive.digest
    with pytest.raises(TaskError, match="mu_strategy"):
        prepare({"solver": {"mu_strategy": "probing"}}, None)


@pytest.mark.parametrize("guess, expected", [("reference", True), (object(), True), ("standing", False),
                                             ("winter", False), ("random", False), ("random_gait", False)])
def test_the_reference_and_trajectories_are_starts_at_a_solution(guess, expected):
    assert starts_at_solution(guess) is expected


def test_a_start_at_a_solution_is_warm_and_the_chain_steps_after_it_are_not(torque_model):
    """From the reference, the first solve of a speed continuation has WARM_START for the fields the
    problem leaves unset (its own mu_init stays), the next step IPOPT's defaults; from standing no step
    is warm."""
    problem = GaitProblem(nodes=8, cycle="half", weights={"tracking": 1.0, "effort": 0.001},
                          solver=SolverSettings(tol=1e-3, constraint_tol=1e-3, mu_init=1e-3))
    chain = speed_continuation(torque_model, problem, (1.0,), guess="reference")
    assert [s.success for s in chain] == [True, True], [s.status for s in chain]
    first, second = (s.problem["solver"] for s in chain)
    assert (first["mu_init"], first["bound_push"], first["bound_frac"]) == (1e-3, WARM_START["bound_push"],
                                                                           WARM_START["bound_frac"])
    assert (second["mu_init"], second["bound_push"], second["bound_frac"]) == (1e-3, None, None)
    cold = speed_continuation(torque_model, problem, (), guess="standing")[0].problem["solver"]
    assert (cold["bound_push"], cold["bound_frac"]) == (None, None)


def test_a_gait_job_started_from_its_guess_job_is_warm_unless_the_study_sets_the_fields(torque_model, tmp_path):
    options = {"model": {"actuation": "torques"},
               "problem": {"nodes": 8, "cycle": "half", "weights": {"tracking": 1.0, "effort": 0.001}},
               "solver": {"tol": 1e-3, "constraint_tol": 1e-3}, "start": {"guess": "reference", "speeds": []}}
    first = gait.solve(options, 0, None)
    assert first.success, first.status
    assert "ipopt.bound_push" in first.solver["ipopt_options"]  # from the reference: warm as well
    path = tmp_path / "trajectory.npz"
    first.save(path)
    warm = gait.solve(options, 0, path).solver["ipopt_options"]
    assert (warm["ipopt.mu_init"], warm["ipopt.bound_push"], warm["ipopt.bound_frac"]) == (1e-6, 1e-8, 1e-8)
    own = {**options, "solver": {**options["solver"], "mu_init": 0.01, "bound_frac": 0.2}}
    chosen = gait.solve(own, 0, path).solver["ipopt_options"]
    assert (chosen["ipopt.mu_init"], chosen["ipopt.bound_push"], chosen["ipopt.bound_frac"]) == (0.01, 1e-8, 0.2)
