"""Sagittal projection, segment and joint angles and their derivatives."""

import numpy as np
import pytest

from gaitstudy.lab.errors import LabDataError
from gaitstudy.lab.planar_kinematics import leg_kinematics, project_sagittal, segment_angle

RATE = 200.0


def _direction(phi):
    return np.column_stack([np.cos(phi), np.sin(phi)])


def _leg(trunk, thigh, shank, foot):
    """Landmarks of a chain with the given segment angles (arrays over time)."""
    hip = np.column_stack([np.linspace(0.0, 1.0, len(trunk)), np.full(len(trunk), 0.9)])
    shoulder = hip - 0.5 * _direction(trunk)
    knee = hip + 0.45 * _direction(thigh)
    ankle = knee + 0.43 * _direction(shank)
    heel = ankle + np.array([-0.05, -0.07])
    toe = heel + 0.2 * _direction(foot)
    return dict(shoulder=shoulder, hip=hip, knee=knee, ankle=ankle, heel=heel, toe=toe)


def test_upright_standing_is_zero_and_signs_follow_the_model():
    n = 5
    down = np.full(n, -np.pi / 2)
    kin = leg_kinematics(_leg(down, down, down, np.zeros(n)), RATE)
    for joint in ("hip", "knee", "ankle"):
        assert np.allclose(kin.angles[joint], 0.0)
    flexed = 0.3
    kin = leg_kinematics(_leg(down, down + flexed, down + flexed - 0.5, np.full(n, flexed - 0.5 + 0.2)),
                         RATE)
    assert np.allclose(kin.angles["hip"], 0.3)     # thigh forward: hip flexion +
    assert np.allclose(kin.angles["knee"], -0.5)   # shank back: knee flexion -
    assert np.allclose(kin.angles["ankle"], 0.2)   # toes up relative to the shank: dorsiflexion +
    assert np.allclose(kin.angles["trunk"], -np.pi / 2)


def test_angles_are_unwrapped_and_differentiated():
    t = np.arange(400) / RATE
    down = np.full(t.size, -np.pi / 2)
    foot = 3.0 + 0.5 * np.sin(2 * np.pi * t)  # crosses +-pi
    kin = leg_kinematics(_leg(down, down, down, foot), RATE)
    assert np.allclose(kin.angles["foot"], foot)    # no jump of 2 pi where atan2 wraps
    assert np.allclose(kin.angles["ankle"], foot)   # shank vertical: ankle = phi_foot + pi/2 - pi/2
    w = 2 * np.pi
    inner = slice(5, -5)
    assert np.allclose(kin.velocities["ankle"][inner], 0.5 * w * np.cos(w * t)[inner], atol=2e-3)
    assert np.allclose(kin.accelerations["foot"][inner], -0.5 * w ** 2 * np.sin(w * t)[inner], atol=2e-2)


def test_nan_samples_stay_local():
    p = np.column_stack([np.cos(np.linspace(0, 8, 50)), np.sin(np.linspace(0, 8, 50))])
    p[20] = np.nan
    phi = segment_angle(np.zeros((50, 2)), p)
    assert np.isnan(phi[20]) and np.isfinite(np.delete(phi, 20)).all()
    assert np.allclose(np.delete(phi, 20), np.delete(np.linspace(0, 8, 50), 20))


def test_missing_landmark_is_named():
    n = 5
    down = np.full(n, -np.pi / 2)
    marks = _leg(down, down, down, np.zeros(n))
    del marks["heel"]
    with pytest.raises(LabDataError) as err:
        leg_kinematics(marks, RATE)
    assert err.value.field == "marker heel"


@pytest.mark.parametrize("forward, up, expected", [
    ("+X", "+Y", [1.0, 2.0]),
    ("+Y", "+Z", [2.0, 3.0]),
    ("-x", "z", [-1.0, 3.0]),
    ("-Y", "+Z", [-2.0, 3.0]),
])
def test_projection_picks_axes_with_signs(forward, up, expected):
    pts = np.array([[[1.0, 2.0, 3.0]]])
    assert project_sagittal(pts, forward, up).tolist() == [[expected]]


@pytest.mark.parametrize("forward, up, field", [("+X", "-X", "option up"), ("W", "+Y", "option forward"),
                                                ("+X", "+-Y", "option up")])
def test_projection_refuses_bad_axes(forward, up, field):
    with pytest.raises(LabDataError) as err:
        project_sagittal(np.zeros((2, 3)), forward, up)
    assert err.value.field == field
