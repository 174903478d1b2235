"""C3D through ezc3d: round trips with force plates, a hand-built plate checked against ezc3d's own
force-platform module, missing markers and damaged files."""

from pathlib import Path

import ezc3d
import numpy as np
import pytest

from gaitstudy.lab.c3d import read_c3d, write_c3d
from gaitstudy.lab.errors import LabDataError
from gaitstudy.lab.forceplates import plates_from_mot
from gaitstudy.lab.records import ForcePlateData, MarkerData, PlateRecord
from gaitstudy.lab.sto import read_sto
from gaitstudy.lab.trc import read_trc

EXAMPLES = Path("/work/shared/models/gait2392_walk")


def _markers(n=20, rate=100.0, start=0.5):
    rng = np.random.default_rng(7)
    positions = rng.uniform(-2, 2, (n, 3, 3))
    positions[4, 1] = np.nan
    return MarkerData(rate_hz=rate, time_s=start + np.arange(n) / rate, names=("LHEE", "RHEE", "SACR"),
                      positions_m=positions)


def _plates(n, rate=1000.0, start=0.5):
    """A loaded plate with a known force (float32-exact values), COP and free moment, lab z up."""
    force = np.tile([40.25, -12.5, 812.75], (n, 1))
    force[:5] = [0.0, 0.0, 2.0]  # unloaded at first
    cop = np.column_stack([np.linspace(0.1, 0.3, n), np.linspace(0.5, 0.55, n), np.full(n, 0.0)])
    free = np.column_stack([np.zeros(n), np.zeros(n), np.linspace(-3, 3, n)])
    plate = PlateRecord(name="plate1", force_n=force, cop_m=cop, free_moment_nm=free)
    return ForcePlateData(rate_hz=rate, time_s=start + np.arange(n) / rate, plates=(plate,))


def test_round_trip_markers_and_plate(tmp_path):
    markers, plates = _markers(), _plates(200)
    path = write_c3d(tmp_path / "trial.c3d", markers, plates)
    assert list(tmp_path.iterdir()) == [path]
    back, back_plates = read_c3d(path)
    assert back.names == markers.names and back.rate_hz == 100.0
    np.testing.assert_allclose(back.time_s, markers.time_s, atol=1e-12)
    np.testing.assert_allclose(back.positions_m, markers.positions_m, rtol=0, atol=1e-6)
    assert np.isnan(back.positions_m[4, 1]).all() and not np.isnan(back.positions_m[4, 0]).any()

    assert back_plates.rate_hz == 1000.0 and len(back_plates.plates) == 1
    np.testing.assert_allclose(back_plates.time_s, plates.time_s, atol=1e-12)
    original, plate = plates.plates[0], back_plates.plates[0]
    np.testing.assert_allclose(plate.force_n, original.force_n, rtol=0, atol=1e-6)
    loaded = slice(5, None)
    np.testing.assert_allclose(plate.cop_m[loaded], original.cop_m[loaded], rtol=0, atol=1e-6)
    np.testing.assert_allclose(plate.free_moment_nm[loaded], original.free_moment_nm[loaded],
                               rtol=0, atol=1e-4)
    assert np.isnan(plate.cop_m[:5]).all()  # Fz 2 N is below the threshold (forceplates.MIN_FZ_N)


def test_round_trip_of_the_opensim_walk(tmp_path):
    """Real data, lab y up: forces come back to float32 precision (C3D stores 32-bit floats)."""
    for name in ("subject01_walk1.trc", "subject01_walk1_grf.mot"):
        if not (EXAMPLES / name).exists():
            pytest.skip(f"{name} not present")
    walk = read_trc(EXAMPLES / "subject01_walk1.trc")
    markers = MarkerData(walk.rate_hz, walk.time_s[:150], walk.names, walk.positions_m[:150])
    grf = plates_from_mot(read_sto(EXAMPLES / "subject01_walk1_grf.mot"))
    plates = ForcePlateData(grf.rate_hz, grf.time_s[:1500], tuple(
        PlateRecord(p.name, p.force_n[:1500], p.cop_m[:1500], p.free_moment_nm[:1500]) for p in grf.plates))
    back, back_plates = read_c3d(write_c3d(tmp_path / "walk.c3d", markers, plates))
    np.testing.assert_allclose(back.positions_m, markers.positions_m, rtol=0, atol=1e-6)
    for original, plate in zip(plates.plates, back_plates.plates):
        np.testing.assert_allclose(plate.force_n, original.force_n, rtol=1.2e-7, atol=1e-6)
        loaded = ~np.isnan(plate.cop_m[:, 0])
        assert loaded.sum() > 900
        np.testing.assert_allclose(plate.cop_m[loaded], original.cop_m[loaded], rtol=0, atol=1e-6)
        np.testing.assert_allclose(plate.free_moment_nm[loaded, 1], original.free_moment_nm[loaded, 1],
                                   rtol=1e-6, atol=1e-5)


def _hand_built(path, scale=(1.0,) * 6):
    """A type-2 plate written with ezc3d directly: plate x = lab y, y = lab x, z down, surface
    centre (300, 600, 0) mm, ORIGIN (2, -3, -40) mm, a load of 750 N at COP (350, 520, 0) mm."""
    rotation = np.array([[0.0, 1, 0], [1, 0, 0], [0, 0, -1]])
    centre, origin = np.array([300.0, 600.0, 0.0]), np.array([2.0, -3.0, -40.0])
    corners = np.array([centre + sx * 250 * rotation[:, 0] + sy * 200 * rotation[:, 1]
                        for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))])
    grf, cop, free_z = np.array([30.0, -80.0, 750.0]), np.array([350.0, 520.0, 0.0]), 4.5
    force = -grf @ rotation
    arm = (cop - (centre - rotation @ origin)) @ rotation
    moment = np.cross(arm, force) + (-np.array([0, 0, free_z * 1e3]) @ rotation)  # N·mm
    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = np.array([100.0])
    c3d["parameters"]["POINT"]["LABELS"]["value"] = ["M1", "M2"]
    c3d["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    points = np.ones((4, 2, 3))
    points[:3] = 100.0
    points[:3, 1, 1] = 0.0  # all-zero point: not seen
    c3d["data"]["points"] = points
    analog = c3d["parameters"]["ANALOG"]
    analog["RATE"]["value"] = np.array([200.0])
    analog["LABELS"]["value"] = ["Fx1", "Fy1", "Fz1", "Mx1", "My1", "Mz1"]
    analog["UNITS"]["value"] = ["N"] * 3 + ["Nmm"] * 3
    analog["SCALE"]["value"] = np.array(scale)
    c3d["data"]["analogs"] = np.tile(np.concatenate([force, moment])[:, None], (1, 6))[None]
    platform = c3d["parameters"]["FORCE_PLATFORM"]
    platform["USED"]["value"] = np.array([1])
    platform["TYPE"]["value"] = np.array([2])
    platform["CHANNEL"]["value"] = np.arange(1, 7).reshape(6, 1)
    platform["CORNERS"]["value"] = corners.T[:, :, None]
    platform["ORIGIN"]["value"] = origin.reshape(3, 1)
    c3d.write(str(path))
    return grf, cop / 1e3, free_z


def test_hand_built_plate_matches_physics_and_ezc3d(tmp_path):
    # ezc3d divides by ANALOG:SCALE when writing and applies OFFSET, SCALE and GEN_SCALE when
    # reading; read_c3d must not apply them again (a scale of 2 would double the forces).
    path = tmp_path / "hand.c3d"
    grf, cop, free_z = _hand_built(path, scale=(2.0, 1, 1, 0.5, 1, 1))
    markers, plates = read_c3d(path)
    assert np.isnan(markers.positions_m[1, 1]).all() and not np.isnan(markers.positions_m[1, 0]).any()
    np.testing.assert_allclose(markers.positions_m[0, 0], [0.1, 0.1, 0.1])
    assert plates.rate_hz == 200.0 and plates.plates[0].force_n.shape == (6, 3)
    plate = plates.plates[0]
    np.testing.assert_allclose(plate.force_n[0], grf, rtol=1e-6)
    np.testing.assert_allclose(plate.cop_m[0], cop, atol=1e-6)
    np.testing.assert_allclose(plate.free_moment_nm[0], [0, 0, free_z], atol=1e-4)
    reference = ezc3d.c3d(str(path), extract_forceplat_data=True)["data"]["platform"][0]
    np.testing.assert_allclose(plate.cop_m[0], reference["center_of_pressure"][:, 0] / 1e3, atol=1e-9)
    np.testing.assert_allclose(plate.force_n[0], -reference["force"][:, 0], rtol=1e-9)


def test_markers_only(tmp_path):
    markers = _markers(n=5)
    back, plates = read_c3d(write_c3d(tmp_path / "static.c3d", markers, None))
    assert plates is None
    np.testing.assert_allclose(back.positions_m, markers.positions_m, atol=1e-6)


def test_damaged_files_name_the_file(tmp_path):
    good = write_c3d(tmp_path / "good.c3d", _markers(), _plates(200))
    data = good.read_bytes()
    for size, label in ((len(data) // 2, "half"), (len(data) - 600, "short"), (300, "stub")):
        bad = tmp_path / f"{label}.c3d"
        bad.write_bytes(data[:size])
        with pytest.raises(LabDataError) as info:
            read_c3d(bad)
        assert f"{label}.c3d" in str(info.value)
    text = tmp_path / "notes.c3d"
    text.write_text("not a c3d\n" * 60)
    with pytest.raises(LabDataError, match="notes.c3d: not a readable C3D"):
        read_c3d(text)
    with pytest.raises(LabDataError, match="absent.c3d: no such file"):
        read_c3d(tmp_path / "absent.c3d")


def test_unknown_point_units(tmp_path):
    path = tmp_path / "inch.c3d"
    _hand_built(path)
    c3d = ezc3d.c3d(str(path))
    c3d["parameters"]["POINT"]["UNITS"]["value"] = ["in"]
    c3d.write(str(path))
    with pytest.raises(LabDataError) as info:
        read_c3d(path)
    assert info.value.field == "POINT:UNITS" and "'in'" in str(info.value)


def test_writer_refusals(tmp_path):
    with pytest.raises(LabDataError, match="not an integer multiple"):
        write_c3d(tmp_path / "a.c3d", _markers(), _plates(200, rate=250.0))
    with pytest.raises(LabDataError) as info:
        write_c3d(tmp_path / "b.c3d", _markers(), _plates(150))
    assert info.value.field == "time" and "need 200" in str(info.value)
    with pytest.raises(LabDataError, match="no resampling"):
        write_c3d(tmp_path / "c.c3d", _markers(), _plates(200), analog_rate_hz=500.0)
    assert list(tmp_path.iterdir()) == []
