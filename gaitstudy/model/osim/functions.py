"""Evaluate the OpenSim functions of `elements.py` (Constant, LinearFunction, SimmSpline) at x, where
x is a float, a numpy array or a CasADi SX/MX/DM expression, with the numbers OpenSim gives.

SimmSpline follows OpenSim's `SimmSpline` (Common/SimmSpline.cpp, the Forsythe-Malcolm-Moler cubic
spline of SIMM):

- on [x_k, x_k+1] the value is y_k + b_k d + c_k d^2 + d_k d^3 with d = x - x_k, a cubic spline
  (C2 at the interior knots);
- end conditions, for 4 knots or more: the spline's third derivative on the first (last) interval
  equals that of the cubic through the first (last) four knots (six times their third divided
  difference); with 3 knots the third derivative is zero at both ends, so the spline is the parabola
  through the three points; with 2 knots it is the straight line through them;
- outside [x_0, x_n-1] OpenSim does not use the end cubics: it extrapolates linearly with the end
  slope, y_0 + (x - x_0) b_0 and y_n-1 + (x - x_n-1) b_n-1 (first derivative b, second derivative 0
  there: the function is C1, not C2, at the end knots, and OpenSim's derivatives say the same).

Knots must increase strictly (OpenSim would clamp shorter intervals to 1e-7 and carry on; this
module refuses them). The CasADi form is a chain of if_else over the intervals, differentiable by AD
twice with OpenSim's derivatives (`SimmSpline::calcDerivative`) wherever they are defined.
"""
from __future__ import annotations

from functools import lru_cache

import casadi as ca
import numpy as np

from gaitstudy.model.osim.elements import Constant, Function, LinearFunction, SimmSpline

CASADI_TYPES = (ca.SX, ca.MX, ca.DM)


@lru_cache(maxsize=None)
def spline_coefficients(spline: SimmSpline) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(b, c, d), each of length n, such that on [x_k, x_k+1] the spline is
    y_k + b_k d + c_k d^2 + d_k d^3 (d = x - x_k); b[-1] is the slope and 2 c[-1] the second
    derivative at the last knot, as OpenSim stores them."""
    x = np.asarray(spline.x, dtype=float)
    y = np.asarray(spline.y, dtype=float)
    n = x.size
    if n < 2 or y.size != n:
        raise ValueError(f"a SimmSpline needs at least 2 knots and as many y as x (got {n} x, {y.size} y)")
    h = np.diff(x)
    if np.any(h <= 0.0) or not np.all(np.isfinite(x)) or not np.all(np.isfinite(y)):
        raise ValueError(f"SimmSpline knots must be finite and strictly increasing: {spline.x}")
    slope = np.diff(y) / h
    if n == 2:
        return _frozen(np.full(2, slope[0]), np.zeros(2), np.zeros(2))
    # Unknowns s_k = (second derivative at x_k) / 6. Interior rows: continuity of the first derivative.
    a = np.zeros((n, n))
    rhs = np.zeros(n)
    for k in range(1, n - 1):
        a[k, k - 1], a[k, k], a[k, k + 1] = h[k - 1], 2.0 * (h[k - 1] + h[k]), h[k]
        rhs[k] = slope[k] - slope[k - 1]
    # End rows: s_1 - s_0 = h_0 * (third divided difference of the first four knots), likewise at
    # the right end; both differences are zero with three knots.
    a[0, 0], a[0, 1] = -h[0], h[0]
    a[n - 1, n - 2], a[n - 1, n - 1] = h[-1], -h[-1]
    if n > 3:
        second = np.diff(slope) / (x[2:] - x[:-2])  # second divided differences
        third_left = (second[1] - second[0]) / (x[3] - x[0])
        third_right = (second[-1] - second[-2]) / (x[-1] - x[-4])
        rhs[0] = h[0] ** 2 * third_left
        rhs[n - 1] = -h[-1] ** 2 * third_right
    s = np.linalg.solve(a, rhs)
    b = np.empty(n)
    b[:-1] = slope - h * (s[1:] + 2.0 * s[:-1])
    b[-1] = slope[-1] + h[-1] * (s[-2] + 2.0 * s[-1])
    d = np.empty(n)
    d[:-1] = (s[1:] - s[:-1]) / h
    d[-1] = d[-2]
    return _frozen(b, 3.0 * s, d)


def _frozen(*arrays):
    """Read-only arrays: the coefficients are cached and shared by every caller."""
    for arr in arrays:
        arr.setflags(write=False)
    return arrays


def evaluate(function: Function, x=None):
    """f(x). A Constant may be evaluated without x (a float comes back); otherwise the result has
    the type and shape of x (float for a float or int, numpy array for an array, CasADi for CasADi)."""
    if isinstance(function, Constant):
        if x is None:
            return float(function.value)
        if isinstance(x, CASADI_TYPES):
            return type(x)(ca.DM.ones(x.shape) * float(function.value))
        if np.ndim(x) == 0:
            return float(function.value)
        return np.full(np.shape(x), float(function.value))
    if x is None:
        raise ValueError(f"{type(function).__name__} needs an argument")
    if isinstance(function, LinearFunction):
        if not isinstance(x, CASADI_TYPES):
            x = _as_float_or_array(x)
        return function.slope * x + function.intercept
    if isinstance(function, SimmSpline):
        if isinstance(x, CASADI_TYPES):
            return _spline_casadi(function, x)
        return _spline_numpy(function, _as_float_or_array(x))
    raise TypeError(f"not an OpenSim function this module knows: {function!r}")


def _as_float_or_array(x):
    return float(x) if np.ndim(x) == 0 else np.asarray(x, dtype=float)


def _spline_numpy(spline: SimmSpline, x):
    knots = np.asarray(spline.x, dtype=float)
    values = np.asarray(spline.y, dtype=float)
    b, c, d = spline_coefficients(spline)
    xa = np.asarray(x, dtype=float)
    k = np.clip(np.searchsorted(knots, xa, side="right") - 1, 0, knots.size - 2)
    dx = xa - knots[k]
    inside = values[k] + dx * (b[k] + dx * (c[k] + dx * d[k]))
    out = np.where(xa < knots[0], values[0] + (xa - knots[0]) * b[0],
                   np.where(xa > knots[-1], values[-1] + (xa - knots[-1]) * b[-1], inside))
    return float(out) if np.ndim(x) == 0 else out


def _spline_casadi(spline: SimmSpline, x):
    knots = [float(v) for v in spline.x]
    values = [float(v) for v in spline.y]
    b, c, d = (list(map(float, arr)) for arr in spline_coefficients(spline))
    n = len(knots)
    if n == 2:  # OpenSim's two-knot spline is one straight line, inside and outside
        return values[0] + (x - knots[0]) * b[0]

    def cubic(k):
        dx = x - knots[k]
        return values[k] + dx * (b[k] + dx * (c[k] + dx * d[k]))

    out = cubic(n - 2)
    for k in range(n - 3, -1, -1):
        out = ca.if_else(x < knots[k + 1], cubic(k), out)
    out = ca.if_else(x > knots[-1], values[-1] + (x - knots[-1]) * b[-1], out)
    return ca.if_else(x < knots[0], values[0] + (x - knots[0]) * b[0], out)
