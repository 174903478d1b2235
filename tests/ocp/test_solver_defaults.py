"""The measured IPOPT defaults that differ from IPOPT's own: MUMPS's permuting scaling off (the faster
factorisation), its more rigorous iterative scaling (fewer iterations), no second-order corrections
(full Newton steps near a solution) and MUMPS's working space at 100 % beyond its estimate.  Each is
passed to IPOPT, part of the NLP structure and checked in the study options; the first three, which
change the iterates, are set in both solver presets (so job ids change with them), the working space,
which leaves them bit for bit the same, is not."""

from importlib import resources

import pytest
import yaml

from gaitstudy.model import Gait2D, default_parameters
from gaitstudy.ocp.problem import GaitProblem, SolverSettings
from gaitstudy.ocp.solve import solve_gait
from gaitstudy.ocp.structure import structure_of
from gaitstudy.tasks.base import TaskError
from gaitstudy.tasks.gait import prepare

# option, our default, IPOPT's default, a value the study options refuse
ITERATE_CHANGING = [("mumps_permuting_scaling", 0, 7, 8), ("mumps_scaling", 8, 77, 5), ("max_soc", 0, 4, -1)]
OPTIONS = ITERATE_CHANGING + [("mumps_mem_percent", 100, 1000, -1)]


@pytest.mark.parametrize("name, ours, ipopts, _", OPTIONS)
def test_default_reaches_ipopt(name, ours, ipopts, _):
    assert SolverSettings().ipopt_options()[f"ipopt.{name}"] == ours
    assert SolverSettings(**{name: ipopts}).ipopt_options()[f"ipopt.{name}"] == ipopts


@pytest.mark.parametrize("name, ours, ipopts, refused", OPTIONS)
def test_option_is_a_study_option_and_changes_the_structure(name, ours, ipopts, refused):
    assert getattr(prepare({"solver": {name: ipopts}}, None).problem.solver, name) == ipopts
    model = Gait2D(default_parameters())
    ours_structure = structure_of(model, GaitProblem(nodes=6))
    ipopts_structure = structure_of(model, GaitProblem(nodes=6, solver=SolverSettings(**{name: ipopts})))
    assert ours_structure.digest != ipopts_structure.digest
    with pytest.raises(TaskError, match=name):
        prepare({"solver": {name: refused}}, None)


@pytest.mark.parametrize("preset", ["default", "coarse"])
@pytest.mark.parametrize("name, ours, _, __", ITERATE_CHANGING)
def test_solver_presets_name_the_option(preset, name, ours, _, __):
    """A preset spells it out, so that a job id changes with it (ids hash the resolved options)."""
    text = resources.files("gaitstudy").joinpath(f"configs/solver/{preset}.yaml").read_text()
    assert yaml.safe_load(text)[name] == ours


def test_mumps_working_space_leaves_the_iterates_unchanged():
    model = Gait2D(default_parameters())
    runs = [solve_gait(model, GaitProblem(nodes=16, solver=SolverSettings(mumps_mem_percent=percent)), guess="winter")
            for percent in (100, 1000)]
    assert runs[0].success and runs[0].iterations == runs[1].iterations
    assert (runs[0].X == runs[1].X).all() and (runs[0].U == runs[1].U).all() and runs[0].T == runs[1].T


def test_mumps_scaling_reaches_mumps():
    """MUMPS's scaling changes the pivots, so the path, not the optimum (16 points: 274 against 325
    iterations with IPOPT's automatic choice)."""
    model = Gait2D(default_parameters())
    runs = [solve_gait(model, GaitProblem(nodes=16, solver=SolverSettings(mumps_scaling=scaling)), guess="winter")
            for scaling in (8, 77)]
    assert runs[0].success and runs[1].success
    assert runs[0].iterations != runs[1].iterations
    assert abs(runs[0].objective - runs[1].objective) < 1e-8 * runs[1].objective
