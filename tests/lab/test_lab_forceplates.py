"""Force plates: OpenSim GRF tables and C3D type-2 channels to force on the foot, COP, free moment."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gaitstudy.lab.errors import LabDataError
from gaitstudy.lab.forceplates import MOT_SUFFIXES, plate_axes, plates_from_c3d, plates_from_mot
from gaitstudy.lab.sto import read_sto

GRF = Path("/work/shared/models/gait2392_walk/subject01_walk1_grf.mot")


def test_opensim_grf_table_two_plates():
    if not GRF.exists():
        pytest.skip(f"{GRF} not present")
    data = plates_from_mot(read_sto(GRF))
    assert data.rate_hz == pytest.approx(600.0) and len(data.time_s) == 1501
    assert [p.name for p in data.plates] == ["ground", "1_ground"]
    right, left = data.plates
    np.testing.assert_allclose(right.force_n[0], [101.5119767, 745.4661142, -47.44870554])
    np.testing.assert_allclose(right.cop_m[0], [0.37898285, -0.0075, 0.12774652])
    np.testing.assert_allclose(right.free_moment_nm[0], [0, 13.53783445, 0])
    np.testing.assert_allclose(left.free_moment_nm[0], [1.5550397, -0.75741936, 6.88030347])


def _table(prefixes=("ground_",), n=5):
    columns = {"time": np.arange(n) / 100}
    for k, prefix in enumerate(prefixes):
        for j, suffix in enumerate(MOT_SUFFIXES):
            columns[prefix + suffix] = np.full(n, 10.0 * k + j)
    return pd.DataFrame(columns)


def test_explicit_prefixes_select_plates():
    data = plates_from_mot(_table(("a_", "b_")), prefixes=["b_"])
    assert [p.name for p in data.plates] == ["b"] and data.rate_hz == pytest.approx(100)
    np.testing.assert_allclose(data.plates[0].cop_m[0], [13, 14, 15])


def test_prefix_missing_a_column_is_named():
    with pytest.raises(LabDataError) as info:
        plates_from_mot(_table(("ground_", "1_ground_")).drop(columns=["1_ground_torque_y"]),
                        file="trial_grf.mot")
    assert info.value.field == "1_ground_torque_y" and "trial_grf.mot" in str(info.value)
    with pytest.raises(LabDataError) as info:
        plates_from_mot(_table(), prefixes=["left_"], file="trial_grf.mot")
    assert "left_force_vx" in info.value.field and "left_torque_z" in info.value.field


def test_non_uniform_time_refused_with_the_row():
    table = _table(n=6)
    table.loc[3:, "time"] += 0.02  # a dropped sample between rows 3 and 4
    with pytest.raises(LabDataError) as info:
        plates_from_mot(table, file="trial_grf.mot")
    assert info.value.field == "time" and "row 3" in str(info.value) and "row 4" in str(info.value)


# A plate turned in the floor: plate x = lab y, plate y = lab x, plate z = down (lab z up).
ROTATION = np.array([[0.0, 1, 0], [1, 0, 0], [0, 0, -1]])
CENTRE_MM = np.array([300.0, 600.0, 0.0])
ORIGIN_MM = np.array([2.0, -3.0, -40.0])  # plate origin to the surface centre, plate frame


def _corners_mm():
    a, b = 300.0, 200.0  # half sizes along plate x and y
    return np.array([CENTRE_MM + sx * a * ROTATION[:, 0] + sy * b * ROTATION[:, 1]
                     for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))])


def _parameters(units=("N", "N", "N", "Nmm", "Nmm", "Nmm"), plate_type=2, channels=(3, 4, 5, 6, 7, 8)):
    labels = ["EMG1", "EMG2"] + ["Fx1", "Fy1", "Fz1", "Mx1", "My1", "Mz1"]
    return {
        "POINT": {"UNITS": {"value": ["mm"]}},
        "ANALOG": {"LABELS": {"value": labels}, "UNITS": {"value": ["V", "V", *units]},
                   "RATE": {"value": np.array([1000.0])}},
        "FORCE_PLATFORM": {"USED": {"value": np.array([1])}, "TYPE": {"value": np.array([plate_type])},
                           "CHANNEL": {"value": np.array(channels).reshape(6, 1)},
                           "CORNERS": {"value": _corners_mm().T[:, :, None]},
                           "ORIGIN": {"value": ORIGIN_MM.reshape(3, 1)}},
    }


def _channels(grf, cop_m, free_nm):
    """Analog channels a type-2 plate records for a known load, computed about the plate origin."""
    origin_lab = CENTRE_MM / 1e3 - ROTATION @ ORIGIN_MM / 1e3
    force_plate = -grf @ ROTATION  # force on the plate, plate frame
    arm = (cop_m - origin_lab) @ ROTATION
    torque = -free_nm @ ROTATION
    moment_nmm = (np.cross(arm, force_plate) + torque) * 1e3
    return np.vstack([np.zeros((2, len(grf))), force_plate.T, moment_nmm.T])


def test_plate_axes_follow_the_corner_quadrants():
    np.testing.assert_allclose(plate_axes(_corners_mm() / 1e3), ROTATION, atol=1e-15)


def test_type2_plate_gives_force_on_foot_cop_and_free_moment_in_the_lab():
    grf = np.array([[30.0, -80.0, 750.0], [0.0, 0.0, 900.0], [1.0, 2.0, 3.0]])
    cop = np.array([[0.35, 0.52, 0.0], [0.20, 0.70, 0.0], [0.3, 0.6, 0.0]])
    free = np.array([[0.0, 0.0, 4.5], [0.0, 0.0, -2.0], [0.0, 0.0, 0.0]])
    data = plates_from_c3d(_parameters(), _channels(grf, cop, free), start_s=0.25, file="t.c3d")
    assert data.rate_hz == 1000.0
    np.testing.assert_allclose(data.time_s, [0.25, 0.251, 0.252])
    plate = data.plates[0]
    np.testing.assert_allclose(plate.force_n, grf, atol=1e-9)
    np.testing.assert_allclose(plate.cop_m[:2], cop[:2], atol=1e-12)
    np.testing.assert_allclose(plate.free_moment_nm[:2], free[:2], atol=1e-9)
    assert np.isnan(plate.cop_m[2]).all() and np.isnan(plate.free_moment_nm[2]).all()  # Fz 3 N


def test_moments_in_newton_metres():
    grf, cop, free = np.array([[0.0, 0, 800]]), np.array([[0.4, 0.5, 0]]), np.zeros((1, 3))
    channels = _channels(grf, cop, free)
    channels[5:] /= 1e3
    data = plates_from_c3d(_parameters(units=("N", "N", "N", "N.m", "N.m", "N.m")), channels)
    np.testing.assert_allclose(data.plates[0].cop_m, cop, atol=1e-12)


def test_refusals_name_the_field():
    channels = _channels(np.array([[0.0, 0, 800]]), np.array([[0.4, 0.5, 0]]), np.zeros((1, 3)))
    with pytest.raises(LabDataError) as info:
        plates_from_c3d(_parameters(plate_type=4), channels, file="t.c3d")
    assert info.value.field == "FORCE_PLATFORM:TYPE" and "type 4" in str(info.value)
    with pytest.raises(LabDataError) as info:
        plates_from_c3d(_parameters(units=("N", "N", "N", "Nmm", "kgf", "Nmm")), channels, file="t.c3d")
    assert info.value.field == "My1" and "'kgf'" in str(info.value) and "t.c3d" in str(info.value)
    with pytest.raises(LabDataError) as info:
        plates_from_c3d(_parameters(channels=(3, 4, 5, 6, 7, 9)), channels, file="t.c3d")
    assert info.value.field == "FORCE_PLATFORM:CHANNEL" and "Mz uses analog channel 9" in str(info.value)


def test_no_plates():
    parameters = _parameters()
    parameters["FORCE_PLATFORM"]["USED"]["value"] = np.array([0])
    assert plates_from_c3d(parameters, np.zeros((8, 4))) is None
