"""solver.mu_init, bound_push, bound_frac (warm starts) and mu_strategy: passed to IPOPT only when set, part of the
NLP structure, checked in the study options."""

import pytest

from gaitstudy.model import Gait2D, default_parameters
from gaitstudy.ocp.problem import GaitProblem, SolverSettings
from gaitstudy.ocp.structure import structure_of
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
