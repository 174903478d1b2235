"""Periodic cubic interpolation (numpy only: scipy.interpolate would add 0.34 s to every worker's start).

Knots x_0 < ... < x_n with values y_0..y_n, y_n = y_0, spacings h_i = x_{i+1} - x_i.  The second
derivatives M_i (M_n = M_0) solve the cyclic system, indices mod n,

  h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 ((y_{i+1} - y_i) / h_i - (y_i - y_{i-1}) / h_{i-1}),

and on [x_i, x_{i+1}], with a = x_{i+1} - t, b = t - x_i,

  S(t) = (M_i a^3 + M_{i+1} b^3) / (6 h_i) + (y_i / h_i - M_i h_i / 6) a + (y_{i+1} / h_i - M_{i+1} h_i / 6) b,

continued with period x_n - x_0 outside the knots: the spline of scipy's CubicSpline(bc_type='periodic').
"""

from __future__ import annotations

import numpy as np


def periodic_cubic(x, y, t, axis: int = -1) -> np.ndarray:
    """The periodic cubic spline through (``x``, ``y``) (y's last entry along ``axis`` equal to its
    first) at ``t``; the result has ``t``'s shape in place of ``axis``."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    axis %= y.ndim
    y = np.moveaxis(y, axis, 0)
    if x.ndim != 1 or x.size < 4 or y.shape[0] != x.size or np.any(np.diff(x) <= 0):
        raise ValueError("periodic_cubic needs at least 4 increasing knots and one value per knot")
    if not np.allclose(y[0], y[-1]):
        raise ValueError("periodic_cubic needs the last value equal to the first")
    n = x.size - 1
    h = np.diff(x)
    slope = np.diff(y, axis=0) / h.reshape(-1, *[1] * (y.ndim - 1))
    system = np.zeros((n, n))
    for i in range(n):
        system[i, (i - 1) % n] += h[i - 1]
        system[i, i] += 2.0 * (h[i - 1] + h[i])
        system[i, (i + 1) % n] += h[i]
    M = np.linalg.solve(system, 6.0 * (slope - np.roll(slope, 1, axis=0)).reshape(n, -1)).reshape(slope.shape)
    M = np.concatenate([M, M[:1]])
    t = np.asarray(t, dtype=float)
    period = x[-1] - x[0]
    u = x[0] + np.mod(t - x[0], period)
    i = np.clip(np.searchsorted(x, u, side="right") - 1, 0, n - 1)
    a, b, hi = x[i + 1] - u, u - x[i], h[i]
    shape = (*t.shape, *[1] * (y.ndim - 1))
    a, b, hi = a.reshape(shape), b.reshape(shape), hi.reshape(shape)
    value = ((M[i] * a**3 + M[i + 1] * b**3) / (6.0 * hi) + (y[i] / hi - M[i] * hi / 6.0) * a
             + (y[i + 1] / hi - M[i + 1] * hi / 6.0) * b)
    return np.moveaxis(value, list(range(t.ndim)), list(range(axis, axis + t.ndim)))
