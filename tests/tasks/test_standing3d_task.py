"""The standing3d task: its options model (bounds, sign-convention docs, alignment only with a
prosthesis), the example study through the real command line, and one real 3D standing solve (TTA with
10 deg abduction) with its outcomes, trajectory file and a warm start from that file.  The bad-value
study files are in the corpus of tests/study/bad (options_standing3d_*.yaml, run by
tests/study/test_bad_studies.py through the command line)."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from gaitstudy.tasks import TASKS, TaskError, task_module
from gaitstudy.tasks.options import OptionsError, parse
from gaitstudy.tasks.options.standing3d import AlignmentOptions, Standing3DOptions

ROOT = Path(__file__).resolve().parents[2]
STUDY = ROOT / "studies" / "standing_3d.yaml"
BAD = ROOT / "tests" / "study" / "bad"


def issue_paths(options) -> list[str]:
    with pytest.raises(OptionsError) as info:
        parse(Standing3DOptions, options)
    return [".".join(["options", *map(str, loc)]) for loc, _ in info.value.issues]


# ------------------------------------------------------------------------------ options
def test_defaults_and_alignment_blocks():
    opts = parse(Standing3DOptions, {})
    assert opts.model.side is None and opts.model.alignment.blocks() == dict.fromkeys(opts.model.alignment.blocks(), 0.0)
    assert parse(Standing3DOptions, {"model": {"alignment": {"flexion_deg": 0}}}).model.side is None  # a zero is none
    assert opts.subject.height_m == pytest.approx(1.779, abs=1e-3)
    opts = parse(Standing3DOptions, {"model": {"prosthesis": "right", "alignment": {
        "flexion_deg": -10, "abduction_deg": 20, "rotation_deg": 5, "anterior_mm": 30, "lateral_mm": -20}}})
    assert opts.model.side == "r"
    assert opts.model.alignment.blocks() == pytest.approx({
        "alignment_flexion": math.radians(-10), "alignment_abduction": math.radians(20),
        "alignment_rotation": math.radians(5), "alignment_ap": 0.030, "alignment_ml": -0.020})


def test_alignment_fields_state_their_sign_and_bound():
    for name, field in AlignmentOptions.model_fields.items():
        assert "(+)" in field.description and "(-)" in field.description, name
        assert ("+-20" if name.endswith("_deg") else "+-30") in field.description, name


@pytest.mark.parametrize("options, field", [
    ({"model": {"prosthesis": "right", "alignment": {"abduction_deg": 20.5}}}, "options.model.alignment.abduction_deg"),
    ({"model": {"prosthesis": "right", "alignment": {"lateral_mm": -31}}}, "options.model.alignment.lateral_mm"),
    ({"model": {"prosthesis": "right", "alignment": {"varus_deg": 5}}}, "options.model.alignment.varus_deg"),
    ({"model": {"alignment": {"flexion_deg": 5}}}, "options.model.alignment.flexion_deg"),
    ({"model": {"prosthesis": "none", "alignment": {"lateral_mm": -20}}}, "options.model.alignment.lateral_mm"),
    ({"model": {"prosthesis": None}}, "options.model.prosthesis"),
    ({"model": {"prosthesis": "right", "alignment": {"rotation_deg": True}}}, "options.model.alignment.rotation_deg"),
    ({"subject": {"mass_kg": "75"}}, "options.subject.mass_kg"),
    ({"subject": {"mass_kg": 300}}, "options.subject.mass_kg"),
    ({"solver": {"max_iter": 10.0}}, "options.solver.max_iter"),
    ({"start": {"guess": "winter"}}, "options.start.guess"),
])
def test_bad_options_name_the_field(options, field):
    assert issue_paths(options) == [field]


def test_solve_refuses_bad_options_and_a_virtual_subject():
    task = task_module("standing3d")
    assert TASKS["standing3d"].subjects is False
    with pytest.raises(TaskError, match="options.model.alignment"):
        task.solve({"model": {"alignment": {"flexion_deg": 5}}}, 0, None)
    with pytest.raises(TaskError, match="subject"):
        task.validate({}, {"height_m": 1.8})


# ------------------------------------------------------------------------------ the study, through the CLI
def test_the_study_validates_with_36_jobs(tmp_path):
    out = subprocess.run([sys.executable, "-m", "gaitstudy", "validate", str(STUDY), "--out", str(tmp_path)],
                         capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "valid; 36 jobs in 36 conditions" in out.stdout
    for label in ("S1/TTA/REF", "S1/ABLE", "S2/TTA/MTR2", "S2/TTA/INR2"):
        assert label in out.stdout
    assert not any(tmp_path.iterdir())


def test_bad_standing3d_studies_are_in_the_corpus():
    names = {p.stem for p in BAD.glob("options_standing3d_*.yaml")}
    assert {"options_standing3d_alignment_out_of_bounds", "options_standing3d_alignment_unknown_name",
            "options_standing3d_alignment_without_prosthesis", "options_standing3d_alignment_string"} <= names


@pytest.mark.parametrize("name, line, field", [
    ("options_standing3d_alignment_out_of_bounds", 13, "options.model.alignment.abduction_deg"),
    ("options_standing3d_alignment_without_prosthesis", 11, "options.model.alignment.flexion_deg"),
])
def test_validate_refuses_with_exit_2_naming_file_line_and_field(name, line, field, tmp_path):
    path = BAD / f"{name}.yaml"
    out = subprocess.run([sys.executable, "-m", "gaitstudy", "validate", str(path), "--out", str(tmp_path)],
                         capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert out.returncode == 2
    assert f"{path}:{line}: {field}" in out.stderr and "Traceback" not in out.stderr


# ------------------------------------------------------------------------------ one real solve
TTA_ABD2 = {"model": {"prosthesis": "right", "alignment": {"abduction_deg": 10}},
            "subject": {"mass_kg": 75, "bmi_kg_per_m2": 23}}


@pytest.fixture(scope="module")
def tta_abd2():
    return task_module("standing3d").solve(TTA_ABD2, 0, None)


def test_tta_with_10_deg_abduction_stands(tta_abd2):
    r = tta_abd2
    assert r.success, (r.status, r.attempts)
    assert r.status == "Solve_Succeeded"
    assert r.iterations > 0 and r.wall_time_s > 0 and r.objective > 0
    o = r.outcomes
    assert abs(o["grf_vertical_total_bw"] - 1.0) < 1e-3
    assert o["grf_vertical_right_bw"] + o["grf_vertical_left_bw"] == pytest.approx(o["grf_vertical_total_bw"])
    assert 0.2 < o["grf_vertical_right_share"] < 0.8
    assert 0.8 < o["pelvis_height_m"] < 1.2 and 0.8 < o["com_height_m"] < 1.3
    assert o["residual_max"] < 1e-6 and o["equilibrium_residual_max_bw"] < 1e-8
    assert o["height_m"] == pytest.approx(math.sqrt(75 / 23))
    for side in "rl":
        for name in ("hip_flexion", "hip_adduction", "hip_rotation", "knee_angle", "ankle_angle"):
            assert abs(o[f"{name}_{side}_deg"]) < 45, name
    assert abs(o["trunk_lean_sagittal_deg"]) < 30 and abs(o["trunk_lean_frontal_deg"]) < 30
    assert all(isinstance(v, float) and math.isfinite(v) for v in o.values())
    assert o["sum_activation_squared"] == pytest.approx(r.terms["sum_activation_squared"])


def test_trajectory_file_and_warm_start_from_it(tta_abd2, tmp_path):
    path = tta_abd2.save(tmp_path / "trajectory.npz")
    with np.load(path) as data:
        header = json.loads(str(data["header"]))
        assert data["x"].shape == (len(header["state_names"]),)
        assert data["u"].shape == (len(header["control_names"]),)
        assert header["prosthesis_side"] == "r" and header["alignment"]["abduction_deg"] == 10
    warm = task_module("standing3d").solve({**TTA_ABD2, "start": {"keep": "first"}}, 0, path)
    assert warm.success and [a["start"] for a in warm.attempts] == ["posture of the guess job"]
    # standing has neighbouring local optima (IPOPT's interior push moves the start off its bounds):
    # the warm start ends at the same or a slightly lower sum a^2, and stands as well
    assert warm.objective <= tta_abd2.objective * (1 + 1e-6)
    assert abs(warm.outcomes["grf_vertical_total_bw"] - 1.0) < 1e-3
    assert warm.outcomes["grf_vertical_right_bw"] == pytest.approx(tta_abd2.outcomes["grf_vertical_right_bw"],
                                                                   abs=0.02)
