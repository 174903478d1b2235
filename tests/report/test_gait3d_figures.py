"""The gait3d report's figure 16-25 analogues (report/gait3d_figures.py) on small synthetic study
folders in the 3D trajectory format (docs/results-format.md, "3D gait"): means over subjects, the
cycle shifted to the prosthesis-side heel strike, normalisations, which figures a study gets, failed
jobs left out with a note, the files and report.md."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gaitstudy.report import gait3d_figures as g3
from gaitstudy.report.document import write_report
from gaitstudy.report.results import load_study, load_trajectory

N = 10          # points per cycle: 10 % apart, so shifted peaks land on the 1 % grid
K = 3           # first loaded sample of the prosthesis foot: heel strike at (K - 0.5) / N
HS = (K - 0.5) / N


def _grf_up(first: int) -> np.ndarray:
    """Vertical GRF (BW) of a foot whose stance starts between samples first - 1 and first: the
    0.05 BW crossing lies halfway (-0.05 -> 0.15), then 1 BW for five samples."""
    fy = np.zeros(N)
    fy[(first - 1) % N] = -0.05
    fy[first % N] = 0.15
    for i in range(1, 6):
        fy[(first + i) % N] = 1.0
    return fy


def arrays(subject: int, level: int, side: str | None, mass: float, height: float) -> dict:
    """Signals with known values: hip_flexion of the prosthesis side a 1 rad spike at sample K + 2,
    its moment, GRF and loads constants that depend on subject and level."""
    p = side or "r"
    other = "l" if p == "r" else "r"
    angles = np.zeros((27, N))
    angles[g3.ANGLE_COORDINATES.index(f"hip_flexion_{p}"), (K + 2) % N] = 1.0
    angles[g3.ANGLE_COORDINATES.index(f"knee_angle_{other}")] = -0.1 * (1 + subject)
    angles[g3.ANGLE_COORDINATES.index("lumbar_bending")] = 0.01 * (level + 1)
    moments = np.zeros((33, N))
    moments[g3.COORDINATES.index(f"hip_flexion_{p}")] = 50.0 + 10 * subject + level
    moments[g3.COORDINATES.index(f"arm_flex_{other}")] = 2.0
    grf = np.zeros((6, N))
    grf[[1, 4][p == "l"]] = _grf_up(K)
    grf[[1, 4][p == "r"]] = _grf_up(K + 5)
    grf[[0, 3][p == "r"]] = np.arange(N) / N      # intact foot's Fx: its own phase, to see the shift
    signals = {"joint_angles": angles, "joint_velocities": np.zeros((27, N)), "joint_moments": moments,
               "grf_bw": grf, "grf": grf * mass * 9.81, "activations": np.zeros((92, N))}
    for s in ("r", "l"):
        load = np.zeros((6, N))
        load[0], load[5] = 100.0 * (1 + subject), 20.0
        signals[f"hip_load_femur_{s}"] = load
        signals[f"knee_load_femur_{s}"] = 0.5 * load
        signals[f"hip_force_per_kg_{s}"] = np.full((1, N), 3.0 + subject)
        signals[f"knee_force_per_kg_{s}"] = np.full((1, N), 2.0)
        signals[f"knee_abduction_moment_per_kg_m_{s}"] = np.full((1, N), 0.1 * (1 + level))
    return signals


def write_job(job: Path, spec: dict, success: bool, side, mass: float, height: float, signals: dict) -> None:
    job.mkdir(parents=True)
    (job / "spec.json").write_text(json.dumps(spec))
    summary = {"status": "Solve_Succeeded" if success else "Maximum_Iterations_Exceeded", "success": success,
               "iterations": 100, "wall_time_s": 1.0, "objective": 1.0, "terms": {}, "weights": {},
               "outcomes": {"peak_hip_flexion_r_deg": 30.0 + mass / 10} if success else {}, "attempts": []}
    (job / "summary.json").write_text(json.dumps(summary))
    header = {"T": 1.2, "problem": {"nodes": N, "scheme": "backward_euler", "cycle": "full", "speed_m_per_s": 1.0},
              "model": {"actuation": "muscles", "prosthesis_side": side, "mass_kg": mass, "height_m": height,
                        "parameter_names": []},
              "speed_m_per_s": 1.0}
    with open(job / "trajectory.npz", "wb") as fh:
        np.savez(fh, header=np.array(json.dumps(header)), X=np.zeros((250, N)), U=np.zeros((102, N)),
                 model_p=np.zeros(3), **{f"signal_{k}": v for k, v in signals.items()})


BODIES = {0: (70.0, 1.70), 1: (90.0, 1.85)}


def make_study(root: Path, levels=("REF", "FLE1"), able: bool = True, failed=(), subjects=(0, 1),
               side: str = "r", name: str = "align3d") -> Path:
    """A gait3d study: model (ABLE, TTA) x alignment ``levels`` within TTA; ``failed`` (subject,
    condition) jobs have success false.  No summary.csv: the report rebuilds the table."""
    path = root / name
    conditions = ([("ABLE", {"model": "ABLE"}, None)] if able else []) + [
        (f"TTA/{level}", {"model": "TTA", "alignment": level}, side) for level in levels]
    jobs = []
    for s in subjects:
        mass, height = BODIES[s]
        for k, (condition, factors, prosthesis) in enumerate(conditions):
            job_id = f"s{s}_{condition.replace('/', '_')}"
            jobs.append(job_id)
            spec = {"task": "gait3d", "condition": condition, "factors": factors,
                    "subject": {"index": s, "mass_kg": mass, "height_m": height}, "options": {}, "seed": 1,
                    "guess": None}
            write_job(path / "jobs" / job_id, spec, (s, condition) not in failed, prosthesis, mass, height,
                      arrays(s, k, prosthesis, mass, height))
    (path / "study.json").write_text(json.dumps({
        "name": name, "task": "gait3d", "factors": ["model", "alignment"], "jobs": jobs,
        "reference_condition": "TTA/REF" if "REF" in levels else None}))
    return path


@pytest.fixture()
def no_png(monkeypatch):
    """Drawing is left out (an empty file stands for each PNG): the data tests check the numbers; the
    report test draws the figures."""
    def draw(path, *args, **kwargs):
        path.write_bytes(b"")
        return path

    monkeypatch.setattr(g3, "draw", draw)


def _csv(folder: Path, number: int) -> pd.DataFrame:
    return pd.read_csv(folder / f"gait3d_figure{number}.csv")


def _at(frame: pd.DataFrame, condition: str, quantity: str, side: str, pct: float) -> pd.Series:
    side_match = frame["side"].fillna("") == side
    row = frame[(frame["condition"] == condition) & (frame["quantity"] == quantity) & side_match
                & np.isclose(frame["pct_gait_cycle"], pct)]
    assert len(row) == 1, (condition, quantity, side, pct, len(row))
    return row.iloc[0]


def test_coordinate_order_is_the_models():
    # the report spells the 3D coordinate order out (it may not import the model); they must agree
    from gaitstudy.model.osim import kinematics as kin
    from gaitstudy.model.osim.gait3d import HAMNER_PATH
    from gaitstudy.model.osim.modifications import chapter4_model
    from gaitstudy.model.osim.reader import read_osim

    assert g3.COORDINATES == tuple(kin.coordinate_names(chapter4_model(read_osim(HAMNER_PATH))))


def test_heel_strike_of_the_prosthesis_foot(tmp_path):
    for side in ("r", "l"):
        path = make_study(tmp_path, side=side, name=f"study_{side}")
        traj = load_trajectory(next((path / "jobs").glob("s0_TTA_REF")) / "trajectory.npz")
        assert g3.heel_strike(traj, side) == pytest.approx(HS)
        assert g3.heel_strike(traj, "l" if side == "r" else "r") == pytest.approx((K + 4.5) / N)


def test_curves_start_at_prosthesis_heel_strike(tmp_path, no_png):
    for side in ("r", "l"):
        path = make_study(tmp_path, side=side, name=f"study_{side}")
        out = g3.write_figures(load_study(path), tmp_path / f"fig_{side}")
        legs = _csv(tmp_path / f"fig_{side}", 16)
        hip = legs[(legs["condition"] == "TTA/REF") & (legs["quantity"] == "hip flexion")
                   & (legs["side"] == "prosthesis") & (legs["row"].str.contains("angles"))]
        # the 1 rad spike at sample K + 2 sits (K + 2) / N - HS = 25 % after the heel strike
        assert hip["pct_gait_cycle"].to_numpy()[np.argmax(hip["mean"].to_numpy())] == pytest.approx(25.0)
        assert hip["mean"].max() == pytest.approx(np.degrees(1.0))
        assert hip["coordinate"].iloc[0] == f"hip_flexion_{side}"
        # the intact foot's Fx (= its sample phase) on the same time axis, not from its own heel strike
        fx = _at(legs, "TTA/REF", "GRF forward", "intact", 40.0)
        assert fx["mean"] == pytest.approx(0.40 + HS)
        strikes = out.heel_strikes.set_index("job_id")["heel_strike_pct"]
        assert strikes.to_numpy() == pytest.approx(100 * HS)


def test_mean_sd_over_subjects_and_normalisations(tmp_path, no_png):
    folder = tmp_path / "fig"
    g3.write_figures(load_study(make_study(tmp_path)), folder)
    legs, upper = _csv(folder, 16), _csv(folder, 17)
    k = 1  # TTA/REF is the second condition (level index 1)
    moments = [(50.0 + 10 * s + k) / (m * h) for s, (m, h) in BODIES.items()]
    row = _at(legs[legs["row"].str.contains("moments")], "TTA/REF", "hip flexion", "prosthesis", 10.0)
    assert row["mean"] == pytest.approx(np.mean(moments))
    assert row["sd"] == pytest.approx(np.std(moments, ddof=1))
    assert row["n_subjects"] == 2 and row["unit"] == "N m/(kg m)"
    knee = _at(legs[legs["row"].str.contains("angles")], "ABLE", "knee extension", "intact", 55.0)
    assert knee["mean"] == pytest.approx(np.degrees(-0.15))           # mean of -0.1 and -0.2 rad
    grf = _at(legs, "TTA/REF", "GRF up", "prosthesis", 30.0)          # BW as stored
    assert grf["mean"] == pytest.approx(1.0) and grf["sd"] == pytest.approx(0.0)
    assert _at(upper, "TTA/REF", "hip reaction force |F|", "intact", 50.0)["mean"] == pytest.approx(3.5)
    assert _at(upper, "ABLE", "knee abduction (valgus) moment", "prosthesis", 0.0)["mean"] == pytest.approx(0.1)
    fx = [100.0 * (1 + s) / m for s, (m, _) in BODIES.items()]                 # femur-axis Fx per kg
    assert _at(upper, "TTA/REF", "hip load Fx (femur axes)", "intact", 0.0)["mean"] == pytest.approx(np.mean(fx))
    mz = [0.5 * 20.0 / (m * h) for m, h in BODIES.values()]                    # knee Mz per kg m
    assert _at(upper, "TTA/REF", "knee load Mz (femur axes)", "prosthesis", 70.0)["mean"] == pytest.approx(np.mean(mz))
    arm = _at(upper[upper["row"].str.contains("moments")], "ABLE", "shoulder flexion", "intact", 0.0)
    assert arm["mean"] == pytest.approx(np.mean([2.0 / (m * h) for m, h in BODIES.values()]))
    upper = _csv(folder, 19)  # FLE1 against REF
    lumbar = _at(upper[upper["row"].str.contains("angles")], "TTA/FLE1", "lumbar bending to the right", "", 0.0)
    assert lumbar["mean"] == pytest.approx(np.degrees(0.03))


def test_only_present_families_get_figures(tmp_path, no_png):
    path = make_study(tmp_path, levels=("REF", "FLE2", "EXT1", "ADD1"))
    out = g3.write_figures(load_study(path), tmp_path / "fig")
    assert [m.number for m in out.made] == [16, 17, 18, 19, 20, 21]
    assert sorted(p.name for p in (tmp_path / "fig").iterdir()) == sorted(
        f"gait3d_figure{n}.{ext}" for n in range(16, 22) for ext in ("png", "csv"))
    assert set(_csv(tmp_path / "fig", 18)["condition"]) == {"TTA/REF", "TTA/FLE2", "TTA/EXT1"}
    assert list(dict.fromkeys(_csv(tmp_path / "fig", 20)["condition"])) == ["TTA/REF", "TTA/ADD1"]
    assert list(dict.fromkeys(_csv(tmp_path / "fig", 16)["condition"])) == ["ABLE", "TTA/REF"]
    assert any("22-23 (MTR/LTR)" in n and "24-25 (INR/EXR)" in n for n in out.notes)


def test_failed_jobs_left_out_with_a_note(tmp_path, no_png):
    path = make_study(tmp_path, levels=("REF", "FLE1", "ABD2"),
                      failed=((1, "TTA/FLE1"), (0, "TTA/ABD2"), (1, "TTA/ABD2")))
    out = g3.write_figures(load_study(path), tmp_path / "fig")
    sagittal = _csv(tmp_path / "fig", 18)
    assert set(sagittal.loc[sagittal["condition"] == "TTA/FLE1", "n_subjects"]) == {1}
    row = _at(sagittal[sagittal["row"].str.contains("moments")], "TTA/FLE1", "hip flexion", "prosthesis", 0.0)
    assert row["mean"] == pytest.approx((50.0 + 2) / (70.0 * 1.70)) and np.isnan(row["sd"])
    assert any("TTA/FLE1: 1 of 2 job(s) left out" in n for n in out.notes)
    assert any("TTA/ABD2: no successful job" in n for n in out.notes)
    assert 20 not in [m.number for m in out.made]


def test_regression_like_study_without_alignment_factor(tmp_path, no_png):
    # ABLE and TTA as the only factor levels (studies/regression/gait3d.yaml): TTA is the reference
    path = make_study(tmp_path, levels=("REF",), subjects=(0,))
    meta = json.loads((path / "study.json").read_text())
    for job in (path / "jobs").iterdir():
        spec = json.loads((job / "spec.json").read_text())
        spec["condition"] = spec["factors"]["model"]
        spec["factors"] = {"model": spec["factors"]["model"]}
        (job / "spec.json").write_text(json.dumps(spec))
    (path / "study.json").write_text(json.dumps({**meta, "factors": ["model"], "reference_condition": None}))
    out = g3.write_figures(load_study(path), tmp_path / "fig")
    assert [m.number for m in out.made] == [16, 17]
    assert list(dict.fromkeys(_csv(tmp_path / "fig", 17)["condition"])) == ["ABLE", "TTA"]


def test_report_embeds_the_3d_figures(tmp_path):
    path = make_study(tmp_path, levels=("REF",), failed=((0, "ABLE"),))
    text = write_report(path).read_text()
    figures = text[text.index("## Figures"):]
    for n in (16, 17):
        assert f"](figures/gait3d_figure{n}.png)" in figures and f"](figures/gait3d_figure{n}.csv)" in figures
        assert (path / "report" / "figures" / f"gait3d_figure{n}.csv").is_file()
        assert (path / "report" / "figures" / f"gait3d_figure{n}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "gait3d_figure18" not in text and "task_trajectories" not in text
    assert "condition ABLE: 1 of 2 job(s) left out" in figures
    assert "normalised to body mass and height (N m/(kg m))" in figures
    assert "](tables/gait3d_heel_strikes.csv)" in figures
