"""The coarse-mesh first stage of a cold start (ocp.continuation, StartOptions.coarse_nodes)."""

import pytest
import yaml

from gaitstudy.model import Gait2D, default_parameters
from gaitstudy.ocp.continuation import COARSE_TOL, coarse_nodes, mesh_stages, warm_settings
from gaitstudy.ocp.problem import WARM_START, GaitProblem, SolverSettings
from gaitstudy.tasks import gait
from gaitstudy.tasks.options import parse
from gaitstudy.tasks.options.gait import GaitOptions


@pytest.mark.parametrize("guess, nodes, cycle, expected", [
    ("standing", 60, "full", 10), ("winter", 30, "full", 10), ("winter", 29, "full", None),
    ("standing", 30, "half", 5), ("standing", 14, "half", None),
    ("reference", 60, "full", None), ("random", 60, "full", None), ("random_gait", 60, "full", None)])
def test_auto_is_ten_points_per_cycle_for_a_muscle_driven_cold_start(able_model, guess, nodes, cycle, expected):
    assert coarse_nodes(able_model, GaitProblem(nodes=nodes, cycle=cycle), guess) == expected


def test_auto_leaves_the_torque_driven_model_problems_without_tracking_and_solutions_alone(able_model,
                                                                                          torque_model):
    problem = GaitProblem(nodes=60)
    assert coarse_nodes(torque_model, problem, "standing") is None
    untracked = GaitProblem(nodes=60, weights={"effort": 10.0, "regularisation": 1e-4})
    assert coarse_nodes(able_model, untracked, "standing") is None
    assert coarse_nodes(able_model, untracked, "standing", 20) == 20
    assert coarse_nodes(able_model, problem, object()) is None  # a trajectory or solution
    assert coarse_nodes(torque_model, problem, "standing", 12) == 12
    assert coarse_nodes(able_model, problem, "standing", "off") is None


def test_the_fine_step_gets_the_warm_start_settings_the_problem_leaves_unset():
    problem = GaitProblem(solver=SolverSettings(mu_init=1e-3))
    solver = warm_settings(problem, mu_init=COARSE_TOL).solver
    assert solver.mu_init == 1e-3
    assert (solver.bound_push, solver.bound_frac) == (WARM_START["bound_push"], WARM_START["bound_frac"])


def test_the_coarse_stage_stops_at_coarse_tol_and_the_fine_stage_starts_its_barrier_there():
    tight = GaitProblem(nodes=60, solver=SolverSettings(tol=1e-8))
    coarse, fine = mesh_stages(tight, 10)
    assert (coarse.nodes, coarse.solver.tol) == (10, COARSE_TOL)
    assert (fine.nodes, fine.solver.tol, fine.solver.mu_init) == (60, 1e-8, COARSE_TOL)
    assert fine.solver.bound_push == WARM_START["bound_push"]
    loose = GaitProblem(nodes=60, solver=SolverSettings(tol=1e-3))
    coarse, fine = mesh_stages(loose, 10)
    assert (coarse.solver.tol, fine.solver.mu_init) == (1e-3, 1e-3)
    assert mesh_stages(tight, None) == (tight, None)


def test_a_cold_start_solves_on_the_coarse_mesh_then_on_the_problem_mesh():
    options = {"solver": {"tol": 1e-3, "constraint_tol": 1e-3}, "problem": {"nodes": 24},
               "start": {"guess": "winter", "speeds": [1.0], "coarse_nodes": 8}}
    job = gait.prepare(options, None)
    model = Gait2D(job.params)
    chain, start = gait.start_chain(model, job.problem, job.guess, job.speeds, 0, False, job.coarse_nodes)
    assert [(s.nodes, s.speed_m_per_s) for s in chain] == [(8, 1.0), (8, 1.325), (24, 1.325)]
    assert all(s.success for s in chain), [s.status for s in chain]
    assert chain[-1].problem["solver"]["mu_init"] == 1e-3  # where the coarse stage stopped (its tol)
    assert chain[0].problem["solver"]["mu_init"] is None
    assert start == "winter -> 1 m/s (8 points) -> 1.325 m/s (8 points) -> 24 points"
    # the fine step starts at the coarse solution: far fewer iterations than the coarse cold start
    assert chain[-1].iterations < chain[0].iterations


@pytest.mark.parametrize("text, expected", [("coarse_nodes: off", "off"), ("coarse_nodes: 'off'", "off"),
                                            ("coarse_nodes: 12", 12), ("{}", "auto")])
def test_coarse_nodes_in_a_study_file(text, expected):
    """YAML reads an unquoted off as false: it means off too."""
    start = parse(GaitOptions, {"start": yaml.safe_load(text)}).start
    assert start.coarse_nodes == expected
