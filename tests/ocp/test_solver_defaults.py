"""The measured IPOPT defaults that differ from IPOPT's own: MUMPS's permuting scaling off (the faster
factorisation) and no second-order corrections (full Newton steps near a solution).  Each is passed to
IPOPT, part of the NLP structure, checked in the study options and set in both solver presets."""

from importlib import resources

import pytest
import yaml

from gaitstudy.model import Gait2D, default_parameters
from gaitstudy.ocp.problem import GaitProblem, SolverSettings
from gaitstudy.ocp.structure import structure_of
from gaitstudy.tasks.base import TaskError
from gaitstudy.tasks.gait import prepare

# option, our default, IPOPT's default, a value the study options refuse
OPTIONS = [("mumps_permuting_scaling", 0, 7, 8), ("max_soc", 0, 4, -1)]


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
@pytest.mark.parametrize("name, ours, _, __", OPTIONS)
def test_solver_presets_name_the_option(preset, name, ours, _, __):
    """A preset spells it out, so that a job id changes with it (ids hash the resolved options)."""
    text = resources.files("gaitstudy").joinpath(f"configs/solver/{preset}.yaml").read_text()
    assert yaml.safe_load(text)[name] == ours
