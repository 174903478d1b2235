"""Ground contact of the 3-D model (eq 4.2-4.5): hand values, limits, friction direction, AD
against central differences, and the contact points on the Hamner feet."""

import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from gaitstudy.model.osim import ground_contact as gc
from gaitstudy.model.osim import kinematics as kin
from gaitstudy.model.osim import reader
from gaitstudy.model.osim.gait3d import HAMNER_PATH

HAMNER = Path(HAMNER_PATH)
BW = 750.0
K = 100.0 * BW


def force(y, vel=(0.0, 0.0, 0.0), x=0.0, z=0.0, c=None):
    c = c or gc.ContactParameters(body_weight_n=BW)
    return np.array(gc.contact_force([x, y, z], list(vel), c)).ravel()


@pytest.fixture(scope="module")
def model():
    return reader.read_osim(HAMNER)


def test_defaults_are_the_text_values():
    c = gc.ContactParameters(body_weight_n=BW)
    assert (c.stiffness_bw_per_m, c.damping_s_per_m, c.transition_m, c.friction,
            c.friction_velocity_m_per_s) == (100.0, 0.75, 1e-3, 1.0, 1e-4)
    assert c.stiffness_n_per_m == K
    with pytest.raises(ValueError, match="body_weight_n"):
        gc.ContactParameters(body_weight_n=0.0)


def test_body_weight_from_model(model):
    c = gc.ContactParameters.for_model(model)
    mass = sum(b.mass_kg for b in model.bodies)
    assert c.body_weight_n == pytest.approx(mass * 9.80665, rel=1e-6)
    assert 700 < c.body_weight_n < 800  # the Hamner model weighs 75 kg


def test_hand_values():
    y0, b = 1e-3, 0.75
    # at the surface d = y0/2
    assert force(0.0)[1] == pytest.approx(K * y0 / 2, rel=1e-12)
    # penetrating and moving down: d (1 - b ydot)
    y, ydot = -0.004, -0.2
    d = 0.5 * (math.sqrt(y ** 2 + y0 ** 2) - y)
    assert force(y, (0.0, ydot, 0.0))[1] == pytest.approx(K * d * (1 - b * ydot), rel=1e-12)
    # friction at xdot = v0: -mu Fy / sqrt(2)
    f = force(y, (1e-4, 0.0, 0.0))
    assert f[0] == pytest.approx(-f[1] / math.sqrt(2), rel=1e-12)
    assert f[2] == 0.0


def test_limits():
    # far above the ground: F_y = k y0^2 / (4 y) to leading order, negligible against BW
    fy = force(0.5)[1]
    assert fy == pytest.approx(K * 1e-6 / (4 * 0.5), rel=1e-5)
    assert fy < 1e-4 * BW
    # deep in the ground: F_y = k |y|
    assert force(-0.05)[1] == pytest.approx(K * 0.05, rel=1e-4)
    # increases monotonically with penetration
    heights = np.linspace(0.01, -0.02, 50)
    assert np.all(np.diff([force(y)[1] for y in heights]) > 0)


def test_friction_opposes_sliding():
    for vx, vz in [(0.3, -0.2), (-0.5, 0.0), (0.0, 0.7), (-1e-3, 2e-3)]:
        f = force(-0.01, (vx, 0.0, vz))
        assert f[1] > 0
        assert f[0] * vx <= 0 and f[2] * vz <= 0
        assert (f[0] != 0) == (vx != 0) and (f[2] != 0) == (vz != 0)
    # well above v0: full Coulomb friction mu F_y in each direction
    f = force(-0.01, (0.3, 0.0, -0.2))
    assert -f[0] == pytest.approx(f[1], rel=1e-6) and f[2] == pytest.approx(f[1], rel=1e-6)


def test_elementwise_over_points():
    c = gc.ContactParameters(body_weight_n=BW)
    pos = np.array([[0.0, 0.1, 0.2], [0.01, -0.002, -0.03], [0.0, 0.05, -0.05]])
    vel = np.array([[0.1, -0.2, 0.0], [0.0, -0.1, 0.3], [0.5, 0.0, -0.1]])
    f = np.array(gc.contact_force(pos, vel, c))
    assert f.shape == (3, 3)
    for i in range(3):
        np.testing.assert_allclose(f[:, i], force(pos[1, i], vel[:, i], pos[0, i], pos[2, i]), rtol=1e-12)
    with pytest.raises(ValueError):
        gc.contact_force(np.zeros((2, 3)), np.zeros((2, 3)), c)


@pytest.mark.parametrize("state", [(-0.003, 0.02, -0.1, 0.03), (0.002, -0.05, 0.2, -0.01),
                                   (-0.01, 0.0, 0.0, 0.0)])
def test_ad_matches_central_differences(state):
    c = gc.ContactParameters(body_weight_n=BW)
    y, xd, yd, zd = state
    p, v = ca.SX.sym("p", 3), ca.SX.sym("v", 3)
    xs = ca.vertcat(p, v)
    f = gc.contact_force(p, v, c)
    fn = ca.Function("f", [xs], [f])
    jac = ca.Function("j", [xs], [ca.jacobian(f, xs)])
    x0 = np.array([0.1, y, -0.05, xd, yd, zd])
    h = 1e-8
    fd = np.column_stack([(np.array(fn(x0 + h * e)) - np.array(fn(x0 - h * e))).ravel() / (2 * h)
                          for e in np.eye(6)])
    np.testing.assert_allclose(np.array(jac(x0)), fd, rtol=1e-5, atol=1e-3)


# ----------------------------------------------------------------------------- contact points

def test_points_eight_per_foot_left_mirrors_right():
    points = gc.hamner_contact_points()
    assert len(points) == 16
    right, left = gc.foot_points("r"), gc.foot_points("l")
    assert [p.body for p in right].count("calcn_r") == 4 and [p.body for p in right].count("toes_r") == 4
    for r, l in zip(right, left):
        assert l.body == r.body[:-1] + "l" and l.name == r.name[:-1] + "l"
        assert l.location_m == (r.location_m[0], r.location_m[1], -r.location_m[2])


def test_points_lie_on_a_common_sole_plane_standing(model):
    q0 = np.array([c.default for c in model.coordinates()])
    assert np.all(q0 == 0.0)
    pos, _ = gc.point_kinematics(model, q0, np.zeros_like(q0), gc.hamner_contact_points())
    pos = np.array(pos)
    heights = pos[1]
    assert np.ptp(heights) < 1e-3
    # the plane lies below both ankle joints and the mtp joints
    poses = kin.body_poses(model, q0)
    for side in "rl":
        talus = np.array(poses[f"talus_{side}"][1]).ravel()
        assert np.all(heights < talus[1] - 0.05)
    # heels behind the ankle, metatarsal heads and toes in front of it; toes ahead of the heads
    names = [p.name for p in gc.hamner_contact_points()]
    x = dict(zip(names, pos[0]))
    for side in "rl":
        ankle_x = float(poses[f"talus_{side}"][1][0])
        assert x[f"heel_med_{side}"] < ankle_x - 0.04 and x[f"heel_lat_{side}"] < ankle_x - 0.04
        assert min(x[f"met1_{side}"], x[f"met5_{side}"]) > ankle_x + 0.05
        assert x[f"toe1_{side}"] > x[f"met1_{side}"]
    # the two feet are mirror images about the pelvis's sagittal plane (z = 0 at default)
    z = dict(zip(names, pos[2]))
    for n in names[:8]:
        assert z[n] == pytest.approx(-z[n[:-1] + "l"], abs=1e-9)


def test_standing_model_loaded_by_its_points(model):
    """Lowering the standing model 5 mm into the ground: every point carries k * 5 mm, no
    horizontal force at rest; the sum is 16 of them."""
    c = gc.ContactParameters.for_model(model)
    names = kin.coordinate_names(model)
    q = np.zeros(len(names))
    pos0, _ = gc.point_kinematics(model, q, np.zeros_like(q), gc.hamner_contact_points())
    sole = float(np.mean(np.array(pos0)[1]))
    q[names.index("pelvis_ty")] = -sole - 0.005
    pos, f = gc.contact_forces(model, q, np.zeros_like(q), c)
    f = np.array(f)
    y = np.array(pos)[1]
    np.testing.assert_allclose(y, -0.005, atol=1e-3)
    d = 0.5 * (np.sqrt(y ** 2 + 1e-6) - y)
    np.testing.assert_allclose(f[1], c.stiffness_n_per_m * d, rtol=1e-12)
    d_mean = 0.5 * (math.sqrt(0.005 ** 2 + 1e-6) + 0.005)
    assert np.sum(f[1]) == pytest.approx(16 * c.stiffness_n_per_m * d_mean, rel=0.05)
    np.testing.assert_allclose(f[[0, 2]], 0.0, atol=1e-12)
    # moving forward: every point's friction points backward
    qd = np.zeros_like(q)
    qd[names.index("pelvis_tx")] = 0.1
    _, f = gc.contact_forces(model, q, qd, c)
    assert np.all(np.array(f)[0] < 0)
