"""The 3D tracking reference (gaitstudy/data/gait3d_reference.csv/.yaml) and its loader."""

import importlib.util
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from gaitstudy.model.osim.gait3d import Gait3D
from gaitstudy.model.osim.reference_gait3d import DEFAULT_PATH, load_gait3d_reference

ROOT = Path(__file__).resolve().parents[3]
SCRIPT = ROOT / "tools" / "gait3d_reference" / "make_gait3d_reference.py"
SOURCE = Path("/work/shared/models/gait2392_walk")
# Section 4.2.2: "17 joint angles" -- pelvis tilt, list, rotation and the 7 coordinates of each leg
# (q1-q3 and q7-q20 of the state vector whose indices eqs 4.14d-e use).
DISSERTATION_ANGLES = (
    "pelvis_tilt", "pelvis_list", "pelvis_rotation",
    "hip_flexion_r", "hip_adduction_r", "hip_rotation_r", "knee_angle_r", "ankle_angle_r",
    "subtalar_angle_r", "mtp_angle_r",
    "hip_flexion_l", "hip_adduction_l", "hip_rotation_l", "knee_angle_l", "ankle_angle_l",
    "subtalar_angle_l", "mtp_angle_l",
)


@pytest.fixture(scope="module")
def gait3d():
    return Gait3D()


@pytest.fixture(scope="module")
def reference():
    return load_gait3d_reference()


def grf(reference, name):
    return reference.grf_mean_bw[reference.grf_names.index(name)]


def test_shipped_file_loads(reference):
    assert reference.cycle_fraction.shape == (100,)
    np.testing.assert_allclose(reference.cycle_fraction, np.arange(100) / 100)
    assert reference.angles_mean_rad.shape == reference.angles_sd_rad.shape == (17, 100)
    assert reference.grf_mean_bw.shape == reference.grf_sd_bw.shape == (6, 100)
    assert reference.grf_names == ("grf_r_x", "grf_r_y", "grf_r_z", "grf_l_x", "grf_l_y", "grf_l_z")
    assert 1.0 < reference.duration_s < 1.4
    assert 0.9 < reference.speed_m_per_s < 1.4
    assert reference.mass_kg == pytest.approx(72.6, abs=0.01)
    # the SD rule's floors: 0.1 rad (dissertation line 1153) and 0.05 BW
    assert np.all(reference.angles_sd_rad >= 0.1 - 1e-9)
    assert np.all(reference.grf_sd_bw >= 0.05 - 1e-9)
    # knee in radians, flexed (negative in OpenSim) by about 60-75 deg in swing
    knee = reference.angles_mean_rad[reference.angle_names.index("knee_angle_r")]
    assert -1.35 < knee.min() < -1.0 and knee.max() < 0.1


def test_angle_names_are_the_dissertations_and_gait3d_coordinates(reference, gait3d):
    assert reference.angle_names == DISSERTATION_ANGLES
    coordinates = list(gait3d.coordinates)
    assert set(reference.angle_names) <= set(coordinates)
    # the inference behind the list: eqs 4.14d-e index the state as Gait3D orders its coordinates
    assert [coordinates[i - 1] for i in (1, 2, 21, 22, 25, 30)] == [
        "pelvis_tilt", "pelvis_list", "lumbar_extension", "lumbar_bending", "arm_add_r", "arm_add_l"]
    assert [coordinates.index(n) + 1 for n in reference.angle_names] == [1, 2, 3] + list(range(7, 21))


def test_vertical_grf_averages_one_body_weight(reference):
    total = grf(reference, "grf_r_y") + grf(reference, "grf_l_y")
    assert total.mean() == pytest.approx(1.0, abs=0.03)


@pytest.mark.parametrize("side", ["r", "l"])
def test_stance_is_55_to_70_percent_of_the_cycle(reference, side):
    assert 0.55 <= np.mean(grf(reference, f"grf_{side}_y") > 0.01) <= 0.70


def test_cycle_starts_at_right_heel_strike(reference):
    right, left = grf(reference, "grf_r_y"), grf(reference, "grf_l_y")
    assert right[0] < 0.05 and right[-1] < 0.02  # unloaded before, just loaded at fraction 0
    assert right[5] > right[0] + 0.3  # loading response
    assert left[0] > 0.3  # double support: the left foot still bears weight
    assert right[70:95].max() < 1e-3  # right swing
    # braking (-x) early in right stance, propulsion (+x) late
    fx = grf(reference, "grf_r_x")
    assert fx[5:20].min() < -0.05 and fx[45:60].max() > 0.05


def test_at_interpolates_periodically(reference):
    at = reference.at([0.0, 0.005, 0.5, 0.995, 1.0, -0.25])
    np.testing.assert_allclose(at.cycle_fraction, [0.0, 0.005, 0.5, 0.995, 0.0, 0.75])
    for full, part in ((reference.angles_mean_rad, at.angles_mean_rad), (reference.grf_mean_bw, at.grf_mean_bw),
                       (reference.grf_sd_bw, at.grf_sd_bw)):
        np.testing.assert_allclose(part[:, 0], full[:, 0])
        np.testing.assert_allclose(part[:, 1], (full[:, 0] + full[:, 1]) / 2)
        np.testing.assert_allclose(part[:, 2], full[:, 50])
        np.testing.assert_allclose(part[:, 3], (full[:, 99] + full[:, 0]) / 2)  # wraps round
        np.testing.assert_allclose(part[:, 4], full[:, 0])
        np.testing.assert_allclose(part[:, 5], full[:, 75])
    assert (at.duration_s, at.speed_m_per_s, at.mass_kg) == (
        reference.duration_s, reference.speed_m_per_s, reference.mass_kg)


def _damaged_copy(tmp_path, change):
    csv = tmp_path / "damaged.csv"
    table = pd.read_csv(DEFAULT_PATH)
    change(table)
    table.to_csv(csv, index=False)
    shutil.copy(DEFAULT_PATH.with_suffix(".yaml"), csv.with_suffix(".yaml"))
    return csv


@pytest.mark.parametrize("column, change", [
    ("knee_angle_r_mean_deg", lambda t: t.drop(columns="knee_angle_r_mean_deg", inplace=True)),
    ("grf_l_y_mean_bw", lambda t: t.__setitem__("grf_l_y_mean_bw", t["grf_l_y_mean_bw"].where(t.index != 40))),
    ("hip_flexion_l_sd_deg", lambda t: t.__setitem__("hip_flexion_l_sd_deg", 0.0)),
    ("grf_r_z_sd_bw", lambda t: t.__setitem__("grf_r_z_sd_bw", -t["grf_r_z_sd_bw"])),
    ("cycle_fraction", lambda t: t.__setitem__("cycle_fraction", t["cycle_fraction"][::-1].to_numpy())),
])
def test_loader_refuses_a_damaged_copy(tmp_path, column, change):
    csv = _damaged_copy(tmp_path, change)
    with pytest.raises(ValueError, match=rf"damaged\.csv: column '{column}'"):
        load_gait3d_reference(csv)


def test_loader_refuses_a_missing_scalar(tmp_path):
    csv = _damaged_copy(tmp_path, lambda t: None)
    meta = yaml.safe_load(csv.with_suffix(".yaml").read_text())
    del meta["mass_kg"]
    csv.with_suffix(".yaml").write_text(yaml.safe_dump(meta))
    with pytest.raises(ValueError, match=r"damaged\.yaml: key 'mass_kg'"):
        load_gait3d_reference(csv)


def test_loader_does_not_import_casadi():
    code = ("import sys; from gaitstudy.model.osim.reference_gait3d import load_gait3d_reference; "
            "load_gait3d_reference(); assert 'casadi' not in sys.modules, 'casadi imported'")
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.mark.skipif(not SOURCE.is_dir(), reason=f"the source trial {SOURCE} is not on this machine")
def test_script_reproduces_the_shipped_files(tmp_path):
    spec = importlib.util.spec_from_file_location("make_gait3d_reference", SCRIPT)
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    csv, meta = script.main(["--source", str(SOURCE), "--out", str(tmp_path)])
    made, shipped = pd.read_csv(csv), pd.read_csv(DEFAULT_PATH)
    assert list(made.columns) == list(shipped.columns)
    np.testing.assert_allclose(made.to_numpy(), shipped.to_numpy(), rtol=0, atol=1e-9)
    assert yaml.safe_load(meta.read_text()) == yaml.safe_load(DEFAULT_PATH.with_suffix(".yaml").read_text())
