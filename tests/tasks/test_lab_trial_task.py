"""The lab_trial task through `gaitstudy run` and `gaitstudy validate` on a data folder made here.

Three cycles of the round-trip simulation (tests/lab/fixtures/round_trip_gait.npz, 1.80 m / 75 kg,
1.3 m/s) walked on the synthetic split-belt treadmill (gaitstudy.lab.synthetic, 1 mm marker and 2 N
force noise) and written as C3D, with gas-exchange CSVs of constant values (a 6-minute walk and a
3-minute rest), and a study file whose data_folder is relative to it (../data).  Measured: the run
takes ~11 s (423 iterations), 3 cycles used (1 right, 2 left).  Bad files are refused by
`gaitstudy validate` (exit 2) naming the study-file line, the option, the data file, the trial and the
field; a knee marker missing for the whole trial passes validation (the file reads) and fails the job
('lab data: ...', exit 1).
"""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from gaitstudy.cli import app
from gaitstudy.lab.c3d import write_c3d
from gaitstudy.lab.records import MarkerData
from gaitstudy.lab.synthetic import PLATE_OF_SIDE, CycleTrajectory, marker_names, synthesize_trial
from gaitstudy.metabolics import MODELS
from gaitstudy.model.gait2d import Gait2D
from gaitstudy.model.parameters import ModelParameters
from gaitstudy.model.scaling import scale_body

FIXTURE = Path(__file__).parents[1] / "lab" / "fixtures" / "round_trip_gait.npz"
#: Constant gas exchange of the walk and the rest: (VO2 mL/min/kg, RER, duration s).
WALK_GAS, REST_GAS = (14.0, 0.88, 360.0), (3.5, 0.80, 180.0)
TRIAL = "S01 normal"  # subject and type of the study's trial: the name errors give
KNEES = ("R.Knee", "L.Knee")


def _write_gas(path: Path, vo2: float, rer: float, duration_s: float, vo2_column="vo2_ml_per_min_per_kg"):
    times = np.arange(0.0, duration_s + 1e-9, 5.0)
    path.write_text(f"time_s,{vo2_column},rer\n" + "".join(f"{t:g},{vo2:g},{rer:g}\n" for t in times))


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    """root/data (the trial files) and root/study (where the study files go)."""
    data = dict(np.load(FIXTURE))
    model = Gait2D(ModelParameters(body=scale_body(float(data["height_m"]), float(data["mass_kg"]))))
    markers, plates = synthesize_trial(
        model, CycleTrajectory(data["X"], float(data["duration_s"]), float(data["speed_m_per_s"])),
        cycles=3, marker_noise_m=0.001, force_noise_n=2.0, seed=1)
    root = tmp_path_factory.mktemp("lab_trial")
    files = root / "data"
    files.mkdir()
    (root / "study").mkdir()
    write_c3d(files / "walk.c3d", markers, plates)
    positions = markers.positions_m.copy()
    for name in KNEES:  # both knees lost for the whole trial (write_c3d stores NaN as residual -1)
        positions[:, markers.names.index(name)] = np.nan
    write_c3d(files / "no_knees.c3d", MarkerData(markers.rate_hz, markers.time_s, markers.names, positions),
              plates)
    _write_gas(files / "walk_gas.csv", *WALK_GAS)
    _write_gas(files / "rest_gas.csv", *REST_GAS)
    _write_gas(files / "short_gas.csv", WALK_GAS[0], WALK_GAS[1], 150.0)  # less than the 180 s discarded
    _write_gas(files / "no_unit_gas.csv", *WALK_GAS, vo2_column="vo2")
    return root, data


def _study(data, name: str, **trial) -> str:
    """A lab_trial study of one trial (``trial`` replaces or adds trial options, None drops one)."""
    options = {"markers": "walk.c3d", "gas": "walk_gas.csv", "rest_gas": "rest_gas.csv", **trial}
    names = marker_names()
    if "marker_names" in trial:
        names = {**names, **trial.pop("marker_names")}
        options.pop("marker_names")
    plates = {**PLATE_OF_SIDE, **options.pop("plates", {})}
    lines = [
        f"name: {name}",
        "description: one synthetic lab trial",
        "task: lab_trial",
        "options:",
        "  data_folder: ../data",
        "  trial:",
        "    subject: S01",
        "    type: normal",
        f"    height_m: {float(data['height_m']):g}",
        f"    mass_kg: {float(data['mass_kg']):g}",
        f"    speed_m_per_s: {float(data['speed_m_per_s']):g}",
        *[f"    {key}: {value}" for key, value in options.items() if value is not None],
        f"    plates: {{r: {plates['r']}, l: {plates['l']}}}",
        "    axes: {forward: +X, up: +Z}",
        "    marker_names:",
        *[f"      {key}: {value}" for key, value in names.items()],
        "  processing: {segments: gait2d}",
    ]
    return "\n".join(lines) + "\n"


def _line(text: str, start: str) -> int:
    """The study-file line (from 1) that starts with ``start``."""
    return next(k for k, line in enumerate(text.splitlines(), start=1) if line.startswith(start))


def _write_study(folder, name: str, **trial) -> tuple[Path, str]:
    root, data = folder
    text = _study(data, name, **trial)
    path = root / "study" / f"{name}.yaml"
    path.write_text(text)
    return path, text


def _summary(out: Path, name: str) -> dict:
    (job,) = (out / name / "jobs").iterdir()
    return json.loads((job / "summary.json").read_text())


@pytest.fixture(scope="module")
def solved(folder):
    root, data = folder
    path, _ = _write_study(folder, "lab_good")
    validated = CliRunner().invoke(app, ["validate", str(path), "--out", str(root / "out")])
    assert validated.exit_code == 0, validated.output
    result = CliRunner().invoke(app, ["run", str(path), "--out", str(root / "out")])
    assert result.exit_code == 0, result.output
    return _summary(root / "out", "lab_good"), data


def test_the_trial_solves(solved):
    summary, _ = solved
    assert summary["success"], summary["status"]
    assert summary["task"] == "lab_trial"
    outcomes = summary["outcomes"]
    assert outcomes["cycles_refused"] == 0 and outcomes["cycles_right"] + outcomes["cycles_left"] >= 3
    assert outcomes["moment_error_nm"] < 1e-6
    assert outcomes["speed_m_per_s"] == 1.3


def test_every_model_has_a_cost_and_its_joint_shares_add_up(solved):
    outcomes = solved[0]["outcomes"]
    assert len(MODELS) == 7
    for model in MODELS:
        total = outcomes[f"cost_of_transport_{model}_j_per_kg_m"]
        assert np.isfinite(total) and total > 0, model
        shares = [outcomes[f"cost_of_transport_{model}_{joint}_j_per_kg_m"] for joint in ("hip", "knee", "ankle")]
        assert sum(shares) == pytest.approx(total, rel=1e-9), model
        rate = outcomes[f"metabolic_rate_{model}_w_per_kg"]
        assert rate == pytest.approx(total * outcomes["speed_m_per_s"], rel=1e-9), model


def test_the_report_lists_the_trial_and_says_why_table_v_needs_more(solved, folder):
    """One trial gives the per-trial table; Table V needs two subjects with two measured trials each."""
    summary, _ = solved
    result = CliRunner().invoke(app, ["report", str(folder[0] / "out" / "lab_good")])
    assert result.exit_code == 0, result.output
    report = folder[0] / "out" / "lab_good" / "report"
    text = (report / "report.md").read_text()
    assert "## Metabolic models against measured cost (section 5.2)" in text
    assert "Table V and figures 29-31 not made:" in text and "Table IV" not in text
    trials = pd.read_csv(report / "tables" / "trials.csv")
    assert len(trials) == 1 and trials.loc[0, "subject"] == "S01"
    assert trials.loc[0, "measured_j_per_kg_m"] == pytest.approx(summary["outcomes"]["measured_cost_j_per_kg_m"])
    for model in MODELS:
        assert trials.loc[0, model] == pytest.approx(summary["outcomes"][f"cost_of_transport_{model}_j_per_kg_m"])


def test_the_measured_cost_is_eq_5_12_of_the_gas_values(solved):
    outcomes, data = solved[0]["outcomes"], solved[1]

    def rate(vo2, rer):  # eq 5.11 (W/kg)
        return 4.184 / 60 * (3.941 + 1.106 * rer) * vo2

    walk, rest = rate(*WALK_GAS[:2]), rate(*REST_GAS[:2])
    assert outcomes["measured_rate_walk_w_per_kg"] == pytest.approx(walk, rel=1e-9)
    assert outcomes["measured_rate_rest_w_per_kg"] == pytest.approx(rest, rel=1e-9)
    assert outcomes["measured_cost_j_per_kg_m"] == pytest.approx((walk - rest) / float(data["speed_m_per_s"]),
                                                                 rel=1e-9)
    assert outcomes["vo2_walk_ml_per_min_per_kg"] == pytest.approx(WALK_GAS[0], rel=1e-12)
    assert outcomes["rer_walk"] == pytest.approx(WALK_GAS[1], rel=1e-12)


BAD_INPUT = {
    # case: (trial options of the study, line it names (start of the line), texts of the message)
    "unknown marker": ({"marker_names": {"knee_r": "R.Knie"}}, "      knee_r:",
                       ("options.trial.marker_names.knee_r", "walk.c3d", "R.Knie", "no such marker")),
    "unknown plate": ({"plates": {"r": "plate9"}}, "    plates:",
                      ("options.trial.plates.r", "walk.c3d", "plates.r", "plate9")),
    "short gas file": ({"gas": "short_gas.csv"}, "    gas:",
                       ("options.trial.gas", "short_gas.csv", "time", "180 s")),
    "missing file": ({"markers": "gone.c3d"}, "    markers:",
                     ("options.trial.markers", "gone.c3d", "no such file")),
    "markers and kinematics": ({"kinematics": "walk_ik.mot", "model": "model.osim"}, "    markers:",
                               ("options.trial.markers", "not both")),
    "VO2 without unit": ({"gas": "no_unit_gas.csv"}, "    gas:",
                         ("options.trial.gas", "no_unit_gas.csv line 1", "vo2", "unit")),
}


@pytest.mark.parametrize("case", list(BAD_INPUT))
def test_validate_refuses_bad_input(folder, case):
    trial, start, texts = BAD_INPUT[case]
    name = "bad_" + case.replace(" ", "_")
    path, text = _write_study(folder, name, **trial)
    result = CliRunner().invoke(app, ["validate", str(path), "--out", str(folder[0] / "out")])
    assert result.exit_code == 2, (case, result.output)
    message = result.stderr
    assert f"{path}:{_line(text, start)}: options.trial." in message, message
    if case != "markers and kinematics":  # a rule between options: no file, no trial
        assert f"trial {TRIAL}" in message, message
    for part in texts:
        assert part in message, (part, message)
    assert "(condition default)" in message and "Traceback" not in result.output


def test_a_knee_marker_missing_all_trial_fails_the_job(folder):
    root, _ = folder
    path, _ = _write_study(folder, "lab_no_knees", markers="no_knees.c3d")
    validated = CliRunner().invoke(app, ["validate", str(path), "--out", str(root / "out")])
    assert validated.exit_code == 0, validated.output  # the file reads; its data are bad
    result = CliRunner().invoke(app, ["run", str(path), "--out", str(root / "out")])
    assert result.exit_code == 1, result.output  # a failed job, not bad input (2) nor a crash
    assert not isinstance(result.exception, Exception) or isinstance(result.exception, SystemExit)
    summary = _summary(root / "out", "lab_no_knees")
    assert summary["success"] is False
    status = summary["status"]
    assert status.startswith("lab data: "), status
    assert "no_knees.c3d" in status and f"trial {TRIAL}" in status, status
    assert "R.Knee" in status, status
    assert "Traceback" not in status and "Traceback" not in result.output
