"""TRC marker files: the OpenSim example files, a write/read round trip and bad input."""

from pathlib import Path

import numpy as np
import pytest

from gaitstudy.lab.errors import LabDataError
from gaitstudy.lab.records import MarkerData
from gaitstudy.lab.trc import read_trc, write_trc

EXAMPLES = Path("/work/shared/models/gait2392_walk")


def _example(name):
    path = EXAMPLES / name
    if not path.exists():
        pytest.skip(f"{path} not present")
    return path


def test_walk_trial_shapes_units_and_values():
    markers = read_trc(_example("subject01_walk1.trc"))
    assert markers.rate_hz == 60.0
    assert markers.positions_m.shape == (151, 41, 3)
    assert markers.names[:3] == ("R.ASIS", "L.ASIS", "V.Sacral")
    np.testing.assert_allclose(markers.marker("R.ASIS")[0], [0.61724762, 1.05527502, 0.17078198])
    np.testing.assert_allclose(markers.marker("L.ASIS")[1], [0.64123621, 1.04227856, -0.09093213])
    assert markers.time_s[0] == 0.0 and markers.time_s[-1] == pytest.approx(2.5)
    assert not np.isnan(markers.positions_m).any()


def test_static_trial_shapes():
    markers = read_trc(_example("subject01_static.trc"))
    assert markers.positions_m.shape == (300, 49, 3)
    assert markers.names[-1] == "Top.Head"
    np.testing.assert_allclose(markers.marker("R.ASIS")[0], [0.60866431, 1.07271313, 0.15744215])


def _markers():
    rng = np.random.default_rng(3)
    positions = rng.uniform(-1.5, 1.5, (7, 3, 3))
    positions[2, 1] = np.nan  # marker B missing in frame 3
    positions[6, 2] = np.nan  # last marker missing in the last frame
    return MarkerData(rate_hz=100.0, time_s=np.arange(7) / 100, names=("A", "B", "C"),
                      positions_m=positions)


@pytest.mark.parametrize("units", ["mm", "cm", "m"])
def test_round_trip(tmp_path, units):
    original = _markers()
    path = write_trc(tmp_path / "trial.trc", original, units=units)
    back = read_trc(path)
    assert back.names == original.names and back.rate_hz == 100.0
    np.testing.assert_allclose(back.time_s, original.time_s)
    np.testing.assert_allclose(back.positions_m, original.positions_m, rtol=0, atol=1e-12)
    assert np.isnan(back.positions_m[2, 1]).all() and not np.isnan(back.positions_m[2, 0]).any()
    assert "Units" in path.read_text().splitlines()[1] and units in path.read_text().splitlines()[2]
    assert list(tmp_path.iterdir()) == [path]  # no temporary left behind


def test_missing_marker_is_named_with_the_available_ones(tmp_path):
    path = write_trc(tmp_path / "trial.trc", _markers())
    with pytest.raises(LabDataError) as info:
        read_trc(path).marker("R.Heel", file=path)
    assert info.value.field == "R.Heel" and "trial.trc" in str(info.value)
    assert "A, B, C" in str(info.value)


def _write_lines(tmp_path, edit):
    path = write_trc(tmp_path / "bad.trc", _markers())
    lines = path.read_text().splitlines()
    edit(lines)
    path.write_text("\n".join(lines) + "\n")
    return path


def test_wrong_column_count_names_the_line(tmp_path):
    path = _write_lines(tmp_path, lambda lines: lines.__setitem__(8, lines[8] + "\t1.0"))
    with pytest.raises(LabDataError) as info:
        read_trc(path)
    assert info.value.line == 9 and "bad.trc line 9" in str(info.value)
    assert "12 columns, expected 11" in str(info.value)


def test_non_numeric_cell_names_line_and_marker(tmp_path):
    def edit(lines):
        cells = lines[7].split("\t")
        cells[6] = "oops"  # marker B, Y
        lines[7] = "\t".join(cells)
    with pytest.raises(LabDataError) as info:
        read_trc(_write_lines(tmp_path, edit))
    assert info.value.line == 8 and info.value.field == "B Y2" and "'oops'" in str(info.value)
    assert "column 7" in str(info.value)


def test_partly_empty_marker_refused(tmp_path):
    def edit(lines):
        cells = lines[7].split("\t")
        cells[8] = ""  # marker C, X
        lines[7] = "\t".join(cells)
    with pytest.raises(LabDataError) as info:
        read_trc(_write_lines(tmp_path, edit))
    assert info.value.line == 8 and info.value.field == "C X3" and "empty" in str(info.value)


@pytest.mark.parametrize("units", ["inch", ""])
def test_unknown_units_refused(tmp_path, units):
    def edit(lines):
        cells = lines[2].split("\t")
        cells[4] = units
        lines[2] = "\t".join(cells)
    with pytest.raises(LabDataError) as info:
        read_trc(_write_lines(tmp_path, edit))
    assert info.value.field == "Units" and info.value.line == 3 and "bad.trc" in str(info.value)


def test_num_frames_checked_against_the_rows(tmp_path):
    with pytest.raises(LabDataError) as info:
        read_trc(_write_lines(tmp_path, lambda lines: lines.pop()))
    assert info.value.field == "NumFrames"
    assert "NumFrames is 7 (line 3) but the file has 6 data rows (lines 7-12)" in str(info.value)


def test_num_markers_checked_against_the_names(tmp_path):
    def edit(lines):
        lines[2] = lines[2].replace("\t3\t", "\t4\t", 1)
    with pytest.raises(LabDataError) as info:
        read_trc(_write_lines(tmp_path, edit))
    assert info.value.field == "NumMarkers" and info.value.line == 4 and "names 3" in str(info.value)


def test_not_a_trc_file(tmp_path):
    path = tmp_path / "notes.trc"
    path.write_text("hello\n")
    with pytest.raises(LabDataError) as info:
        read_trc(path)
    assert info.value.line == 1 and "notes.trc" in str(info.value)
