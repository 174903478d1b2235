"""The noisy_gait task through `gaitstudy run` and `gaitstudy report`: a chained amplitude sweep of a
small torque-driven series, its noise sample, its warm start, its file, its figures; bad options."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from gaitstudy.cli import app
from gaitstudy.ocp.stochastic import sample_noise
from gaitstudy.tasks import task_module
from gaitstudy.tasks.options import OptionsError

STUDY = """\
# tiny noisy gait
name: tiny_noisy
description: two half cycles of 12 points, 0 then 3 N m
task: noisy_gait
options:
  model: {actuation: torques}
  problem: {nodes: 12, cycle: half, weights: {tracking: 1.0, effort: 0.001}}
  solver: {preset: coarse}
  start: {guess: reference, speeds: []}
  noise: {cycles: 2, seed: 7, joints: [hip_r, knee_l]}
factors:
  - name: amplitude
    path: noise.amplitude_nm
    values: [0.0, 3.0]
    chain: true
"""


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    root = tmp_path_factory.mktemp("noisy")
    path = root / "tiny_noisy.yaml"
    path.write_text(STUDY)
    result = CliRunner().invoke(app, ["run", str(path), "--out", str(root / "out")])
    assert result.exit_code == 0, result.output
    return root / "out" / "tiny_noisy"


def _jobs(folder):
    jobs = {}
    for job in (folder / "jobs").iterdir():
        spec = json.loads((job / "spec.json").read_text())
        jobs[spec["options"]["noise"]["amplitude_nm"]] = (spec, json.loads((job / "summary.json").read_text()), job)
    return jobs


def test_the_sweep_solves_and_chains(study):
    jobs = _jobs(study)
    assert sorted(jobs) == [0.0, 3.0]
    for spec, summary, _ in jobs.values():
        assert summary["success"], summary["status"]
    spec3, summary3, job3 = jobs[3.0]
    assert spec3["guess"] == jobs[0.0][2].name
    assert summary3["attempts"][-1]["detail"][-1]["start"] == "trajectory of the guess job"
    assert jobs[0.0][1]["outcomes"]["gain_p"] == 0.0  # no noise: gains held at zero
    assert summary3["outcomes"]["noise_rms_nm"] > 0


def test_the_file_holds_the_scaled_noise_sample_and_the_curves(study):
    _, _, job = _jobs(study)[3.0]
    with np.load(job / "trajectory.npz") as data:
        header = json.loads(str(data["header"]))
        noise = data["noise"]
        assert noise == pytest.approx(3.0 * sample_noise(7, 1, 24, 2, "uniform")[0].T)
        assert np.abs(noise).max() <= 3.0
        assert data["X"].shape == (18, 24) and data["U0"].shape == (6, 12) and data["durations"].shape == (2,)
        assert data["curve_heel_height_m"].shape == (2, 1, 1, 101)
        assert data["curve_joint_angles"].shape == (2, 1, 3, 101)
    assert header["noise_seed"] == 7 and header["noise_joints"] == ["hip_r", "knee_l"]


def test_the_report_draws_the_walk_figures(study):
    result = CliRunner().invoke(app, ["report", str(study)])
    assert result.exit_code == 0, result.output
    figures = study / "report" / "figures"
    assert (figures / "foot_clearance.png").stat().st_size > 0
    assert (figures / "walk_curves.png").stat().st_size > 0
    assert not (figures / "thigh_excitations.png").exists()  # torque-driven: no muscles
    report = (study / "report" / "report.md").read_text()
    assert "no muscle-driven walks" in report
    assert "the jobs walk one number of cycles" in report  # no figure 45 from one N_s
    assert not (figures / "cycle_convergence.png").exists()


@pytest.mark.parametrize("options, field", [
    ({"noise": {"cycles": 0}}, "options.noise.cycles"),
    ({"problem": {"scheme": "midpoint"}}, "options.problem.scheme"),
    ({"problem": {"weights": {"metabolic": 1.0}}}, "options.problem.weights.metabolic"),
    ({"noise": {"joints": ["hip_r", "hip_r"]}}, "options.noise.joints"),
    ({"noise": {"cycles": 50}, "problem": {"nodes": 60}}, "options.noise.cycles"),
])
def test_bad_options_name_the_field(options, field):
    with pytest.raises(OptionsError, match=field.replace(".", r"\.")):
        task_module("noisy_gait").validate(options)


def test_warm_start_settings_reach_the_series_solve_only():
    """With solver.mu_init / bound_push / bound_frac set, the deterministic start chain (here from
    the reference gait) is solved exactly as without them; the series solve uses them."""
    options = {"model": {"actuation": "torques"},
               "problem": {"nodes": 12, "cycle": "half", "weights": {"tracking": 1.0, "effort": 0.001}},
               "solver": {"tol": 1e-3, "constraint_tol": 1e-3},
               "start": {"guess": "reference", "speeds": []}, "noise": {"cycles": 2, "amplitude_nm": 0.0}}
    warm = {**options, "solver": {**options["solver"], "mu_init": 1e-4, "bound_push": 1e-8, "bound_frac": 1e-8}}
    task = task_module("noisy_gait")
    cold, hot = task.solve(options, 0, None), task.solve(warm, 0, None)
    assert cold.success and hot.success
    chain = [a["deterministic_interval"] for a in (cold.attempts[0], hot.attempts[0])]
    assert [c["iterations"] for c in chain[0]] == [c["iterations"] for c in chain[1]]
    assert hot.solver["ipopt_options"]["ipopt.mu_init"] == 1e-4


def test_the_deterministic_start_chain_takes_the_coarse_stage():
    """start.coarse_nodes reaches the noisy task's deterministic chain (half cycle: 6 -> 12 points),
    and the series is solved from the chain's last, fine-mesh solution."""
    options = {"model": {"actuation": "torques"},
               "problem": {"nodes": 12, "cycle": "half", "weights": {"tracking": 1.0, "effort": 0.001}},
               "solver": {"tol": 1e-3, "constraint_tol": 1e-3},
               "start": {"guess": "winter", "speeds": [], "coarse_nodes": 6}, "noise": {"cycles": 2, "amplitude_nm": 0.0}}
    result = task_module("noisy_gait").solve(options, 0, None)
    chain = result.attempts[0]["deterministic_interval"]
    assert [c["nodes"] for c in chain] == [6, 12]
    assert all(c["status"] == "Solve_Succeeded" for c in chain)
    assert result.success
