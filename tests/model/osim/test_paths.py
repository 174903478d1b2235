"""Muscle path geometry (gaitstudy.model.osim.paths) of the Hamner 2010 model against OpenSim 4.6
(tests/model/osim/fixtures/hamner_opensim.npz: lengths and moment arms of the 92 muscles at 200
random states, every coordinate free)."""

from pathlib import Path

import numpy as np
import pytest

from gaitstudy.model.osim import kinematics as kin
from gaitstudy.model.osim import paths
from gaitstudy.model.osim.elements import ConditionalPathPoint, MovingPathPoint
from gaitstudy.model.osim.reader import read_osim
from gaitstudy.model.osim.gait3d import HAMNER_PATH
from opensim_fixture import FIXTURE

HAMNER = Path(HAMNER_PATH)

pytestmark = pytest.mark.skipif(not HAMNER.is_file() or not FIXTURE.is_file(),
                                reason="Hamner 2010 model or OpenSim fixture missing")

FD_STEP = 1e-6  # central differences of path_length
FD_TOLERANCE = 1e-7  # m; the observed differences are ~1e-9 (rounding of l / h)
FD_STATES = 20  # the first states of the fixture away from every switch


@pytest.fixture(scope="module")
def model():
    return read_osim(HAMNER)


@pytest.fixture(scope="module")
def reference(model):
    data = np.load(FIXTURE, allow_pickle=False)
    assert tuple(data["coordinate_names"]) == kin.coordinate_names(model)
    assert tuple(data["muscle_names"]) == tuple(m.name for m in model.muscles)
    return {key: data[key] for key in ("q", "muscle_length", "moment_arm")}


def test_model_has_conditional_and_moving_points(model):
    kinds = {type(p) for m in model.muscles for p in m.path}
    assert ConditionalPathPoint in kinds and MovingPathPoint in kinds


def test_numpy_lengths_match_opensim(model, reference):
    lengths = paths.path_lengths(model, reference["q"])
    np.testing.assert_allclose(lengths, reference["muscle_length"], rtol=0, atol=1e-9)


def test_casadi_lengths_and_ad_moment_arms_match_opensim(model, reference):
    lengths, arms = paths.lengths_and_moment_arms(model, reference["q"])
    np.testing.assert_allclose(lengths, reference["muscle_length"], rtol=0, atol=1e-9)
    # AD of the CasADi path (exact away from the switches; no fixture state sits on one)
    np.testing.assert_allclose(arms, reference["moment_arm"], rtol=0, atol=1e-9)


def _away_from_switches(model, q, margin):
    index = {n: i for i, n in enumerate(kin.coordinate_names(model))}
    keep = np.ones(q.shape[0], dtype=bool)
    for muscle in model.muscles:
        for point in muscle.path:
            if isinstance(point, ConditionalPathPoint):
                value = q[:, index[point.coordinate]]
                for edge in (point.range[0] - paths.CONDITIONAL_TOLERANCE, point.range[1] + paths.CONDITIONAL_TOLERANCE):
                    keep &= np.abs(value - edge) > margin
    return keep


def test_finite_difference_moment_arms_match_opensim(model, reference):
    """-dl/dq by central differences (h = 1e-6) of the numpy path_length, every muscle and every
    coordinate some muscle spans, at the first FD_STATES fixture states farther than 1e-3 from any
    conditional point's switch; tolerance 1e-7 m."""
    q_all = reference["q"]
    states = np.flatnonzero(_away_from_switches(model, q_all, 1e-3))[:FD_STATES]
    assert states.size == FD_STATES
    spanned = sorted({i for m in model.muscles for i in paths.spanned_indices(model, m)})
    worst = 0.0
    for s in states:
        for j in spanned:
            plus, minus = q_all[s].copy(), q_all[s].copy()
            plus[j] += FD_STEP
            minus[j] -= FD_STEP
            slope = (paths.path_lengths(model, plus[None]) - paths.path_lengths(model, minus[None]))[0] / (2 * FD_STEP)
            error = np.abs(-slope - reference["moment_arm"][s, :, j])
            worst = max(worst, float(error.max()))
    print(f"\nfinite-difference moment arms vs OpenSim: max error {worst:.2e} m")
    assert worst < FD_TOLERANCE, worst


def test_spanned_coordinates_match_opensim_moment_arms(model, reference):
    names = np.array(kin.coordinate_names(model))
    order = {n: i for i, n in enumerate(names)}
    for m, muscle in enumerate(model.muscles):
        spanned = paths.spanned_coordinates(model, muscle)
        assert list(spanned) == sorted(spanned, key=order.get)  # model order
        nonzero = set(names[np.max(np.abs(reference["moment_arm"][:, m, :]), axis=0) > 1e-9])
        assert set(spanned) == nonzero, muscle.name


def test_spanned_coordinates_examples(model):
    by_name = {m.name: m for m in model.muscles}
    assert paths.spanned_coordinates(model, by_name["vas_int_r"]) == ("knee_angle_r",)
    assert paths.spanned_coordinates(model, by_name["rect_fem_l"]) == (
        "hip_flexion_l", "hip_adduction_l", "hip_rotation_l", "knee_angle_l")
    assert paths.spanned_coordinates(model, by_name["flex_dig_r"]) == (
        "ankle_angle_r", "subtalar_angle_r", "mtp_angle_r")
    assert paths.spanned_coordinates(model, by_name["ercspn_r"]) == (
        "lumbar_extension", "lumbar_bending", "lumbar_rotation")


def test_conditional_point_switches_at_opensim_tolerance(model, reference):
    """OpenSim keeps a conditional point active up to 1e-5 outside its range: at either side of
    that widened edge the point is (in)active and both implementations give the same length."""
    muscle = next(m for m in model.muscles if m.name == "semimem_r")
    point = next(p for p in muscle.path if isinstance(p, ConditionalPathPoint))
    j = kin.coordinate_names(model).index(point.coordinate)
    edge = point.range[0] - paths.CONDITIONAL_TOLERANCE
    q = np.tile(reference["q"][0], (4, 1))
    q[:, j] = [edge - 1e-7, edge + 1e-7, point.range[0], point.range[0] - 2e-5]
    active = [len(paths.path_points_in_ground(model, muscle, qi)) == len(muscle.path) for qi in q]
    assert active == [False, True, True, False]
    numpy_lengths = [paths.path_length(model, muscle, qi) for qi in q]
    casadi_lengths, _ = paths.lengths_and_moment_arms(model, q, (muscle.name,))
    np.testing.assert_allclose(casadi_lengths[:, 0], numpy_lengths, rtol=0, atol=1e-12)
    assert abs(numpy_lengths[1] - numpy_lengths[0]) > 1e-5  # the via point changes the length


def test_conditional_jumps(model, reference):
    by_name = {m.name: m for m in model.muscles}
    q = reference["q"][:20]
    assert np.min(paths.conditional_jumps(model, by_name["psoas_r"], q)) > 1e-3  # ~1-3 cm at hip flexion 45 deg
    assert np.max(paths.conditional_jumps(model, by_name["vas_lat_r"], q)) < 1e-4
    assert np.all(paths.conditional_jumps(model, by_name["soleus_r"], q) == 0.0)
    # a switch outside the coordinate's range is no switch: vas_med_r's upper ends lie beyond -2.0944
    switches = paths.conditional_switches(model, by_name["vas_med_r"])
    assert [round(s[1], 3) for s in switches] == [-1.21, -1.78]
