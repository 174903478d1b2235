"""OpenSim transform functions: Constant, LinearFunction and SimmSpline (values, end conditions,
extrapolation, AD derivatives), for floats, numpy arrays and CasADi."""

import casadi as ca
import numpy as np
import pytest

from gaitstudy.model.osim.elements import Constant, LinearFunction, SimmSpline
from gaitstudy.model.osim.functions import evaluate, spline_coefficients

# knots of the Hamner knee's translation1 (irregular spacing)
KNEE_X = (-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.197344, 0.337395,
          0.490178, 1.52146, 2.0944)
KNEE_Y = (-0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031, -0.005227, -0.005435, -0.005574,
          -0.005435, -0.00525)
KNEE = SimmSpline(KNEE_X, KNEE_Y)


def derivatives(function):
    """SX Function x -> (f, f', f'') by AD."""
    x = ca.SX.sym("x")
    f = evaluate(function, x)
    df = ca.gradient(f, x)
    return ca.Function("d", [x], [f, df, ca.gradient(df, x)])


def column(values):
    return np.asarray(values, dtype=float).ravel()


def test_constant_and_linear_for_every_argument_type():
    assert evaluate(Constant(2.5)) == 2.5
    assert evaluate(Constant(2.5), 7.0) == 2.5
    np.testing.assert_array_equal(evaluate(Constant(2.5), np.zeros((2, 3))), np.full((2, 3), 2.5))
    assert float(ca.DM(ca.Function("c", [x := ca.SX.sym("x")], [evaluate(Constant(2.5), x)])(1.0))) == 2.5
    line = LinearFunction(slope=-2.0, intercept=0.5)
    assert evaluate(line, 1.5) == pytest.approx(-2.5, abs=0)
    np.testing.assert_allclose(evaluate(line, np.array([0.0, 1.0])), [0.5, -1.5])
    assert float(evaluate(line, ca.DM(3.0))) == -5.5
    mx = ca.MX.sym("m")
    assert float(ca.Function("f", [mx], [evaluate(line, mx)])(-1.0)) == 2.5


@pytest.mark.parametrize("spline", [KNEE, SimmSpline((0.0, 0.3, 1.5), (1.0, -2.0, 0.5)),
                                    SimmSpline((0.0, 1.0), (3.0, 1.0)),
                                    SimmSpline((-1.0, 0.0, 0.2, 2.0), (0.0, 1.0, 0.0, 4.0))])
def test_spline_is_exact_at_knots_in_numpy_and_casadi(spline):
    f = derivatives(spline)
    for x, y in zip(spline.x, spline.y):
        assert evaluate(spline, x) == pytest.approx(y, rel=0, abs=1e-15)
        assert float(f(x)[0]) == pytest.approx(y, rel=0, abs=1e-15)
    np.testing.assert_allclose(evaluate(spline, np.array(spline.x)), spline.y, rtol=0, atol=1e-15)


def test_spline_is_c2_inside_and_has_openSim_end_conditions():
    """The three properties that define OpenSim's (Forsythe-Malcolm-Moler) spline uniquely:
    interpolation (test above), continuity of f' and f'' at interior knots, and a third derivative
    on the end intervals equal to that of the cubic through the four end knots."""
    x, y = np.array(KNEE_X), np.array(KNEE_Y)
    b, c, d = spline_coefficients(KNEE)
    h = np.diff(x)
    np.testing.assert_allclose(b[:-1] + 2 * c[:-1] * h + 3 * d[:-1] * h ** 2, b[1:], rtol=0, atol=1e-13)
    np.testing.assert_allclose(2 * c[:-1] + 6 * d[:-1] * h, 2 * c[1:], rtol=0, atol=1e-12)

    def third_divided_difference(xs, ys):
        return np.polyfit(xs, ys, 3)[0]  # leading coefficient of the interpolating cubic

    assert 6 * d[0] == pytest.approx(6 * third_divided_difference(x[:4], y[:4]), rel=1e-9)
    assert 6 * d[-2] == pytest.approx(6 * third_divided_difference(x[-4:], y[-4:]), rel=1e-9)
    # the AD derivatives agree on both sides of each interior knot
    f = derivatives(KNEE)
    for knot in x[1:-1]:
        left, right = (np.array([float(v) for v in f(knot + s)]) for s in (-1e-9, 1e-9))
        np.testing.assert_allclose(left[1:], right[1:], rtol=0, atol=1e-6)


def test_spline_reproduces_cubic_data_and_extrapolates_linearly():
    """Cubic data give back the cubic inside the knots (the end conditions are exact for cubics);
    outside, OpenSim continues with the end slope (value linear, second derivative zero)."""
    xs = np.array([-1.0, -0.4, 0.1, 0.5, 1.7, 2.0])
    cubic = np.poly1d([0.7, -1.2, 0.3, 2.0])
    spline = SimmSpline(tuple(xs), tuple(cubic(xs)))
    f = derivatives(spline)
    inside = np.linspace(-1.0, 2.0, 31)
    np.testing.assert_allclose(evaluate(spline, inside), cubic(inside), rtol=0, atol=1e-12)
    for t in inside[1:-1]:
        value, slope, curvature = (float(v) for v in f(t))
        assert value == pytest.approx(cubic(t), abs=1e-12)
        assert slope == pytest.approx(cubic.deriv()(t), abs=1e-11)
        assert curvature == pytest.approx(cubic.deriv(2)(t), abs=1e-10)
    for t, end in ((-1.8, -1.0), (3.1, 2.0)):
        expected = cubic(end) + (t - end) * cubic.deriv()(end)
        assert evaluate(spline, t) == pytest.approx(expected, abs=1e-12)
        value, slope, curvature = (float(v) for v in f(t))
        assert value == pytest.approx(expected, abs=1e-12)
        assert slope == pytest.approx(cubic.deriv()(end), abs=1e-11)
        assert curvature == 0.0
    # at the end knots themselves OpenSim's second derivative is the spline's (2 c), not zero
    assert float(f(-1.0)[2]) == pytest.approx(cubic.deriv(2)(-1.0), abs=1e-10)
    assert float(f(2.0)[2]) == pytest.approx(cubic.deriv(2)(2.0), abs=1e-10)


def test_three_knots_give_the_parabola_and_two_knots_the_line():
    parabola = np.poly1d(np.polyfit([0.0, 0.3, 1.5], [1.0, -2.0, 0.5], 2))
    three = SimmSpline((0.0, 0.3, 1.5), (1.0, -2.0, 0.5))
    t = np.linspace(0.0, 1.5, 16)
    np.testing.assert_allclose(evaluate(three, t), parabola(t), rtol=0, atol=1e-13)
    assert evaluate(three, 2.5) == pytest.approx(0.5 + 1.0 * parabola.deriv()(1.5), abs=1e-13)
    assert evaluate(three, -1.0) == pytest.approx(1.0 - 1.0 * parabola.deriv()(0.0), abs=1e-13)
    two = SimmSpline((1.0, 3.0), (3.0, 1.0))
    np.testing.assert_allclose(evaluate(two, np.array([-1.0, 1.0, 2.0, 5.0])), [5.0, 3.0, 2.0, -1.0], atol=1e-15)
    f = derivatives(two)
    assert [float(v) for v in f(7.0)] == pytest.approx([-3.0, -1.0, 0.0])


def test_linear_data_are_reproduced_everywhere():
    xs = (0.0, 0.1, 0.5, 0.55, 2.0)
    spline = SimmSpline(xs, tuple(3.0 * x - 1.0 for x in xs))
    t = np.linspace(-2.0, 4.0, 61)
    np.testing.assert_allclose(evaluate(spline, t), 3.0 * t - 1.0, rtol=0, atol=1e-13)


def test_casadi_numpy_and_float_agree_everywhere():
    t = np.concatenate([np.linspace(-3.0, 3.0, 241), KNEE_X])
    f = derivatives(KNEE)
    numeric = evaluate(KNEE, t)
    sx = column(f.map(t.size)(t.reshape(1, -1))[0])
    mx_arg = ca.MX.sym("x")
    mx = column(ca.Function("m", [mx_arg], [evaluate(KNEE, mx_arg)]).map(t.size)(t.reshape(1, -1)))
    floats = np.array([evaluate(KNEE, float(v)) for v in t])
    np.testing.assert_allclose(sx, numeric, rtol=0, atol=1e-15)
    np.testing.assert_allclose(mx, numeric, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(floats, numeric)


def test_spline_derivatives_match_finite_differences():
    f = derivatives(KNEE)
    for t in (-2.5, -1.9, -0.3, 0.25, 1.0, 2.05, 2.4):
        h = 1e-5
        value, slope, curvature = (float(v) for v in f(t))
        fd1 = (evaluate(KNEE, t + h) - evaluate(KNEE, t - h)) / (2 * h)
        fd2 = (evaluate(KNEE, t + h) - 2 * value + evaluate(KNEE, t - h)) / h ** 2
        assert slope == pytest.approx(fd1, abs=1e-9)
        assert curvature == pytest.approx(fd2, abs=1e-5)


def test_bad_splines_are_refused():
    with pytest.raises(ValueError, match="increasing"):
        spline_coefficients(SimmSpline((0.0, 1.0, 1.0), (0.0, 1.0, 2.0)))
    with pytest.raises(ValueError, match="at least 2"):
        spline_coefficients(SimmSpline((0.0,), (1.0,)))
