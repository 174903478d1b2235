"""ocp.periodic_spline against scipy's periodic CubicSpline, the spline it replaces."""

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from gaitstudy.ocp.periodic_spline import periodic_cubic


def _knots(rng, count):
    x = np.sort(np.append(rng.uniform(0.0, 1.0, count - 2), [0.0, 1.0]))
    y = rng.normal(size=(3, count))
    y[:, -1] = y[:, 0]
    return x, y


@pytest.mark.parametrize("count", [4, 11, 52])
def test_equals_scipy_on_uneven_knots_and_outside_them(count):
    x, y = _knots(np.random.default_rng(count), count)
    t = np.linspace(-1.3, 2.7, 57)
    np.testing.assert_allclose(periodic_cubic(x, y, t, axis=1),
                               CubicSpline(x, y, axis=1, bc_type="periodic")(t), rtol=0, atol=1e-13)
    np.testing.assert_allclose(periodic_cubic(x, y[0], t), CubicSpline(x, y[0], bc_type="periodic")(t),
                               rtol=0, atol=1e-13)
    np.testing.assert_allclose(periodic_cubic(x.copy(), y.T, t, axis=0).T, periodic_cubic(x, y, t, axis=1), atol=0)


def test_interpolates_and_has_periodic_first_and_second_derivatives():
    x, y = _knots(np.random.default_rng(1), 9)
    np.testing.assert_allclose(periodic_cubic(x, y[1], x), y[1], atol=1e-14)
    h = 1e-5
    f = periodic_cubic(x, y[1], 1.0 + h * np.arange(-2, 3))  # across the knot x_n = x_0 + 1
    np.testing.assert_allclose(f, periodic_cubic(x, y[1], h * np.arange(-2, 3)), atol=1e-12)  # periodic
    slope_left, slope_right = (3 * f[2] - 4 * f[1] + f[0]) / (2 * h), (-3 * f[2] + 4 * f[3] - f[4]) / (2 * h)
    curvature_left, curvature_right = (f[2] - 2 * f[1] + f[0]) / h**2, (f[4] - 2 * f[3] + f[2]) / h**2
    assert abs(slope_left - slope_right) < 1e-5 * max(1.0, abs(slope_left))
    assert abs(curvature_left - curvature_right) < 1e-2 * max(1.0, abs(curvature_left))


def test_refuses_unequal_ends_and_too_few_or_unsorted_knots():
    with pytest.raises(ValueError, match="last value"):
        periodic_cubic([0, 0.3, 0.6, 1], [0, 1, 2, 3], 0.5)
    with pytest.raises(ValueError, match="4 increasing knots"):
        periodic_cubic([0, 0.5, 1], [0, 1, 0], 0.5)
    with pytest.raises(ValueError, match="4 increasing knots"):
        periodic_cubic([0, 0.6, 0.3, 1], [0, 1, 2, 0], 0.5)
