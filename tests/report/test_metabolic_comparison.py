"""Table V and figures 29-31 on a synthetic costs frame with known slopes."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from gaitstudy.metabolics import MODELS
from gaitstudy.report import metabolic_comparison as mc

TYPES = [(0.8, -8.0, "0.8 m/s downhill"), (0.8, 0.0, "0.8 m/s level"), (0.8, 8.0, "0.8 m/s uphill"),
         (1.3, -8.0, "1.3 m/s downhill"), (1.3, 0.0, "1.3 m/s level"), (1.3, 8.0, "1.3 m/s uphill")]
SUBJECTS = ["S1", "S2", "S3", "S4"]
# calculated total = a * measured + subject offset + noise; kim: independent noise.
SLOPES = {"umberger": 0.8, "bhargava": 0.6, "houdijk": 0.5, "lichtwark": 0.9, "minetti": 1.2, "margaria": 1.0}
SHARES = {"hip": 0.3, "knee": 0.2, "ankle": 0.5}
PNG = b"\x89PNG\r\n\x1a\n"


def make_costs(seed: int = 3) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    rows = []
    for i, subject in enumerate(SUBJECTS):
        for k, (speed, incline, name) in enumerate(TYPES):
            measured = 3.5 + 0.2 * incline + 0.3 * i + 0.05 * rng.normal()
            for model in MODELS:
                if model in SLOPES:
                    total = SLOPES[model] * measured + 0.4 * i + 0.02 * rng.normal()
                else:
                    total = 3.0 + rng.normal()
                for joint, share in (*SHARES.items(), ("total", 1.0)):
                    rows.append({"subject": subject, "trial": f"T{k + 1}", "trial_type": name,
                                 "speed_m_per_s": speed, "incline_pct": incline, "model": model, "joint": joint,
                                 "calculated_j_per_kg_m": share * total, "measured_j_per_kg_m": measured})
    return pd.DataFrame(rows)


@pytest.fixture(scope="module")
def costs() -> pd.DataFrame:
    return make_costs()


def test_table_v_recovers_slopes(costs):
    table = mc.table_v(costs).set_index("model")
    assert list(table.index) == list(MODELS)
    assert (table["n"] == 24).all() and (table["dof"] == 24 - 4 - 1).all() and (table["n_missing"] == 0).all()
    for model, a in SLOPES.items():
        row = table.loc[model]
        assert row["slope_calculated_on_measured"] == pytest.approx(a, rel=0.03)
        assert row["slope"] == pytest.approx(1 / a, rel=0.03)  # measured per calculated (dissertation)
        assert row["r"] > 0.99 and row["ci_low"] > 0.97 and row["p"] < 1e-10
    kim = table.loc["kim"]
    assert abs(kim["r"]) < 0.4 and kim["ci_low"] < 0.0 < kim["ci_high"]


def test_table_v_errors(costs):
    table = mc.table_v(costs).set_index("model")
    totals = costs[(costs["joint"] == "total") & (costs["model"] == "houdijk")]
    diff = totals["measured_j_per_kg_m"] - totals["calculated_j_per_kg_m"]
    assert table.loc["houdijk", "mean_error_j_per_kg_m"] == pytest.approx(diff.mean(), rel=1e-12)
    assert table.loc["houdijk", "rms_error_j_per_kg_m"] == pytest.approx(np.sqrt((diff ** 2).mean()), rel=1e-12)
    # margaria: calculated = measured + 0.4 i + noise, so measured - calculated = -0.4 i on average.
    assert table.loc["margaria", "mean_error_j_per_kg_m"] == pytest.approx(-0.6, abs=0.02)


def test_missing_measurement_is_dropped_and_counted(costs):
    holed = costs.copy()
    gone = (holed["subject"] == "S2") & (holed["trial_type"] == "1.3 m/s downhill")
    holed.loc[gone, "measured_j_per_kg_m"] = np.nan
    table = mc.table_v(holed)
    assert (table["n"] == 23).all() and (table["n_missing"] == 1).all() and (table["dof"] == 18).all()
    measured = mc.measured_by_trial_type(holed).set_index("trial_type")
    assert measured.loc["1.3 m/s downhill", ["n", "n_missing"]].tolist() == [3, 1]
    differences = mc.difference_by_trial_type(holed).set_index(["model", "trial_type"])
    assert differences.loc[("umberger", "1.3 m/s downhill"), "n"] == 3
    points = mc.rmcorr_points(holed)
    assert len(points) == 7 * 23 and not ((points["subject"] == "S2") & (points["trial"] == "T4")).any()
    # the calculated costs of that trial still count in figure 29
    calculated = mc.calculated_by_trial_type(holed).set_index(["model", "trial_type", "joint"])
    assert calculated.loc[("umberger", "1.3 m/s downhill", "hip"), "n"] == 4


def test_difference_by_trial_type_values(costs):
    out = mc.difference_by_trial_type(costs)
    assert len(out) == 7 * 6
    # ordered by model, then incline, then speed
    assert out["model"].iloc[0] == MODELS[0] and out["trial_type"].iloc[:2].tolist() == ["0.8 m/s downhill",
                                                                                         "1.3 m/s downhill"]
    row = out.set_index(["model", "trial_type"]).loc[("minetti", "0.8 m/s uphill")]
    rows = costs[(costs["model"] == "minetti") & (costs["joint"] == "total")
                 & (costs["trial_type"] == "0.8 m/s uphill")]
    diff = (rows["measured_j_per_kg_m"] - rows["calculated_j_per_kg_m"]).to_numpy()
    half = stats.t.ppf(0.975, 3) * diff.std(ddof=1) / 2.0  # n = 4: sqrt(4) = 2
    assert row["n"] == 4
    assert row["mean_difference_j_per_kg_m"] == pytest.approx(diff.mean(), rel=1e-12)
    assert (row["ci_low"], row["ci_high"]) == pytest.approx((diff.mean() - half, diff.mean() + half), rel=1e-12)


def test_write_report_files_and_figure_data(costs, tmp_path):
    paths = mc.write_report(costs, tmp_path / "metabolic")
    names = [p.name for p in paths]
    assert names == ["table_v.csv", "table_v.md", "figure_29_calculated.csv", "figure_29_measured.csv",
                     "figure_30_differences.csv", "figure_31_points.csv", "figure_29.png", "figure_30.png",
                     "figure_31.png"]
    for p in paths:
        assert p.exists() and p.stat().st_size > 0
    for p in paths[-3:]:
        assert p.read_bytes()[:8] == PNG
    assert not [p for p in (tmp_path / "metabolic").iterdir() if p.name not in names]  # no temporary files left

    table = pd.read_csv(tmp_path / "metabolic" / "table_v.csv").set_index("model")
    pd.testing.assert_frame_equal(table, mc.table_v(costs).set_index("model"), check_exact=False, rtol=1e-12)
    md = (tmp_path / "metabolic" / "table_v.md").read_text()
    assert md.startswith("| model | r | ci_low | ci_high | slope |") and "| kim |" in md

    measured = pd.read_csv(tmp_path / "metabolic" / "figure_29_measured.csv").set_index("trial_type")
    trials = costs.drop_duplicates(["subject", "trial"])
    level = trials.loc[trials["trial_type"] == "1.3 m/s level", "measured_j_per_kg_m"]
    assert measured.loc["1.3 m/s level", "mean_j_per_kg_m"] == pytest.approx(level.mean(), rel=1e-12)
    assert measured.loc["1.3 m/s level", "sd_j_per_kg_m"] == pytest.approx(level.std(ddof=1), rel=1e-12)
    assert measured.loc["1.3 m/s level", "n"] == 4

    calculated = pd.read_csv(tmp_path / "metabolic" / "figure_29_calculated.csv")
    assert len(calculated) == 7 * 6 * 4
    hip = calculated.set_index(["model", "trial_type", "joint"]).loc[("bhargava", "0.8 m/s level", "hip")]
    rows = costs[(costs["model"] == "bhargava") & (costs["trial_type"] == "0.8 m/s level") & (costs["joint"] == "hip")]
    assert hip["mean_j_per_kg_m"] == pytest.approx(rows["calculated_j_per_kg_m"].mean(), rel=1e-12)
    assert hip["sd_j_per_kg_m"] == pytest.approx(rows["calculated_j_per_kg_m"].std(ddof=1), rel=1e-12)

    differences = pd.read_csv(tmp_path / "metabolic" / "figure_30_differences.csv")
    pd.testing.assert_frame_equal(differences, mc.difference_by_trial_type(costs), check_exact=False, rtol=1e-12)

    points = pd.read_csv(tmp_path / "metabolic" / "figure_31_points.csv")
    assert len(points) == 7 * 24
    # fitted = subject intercept + slope * calculated; within a subject, residuals sum to zero
    lichtwark = points[points["model"] == "lichtwark"]
    slope = table.loc["lichtwark", "slope"]
    for _, trials_s in lichtwark.groupby("subject"):
        residual = trials_s["measured_j_per_kg_m"] - trials_s["fitted_j_per_kg_m"]
        assert residual.sum() == pytest.approx(0.0, abs=1e-9)
        step = np.diff(trials_s["fitted_j_per_kg_m"]) / np.diff(trials_s["calculated_j_per_kg_m"])
        np.testing.assert_allclose(step, slope, rtol=1e-9)


def test_figures_with_a_missing_measurement(costs, tmp_path):
    holed = costs.copy()
    holed.loc[(holed["subject"] == "S1") & (holed["trial"] == "T2"), "measured_j_per_kg_m"] = np.nan
    for figure in (mc.figure_29, mc.figure_30, mc.figure_31):
        path = figure(holed, tmp_path / f"{figure.__name__}.png")
        assert path.read_bytes()[:8] == PNG


def test_bad_frames(costs):
    with pytest.raises(ValueError, match=r"missing columns \['measured_j_per_kg_m'\]"):
        mc.table_v(costs.drop(columns="measured_j_per_kg_m"))
    with pytest.raises(ValueError, match="unknown model"):
        mc.table_v(costs.replace({"model": {"kim": "kimm"}}))
    with pytest.raises(ValueError, match="unknown joint"):
        mc.table_v(costs.replace({"joint": {"hip": "pelvis"}}))
    with pytest.raises(ValueError, match="repeated rows"):
        mc.table_v(pd.concat([costs, costs.iloc[:1]]))
    inconsistent = costs.copy()
    inconsistent.loc[inconsistent.index[0], "measured_j_per_kg_m"] += 1.0
    with pytest.raises(ValueError, match="measured_j_per_kg_m differs between the rows of trial"):
        mc.table_v(inconsistent)
    one = costs[costs["subject"] == "S1"]
    with pytest.raises(ValueError, match="model umberger: .*need at least 2"):
        mc.table_v(one)
