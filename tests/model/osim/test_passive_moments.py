"""Passive joint moments of the 3-D model (section 4.2.1): defaults per coordinate, the linear
spring inside the range, the quadratic spring outside, smoothness, and the prosthesis changes."""

import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from gaitstudy.model.osim import passive_moments as pmom
from gaitstudy.model.osim import reader
from gaitstudy.model.osim.gait3d import HAMNER_PATH

HAMNER = Path(HAMNER_PATH)
E = math.radians(2.0)


@pytest.fixture(scope="module")
def model():
    return reader.read_osim(HAMNER)


@pytest.fixture(scope="module")
def params(model):
    return pmom.PassiveParameters.for_model(model)


def moments(params, q, qd=None):
    qd = np.zeros_like(q) if qd is None else qd
    return np.array(pmom.passive_moments(q, qd, params)).ravel()


def soft_plus(x):
    return 0.5 * (x + math.sqrt(x * x + E * E))


def test_defaults(model, params):
    names = [c.name for c in model.coordinates()]
    assert params.names == tuple(names)
    for i, c in enumerate(model.coordinates()):
        assert (params.lower[i], params.upper[i]) == c.range
        if c.name.startswith("pelvis_"):
            assert params.k_quadratic[i] == 0.0 and params.k_linear[i] == 0.0
        else:
            assert params.k_quadratic[i] == 5000.0 and params.k_linear[i] == 1.0
    assert np.all(params.linear_reference == 0.0) and np.all(params.damping == 0.0)
    np.testing.assert_allclose(params.transition, E)


def test_translational_coordinates_are_free(model):
    p = pmom.PassiveParameters.for_coordinates(model.coordinates())
    i = p.index("pelvis_ty")
    assert p.k_quadratic[i] == 0.0 and p.k_linear[i] == 0.0
    assert p.k_quadratic[p.index("pelvis_tilt")] == 5000.0  # rotational, not named free
    with pytest.raises(ValueError, match="no such"):
        pmom.PassiveParameters.for_coordinates(model.coordinates(), free=["nonsense"])


def test_inside_range_only_the_linear_spring(params):
    rng = np.random.default_rng(1)
    lo, hi = params.lower, params.upper
    q = lo + 0.3 + rng.uniform(0, 1, lo.size) * (hi - lo - 0.6)  # at least 0.3 rad from a bound
    m = moments(params, q)
    np.testing.assert_allclose(m, -params.k_linear * q, atol=0.01)
    i = params.index("knee_angle_r")
    qk = np.zeros(lo.size)
    qk[i] = -1.0
    assert moments(params, qk)[i] == pytest.approx(1.0, abs=0.01)  # -1 N m/rad * (-1 rad)


def test_outside_range_quadratic_with_the_right_sign(params):
    i = params.index("knee_angle_r")
    q = np.zeros(params.lower.size)
    q[i] = params.upper[i] + 0.2  # hyperextended by 0.2 rad
    m = moments(params, q)[i]
    other = soft_plus(params.lower[i] - q[i]) ** 2  # the far bound's (tiny) smooth tail
    assert m == pytest.approx(-5000.0 * (soft_plus(0.2) ** 2 - other) - q[i], rel=1e-12)
    assert m == pytest.approx(-5000.0 * 0.2 ** 2 - q[i], rel=0.02)
    assert m < 0
    q[i] = params.lower[i] - 0.1
    m = moments(params, q)[i]
    other = soft_plus(q[i] - params.upper[i]) ** 2
    assert m == pytest.approx(5000.0 * (soft_plus(0.1) ** 2 - other) - q[i], rel=1e-12)
    assert m == pytest.approx(5000.0 * 0.01 - q[i], rel=0.08)  # smoothing adds e^2/4 to f+ at 0.1 rad
    assert m > 0


def test_smooth_and_ad_matches_central_differences(params):
    n = params.lower.size
    qs, qds = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    m = pmom.passive_moments(qs, qds, params)
    jac = ca.Function("j", [qs], [ca.jacobian(m, qs)])
    fn = ca.Function("f", [qs], [m])
    i = params.index("ankle_angle_l")
    h = 1e-6
    for offset in (-0.05, -1e-3, 0.0, 1e-3, 0.05):
        q = np.zeros(n)
        q[i] = params.upper[i] + offset
        e = np.zeros(n)
        e[i] = h
        fd = (float(fn(q + e)[i]) - float(fn(q - e)[i])) / (2 * h)
        ad = float(jac(q)[i, i])
        assert ad == pytest.approx(fd, rel=1e-6, abs=1e-6)
        # analytic: -k_q d/dq [f+(q - q_max)^2 - f+(q_min - q)^2] - k_lin,
        # with f+'(x) = (1 + x / sqrt(x^2 + e^2)) / 2
        x, y = offset, params.lower[i] - q[i]
        expected = (-5000.0 * 2 * soft_plus(x) * 0.5 * (1 + x / math.sqrt(x * x + E * E))
                    - 5000.0 * 2 * soft_plus(y) * 0.5 * (1 + y / math.sqrt(y * y + E * E)) - 1.0)
        assert ad == pytest.approx(expected, rel=1e-9)
    # stiffness grows continuously through the bound
    slopes = [float(jac(np.where(np.arange(n) == i, params.upper[i] + d, 0.0))[i, i])
              for d in np.linspace(-0.1, 0.1, 41)]
    assert np.all(np.diff(slopes) < 0)


def test_damping_term(params):
    p = params.with_values("elbow_flex_r", damping=2.0)
    i = p.index("elbow_flex_r")
    q = np.zeros(p.lower.size)
    q[i] = 1.0
    qd = np.zeros_like(q)
    qd[i] = 0.5
    assert moments(p, q, qd)[i] - moments(p, q)[i] == pytest.approx(-1.0, rel=1e-12)
    assert moments(params, q, qd)[i] == pytest.approx(moments(params, q)[i], rel=1e-12)


def test_prosthesis(params):
    p = pmom.prosthesis_passive(params, side="r")
    i = p.index("ankle_angle_r")
    assert (p.k_quadratic[i], p.k_linear[i], p.damping[i], p.linear_reference[i]) == (1.0, 600.0, 15.0, 0.0)
    for name in ("mtp_angle_r", "subtalar_angle_r"):
        j = p.index(name)
        assert (p.k_quadratic[j], p.k_linear[j], p.damping[j]) == (1.0, 5000.0, 0.0)
    # nothing else changes
    changed = {p.index(n) for n in ("ankle_angle_r", "mtp_angle_r", "subtalar_angle_r")}
    for k in range(p.lower.size):
        if k not in changed:
            assert (p.k_quadratic[k], p.k_linear[k], p.damping[k]) == \
                (params.k_quadratic[k], params.k_linear[k], params.damping[k])
    q = np.zeros(p.lower.size)
    qd = np.zeros_like(q)
    q[i], qd[i] = 0.1, 0.5
    j = p.index("mtp_angle_r")
    q[j] = -0.02
    m = moments(p, q, qd)
    assert m[i] == pytest.approx(-600.0 * 0.1 - 15.0 * 0.5, abs=1e-3)
    assert m[j] == pytest.approx(5000.0 * 0.02, abs=1e-3)
    # the disabled quadratic spring is weak even far outside the range
    q[i] = p.upper[i] + 0.5
    tail = soft_plus(p.lower[i] - q[i]) ** 2
    assert moments(p, q)[i] == pytest.approx(-600.0 * q[i] - 1.0 * (soft_plus(0.5) ** 2 - tail), rel=1e-12)
    # the original parameters are untouched (frozen, copied arrays)
    assert params.k_linear[i] == 1.0
    with pytest.raises(KeyError):
        pmom.prosthesis_passive(params, side="r", ankle="no_such_joint")


def test_parameter_validation(params):
    with pytest.raises(ValueError, match="lower < upper"):
        params.with_values("knee_angle_r", lower=1.0, upper=0.5)
    with pytest.raises(ValueError, match="k_linear"):
        params.with_values("knee_angle_r", k_linear=-1.0)
    with pytest.raises(ValueError):
        params.lower[0] = 3.0  # read-only
