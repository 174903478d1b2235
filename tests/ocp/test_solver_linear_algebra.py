"""solver.mumps_permuting_scaling: off by default (the measured faster factorisation), passed to IPOPT,
part of the NLP structure, checked in the study options and set in both solver presets."""

from importlib import resources

import pytest
import yaml

from gaitstudy.model import Gait2D, default_parameters
from gaitstudy.ocp.problem import GaitProblem, SolverSettings
from gaitstudy.ocp.structure import structure_of
from gaitstudy.tasks.base import TaskError
from gaitstudy.tasks.gait import prepare


def test_permuting_scaling_is_off_by_default_and_reaches_ipopt():
    assert SolverSettings().ipopt_options()["ipopt.mumps_permuting_scaling"] == 0
    assert SolverSettings(mumps_permuting_scaling=7).ipopt_options()["ipopt.mumps_permuting_scaling"] == 7


def test_permuting_scaling_is_a_study_option_and_changes_the_structure():
    assert prepare({"solver": {"mumps_permuting_scaling": 7}}, None).problem.solver.mumps_permuting_scaling == 7
    model = Gait2D(default_parameters())
    off = structure_of(model, GaitProblem(nodes=6))
    automatic = structure_of(model, GaitProblem(nodes=6, solver=SolverSettings(mumps_permuting_scaling=7)))
    assert off.digest != automatic.digest
    with pytest.raises(TaskError, match="mumps_permuting_scaling"):
        prepare({"solver": {"mumps_permuting_scaling": 8}}, None)


@pytest.mark.parametrize("preset", ["default", "coarse"])
def test_solver_presets_name_the_permuting_scaling(preset):
    """A preset spells it out, so that a job id changes with it (ids hash the resolved options)."""
    text = resources.files("gaitstudy").joinpath(f"configs/solver/{preset}.yaml").read_text()
    assert yaml.safe_load(text)["mumps_permuting_scaling"] == 0
