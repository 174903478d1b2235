"""`gaitstudy stand --model gait3d` through typer's CliRunner: exit codes 0 / 1 / 2 and the printed
standing summary (total vertical GRF 1.000 BW)."""

import pytest
from typer.testing import CliRunner

from gaitstudy.cli import app

runner = CliRunner()


def test_stand_gait3d_able_bodied():
    result = runner.invoke(app, ["stand", "--model", "gait3d"])
    assert result.exit_code == 0, result.output
    assert "Solve_Succeeded" in result.output
    assert "total 1.000 BW" in result.output
    for label in ("pelvis height", "hip flexion", "hip adduction", "hip rotation", "knee", "ankle",
                  "subtalar", "mtp"):
        assert label in result.output


def test_stand_gait3d_tta_with_alignment():
    result = runner.invoke(app, ["stand", "--model", "gait3d", "--prosthesis", "right",
                                 "--alignment", "abduction=10"])
    assert result.exit_code == 0, result.output
    assert "prosthesis right (abduction +10 deg)" in result.output
    assert "total 1.000 BW" in result.output


def test_stand_gait3d_virtual_subject():
    result = runner.invoke(app, ["stand", "--model", "gait3d", "--mass", "90", "--bmi", "26"])
    assert result.exit_code == 0, result.output
    assert "90.0 kg, BMI 26.00" in result.output
    assert "total 1.000 BW" in result.output


def test_stand_gait3d_failed_solve_exits_1():
    result = runner.invoke(app, ["stand", "--model", "gait3d", "--max-iter", "2"])
    assert result.exit_code == 1, result.output
    assert "Maximum_Iterations_Exceeded" in result.output


@pytest.mark.parametrize("args, named", [
    (["--prosthesis", "right", "--alignment", "abduct=10"], "--alignment 'abduct=10'"),
    (["--prosthesis", "right", "--alignment", "abduction=ten"], "not a number"),
    (["--prosthesis", "right", "--alignment", "flexion=45"], "+-20 deg"),
    (["--prosthesis", "right", "--alignment", "lateral"], "NAME=VALUE"),
    (["--alignment", "abduction=10"], "needs --prosthesis"),
    (["--prosthesis", "middle"], "--prosthesis 'middle'"),
    (["--mass", "5"], "--mass 5"),
    (["--bmi", "100"], "--bmi 100"),
    (["--bmi", "22", "--height", "1.7"], "--height and --bmi"),
    (["--actuation", "torques"], "--actuation"),
])
def test_stand_gait3d_bad_input_exits_2(args, named):
    result = runner.invoke(app, ["stand", "--model", "gait3d", *args])
    assert result.exit_code == 2, result.output
    assert named in result.output


def test_stand_bad_model_and_planar_only_options_exit_2():
    result = runner.invoke(app, ["stand", "--model", "opensim"])
    assert result.exit_code == 2 and "--model 'opensim'" in result.output
    result = runner.invoke(app, ["stand", "--bmi", "22"])
    assert result.exit_code == 2 and "--bmi: only with --model gait3d" in result.output
