"""Gas-exchange CSV files: units stated in the header, VO2 per kg, RER, and refusals with lines."""

import numpy as np
import pytest

from gaitstudy.lab.errors import LabDataError
from gaitstudy.lab.gas import read_gas_exchange


def _write(tmp_path, text, name="gas.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_per_kg_with_rer(tmp_path):
    gas = read_gas_exchange(_write(tmp_path, "Time_s,VO2_ml_per_min_per_kg,RER,HR\n"
                                             "0,10.5,0.85,90\n30,12.0,0.9,95\n"))
    np.testing.assert_allclose(gas.time_s, [0, 30])
    np.testing.assert_allclose(gas.vo2_ml_per_min_per_kg, [10.5, 12.0])
    np.testing.assert_allclose(gas.rer, [0.85, 0.9])
    assert gas.file.endswith("gas.csv")


def test_litres_per_minute_minutes_and_vco2(tmp_path):
    path = _write(tmp_path, "time_min,vo2_l_per_min,vco2_l_per_min\n0.5,1.4,1.19\n1.0,1.6,1.44\n")
    gas = read_gas_exchange(path, mass_kg=70.0)
    np.testing.assert_allclose(gas.time_s, [30, 60])
    np.testing.assert_allclose(gas.vo2_ml_per_min_per_kg, [20.0, 1600 / 70])
    np.testing.assert_allclose(gas.rer, [0.85, 0.9])


def test_absolute_vo2_with_consistent_rer_and_vco2(tmp_path):
    path = _write(tmp_path, "time_s,vo2_ml_per_min,vco2_ml_per_min,rer\n0,1000,800,0.8\n5,1200,1080,0.9\n")
    gas = read_gas_exchange(path, mass_kg=80.0)
    np.testing.assert_allclose(gas.vo2_ml_per_min_per_kg, [12.5, 15.0])
    np.testing.assert_allclose(gas.rer, [0.8, 0.9])


def _refused(tmp_path, text, **kwargs):
    with pytest.raises(LabDataError) as info:
        read_gas_exchange(_write(tmp_path, text), **kwargs)
    assert "gas.csv" in str(info.value)
    return info.value


def test_vo2_without_units(tmp_path):
    error = _refused(tmp_path, "time_s,vo2,rer\n0,10,0.8\n")
    assert error.field == "vo2" and error.line == 1 and "vo2_ml_per_min_per_kg" in str(error)


def test_time_without_units(tmp_path):
    assert _refused(tmp_path, "time,vo2_ml_per_min_per_kg,rer\n0,10,0.8\n").field == "time"


def test_vo2_per_minute_needs_mass(tmp_path):
    error = _refused(tmp_path, "time_s,vo2_ml_per_min,rer\n0,1000,0.8\n")
    assert error.field == "vo2_ml_per_min" and "mass_kg" in str(error)


def test_ambiguous_columns(tmp_path):
    error = _refused(tmp_path, "time_s,vo2_ml_per_min_per_kg,VO2_l_per_min,rer\n0,10,1,0.8\n")
    assert error.field == "VO2_l_per_min" and "twice" in str(error)
    error = _refused(tmp_path, "time_s,vo2_ml_per_min,vco2_ml_per_min,rer\n0,1000,800,0.8\n5,1000,800,0.81\n",
                     mass_kg=70)
    assert error.field == "rer" and error.line == 3
    error = _refused(tmp_path, "time_s,vo2_ml_per_min,vco2_l_per_min\n0,1000,0.8\n", mass_kg=70)
    assert error.field == "vco2_l_per_min"
    assert _refused(tmp_path, "time_s,vo2_ml_per_min_per_kg\n0,10\n").field == "rer"


def test_bad_cells_name_the_line(tmp_path):
    header = "time_s,vo2_ml_per_min_per_kg,rer\n"
    error = _refused(tmp_path, header + "0,10,0.8\n5,abc,0.8\n")
    assert error.field == "vo2_ml_per_min_per_kg" and error.line == 3 and "gas.csv line 3" in str(error)
    error = _refused(tmp_path, header + "0,10,0.8\n5,nan,0.8\n")
    assert error.line == 3 and "finite" in str(error)
    error = _refused(tmp_path, header + "0,10,0.8\n5,11,0.8\n10,-1,0.8\n")
    assert error.line == 4 and "negative" in str(error)
    error = _refused(tmp_path, header + "0,10,0.8\n5,11,0.8\n5,12,0.8\n")
    assert error.field == "time_s" and error.line == 4 and "does not increase" in str(error)
    error = _refused(tmp_path, header + "0,10\n")
    assert error.field == "rer" and error.line == 2
