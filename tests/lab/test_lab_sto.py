"""OpenSim storage files: the example .mot/.sto files, a round trip and bad input."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gaitstudy.lab.errors import LabDataError
from gaitstudy.lab.sto import read_sto, write_sto

EXAMPLES = Path("/work/shared/models/gait2392_walk")


def _example(name):
    path = EXAMPLES / name
    if not path.exists():
        pytest.skip(f"{path} not present")
    return path


def test_inverse_kinematics_motion():
    df = read_sto(_example("subject01_walk1_ik.mot"))
    assert df.shape == (211, 24) and df.columns[0] == "time"
    assert df.attrs["in_degrees"] is True and df.attrs["name"] == "Coordinates"
    assert df.attrs["file"].endswith("subject01_walk1_ik.mot")
    assert df["time"].iloc[0] == 0.5 and df["time"].iloc[-1] == 4.0
    assert df["pelvis_tilt"].iloc[0] == pytest.approx(4.76281529)


def test_ground_reaction_motion_with_trailing_tabs():
    df = read_sto(_example("subject01_walk1_grf.mot"))
    assert df.shape == (1501, 19)
    assert df.attrs["name"] == "subject01_walk1_grf.mot"
    assert df["ground_force_vy"].iloc[0] == pytest.approx(745.4661142)
    assert df["1_ground_torque_z"].iloc[0] == pytest.approx(6.88030347)


def test_inverse_dynamics_storage_in_radians():
    df = read_sto(_example("subject01_walk1_id_opensim.sto"))
    assert df.shape == (73, 24) and df.attrs["in_degrees"] is False
    assert df["pelvis_tilt_moment"].iloc[0] == pytest.approx(19.87038755)


def test_round_trip(tmp_path):
    rng = np.random.default_rng(1)
    df = pd.DataFrame({"time": np.arange(5) * 0.01, "knee_angle_r": rng.normal(size=5),
                       "ankle_angle_r": rng.normal(size=5) * 1e-9})
    path = write_sto(tmp_path / "ik.mot", df, in_degrees=True, name="Coordinates")
    back = read_sto(path)
    pd.testing.assert_frame_equal(back, df)
    assert back.attrs == {"in_degrees": True, "name": "Coordinates", "file": str(path)}
    assert read_sto(write_sto(tmp_path / "id.sto", df, False, "ID")).attrs["in_degrees"] is False
    assert sorted(p.name for p in tmp_path.iterdir()) == ["id.sto", "ik.mot"]


HEADER = "test\nversion=1\nnRows=2\nnColumns=3\ninDegrees=no\nendheader\ntime\ta\tb\n"


def _bad(tmp_path, text):
    path = tmp_path / "bad.sto"
    path.write_text(text)
    with pytest.raises(LabDataError) as info:
        read_sto(path)
    assert "bad.sto" in str(info.value)
    return info.value


def test_wrong_column_count_names_the_line(tmp_path):
    error = _bad(tmp_path, HEADER + "0\t1\t2\n0.1\t1\n")
    assert error.line == 9 and "2 cells, expected 3" in str(error)


def test_non_numeric_cell_names_line_and_column(tmp_path):
    error = _bad(tmp_path, HEADER + "0\t1\t2\n0.1\t1\tx\n")
    assert error.line == 9 and error.field == "b"


def test_row_and_column_counts_checked(tmp_path):
    error = _bad(tmp_path, HEADER + "0\t1\t2\n")
    assert error.field == "nRows" and error.line == 3 and "1 data rows" in str(error)
    error = _bad(tmp_path, HEADER.replace("nColumns=3", "nColumns=4") + "0\t1\t2\n0.1\t1\t2\n")
    assert error.field == "nColumns" and error.line == 4


def test_duplicate_and_missing_time_columns(tmp_path):
    error = _bad(tmp_path, HEADER.replace("time\ta\tb", "time\ta\ta") + "0\t1\t2\n0.1\t1\t2\n")
    assert error.field == "a" and error.line == 7
    error = _bad(tmp_path, HEADER.replace("time\ta\tb", "t\ta\tb") + "0\t1\t2\n0.1\t1\t2\n")
    assert error.field == "time"


def test_no_endheader_and_bad_in_degrees(tmp_path):
    assert _bad(tmp_path, "test\nversion=1\ntime\ta\n0\t1\n").field == "endheader"
    error = _bad(tmp_path, HEADER.replace("inDegrees=no", "inDegrees=maybe") + "0\t1\t2\n0.1\t1\t2\n")
    assert error.field == "inDegrees" and error.line == 5
