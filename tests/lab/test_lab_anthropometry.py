"""Winter's segment table: the values, and agreement with the gait model's scaling."""

import pytest

from gaitstudy.lab.anthropometry import SegmentInertia, winter_segment
from gaitstudy.lab.errors import LabDataError
from gaitstudy.model.scaling import scale_body


@pytest.mark.parametrize("name, values", [
    ("foot", (0.0145, 0.50, 0.475)),
    ("shank", (0.0465, 0.433, 0.302)),
    ("leg", (0.0465, 0.433, 0.302)),
    ("thigh", (0.100, 0.433, 0.323)),
    ("HAT", (0.678, 0.626, 0.496)),
])
def test_winter_table_values(name, values):
    seg = winter_segment(name, 80.0)
    assert (seg.mass_kg, seg.com_fraction, seg.gyration_fraction) == pytest.approx(
        (values[0] * 80.0, values[1], values[2]))


def test_inertia_is_mass_times_gyration_length_squared():
    assert SegmentInertia(2.0, 0.5, 0.3).moment_of_inertia(0.4) == pytest.approx(2.0 * 0.12 ** 2)


@pytest.mark.parametrize("name, model_name", [("foot", "foot"), ("shank", "shank"), ("thigh", "thigh"),
                                              ("hat", "trunk")])
def test_matches_the_gait_model_scaling(name, model_name):
    body = scale_body(1.72, 68.0)
    model = getattr(body, model_name)
    seg = winter_segment(name, 68.0)
    assert seg.mass_kg == pytest.approx(model.mass_kg)
    assert seg.moment_of_inertia(model.length_m) == pytest.approx(model.inertia_kgm2)
    if name in ("shank", "thigh"):
        assert -seg.com_fraction * model.length_m == pytest.approx(model.com_y_m)
    if name == "hat":
        assert seg.com_fraction * model.length_m == pytest.approx(model.com_y_m)


def test_refuses_unknown_segment_and_bad_mass():
    with pytest.raises(LabDataError, match="unknown segment 'forearm'") as err:
        winter_segment("forearm", 70.0)
    assert err.value.field == "segment"
    with pytest.raises(LabDataError, match="positive"):
        winter_segment("foot", 0.0)
