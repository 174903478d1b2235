"""Collocation schemes on tiny systems with hand-derived values and a known optimum."""

import casadi as ca
import numpy as np
import pytest

from gaitstudy.ocp.problem import GaitProblem
from gaitstudy.model.gait2d import planar_collocation_spec
from gaitstudy.ocp.transcription import DecisionLayout, Periodicity, collocate


def scalar_periodicity():
    return Periodicity.of(planar_collocation_spec("torques"), half_cycle=False)  # speed 0: S(x) = x


def test_backward_euler_defects_and_jacobian_by_hand():
    """1-DOF xdot = u: defect_i = (x_i - x_i-1)/h - u_i with x_-1 = x_N-1 (period T = 0.3, N = 3)."""
    prob = GaitProblem(nodes=4, scheme="backward_euler")
    X = ca.SX.sym("X", 1, 4)
    U = ca.SX.sym("U", 1, 4)
    Xc, Xd, Uc, extra = collocate(prob, scalar_periodicity(), X, U, None, 0.4, 0.0)
    defects = ca.vec(Xd - Uc)
    f = ca.Function("d", [X, U], [defects, ca.jacobian(defects, X)])
    x = np.array([[1.0, 2.0, 4.0, 3.0]])
    u = np.array([[0.5, 1.0, 2.0, 3.0]])
    d, jac = (np.asarray(v) for v in f(x, u))
    h = 0.1
    expected = [(1.0 - 3.0) / h - 0.5, (2.0 - 1.0) / h - 1.0, (4.0 - 2.0) / h - 2.0, (3.0 - 4.0) / h - 3.0]
    assert d.ravel() == pytest.approx(expected)
    hand = np.array([[1, 0, 0, -1], [-1, 1, 0, 0], [0, -1, 1, 0], [0, 0, -1, 1]]) / h
    assert jac == pytest.approx(hand)
    assert extra == []


def test_midpoint_and_trapezoid_points_by_hand():
    X = np.array([[1.0, 2.0, 4.0, 3.0]])
    U = np.array([[0.5, 1.0, 2.0, 3.0]])
    V = np.array([[10.0, 20.0, 30.0, 40.0]])
    mid = collocate(GaitProblem(nodes=4, scheme="midpoint"), scalar_periodicity(), ca.DM(X), ca.DM(U),
                    None, 0.4, 0.0)
    assert np.asarray(mid[0]).ravel() == pytest.approx([2.0, 1.5, 3.0, 3.5])
    trap = collocate(GaitProblem(nodes=4, scheme="trapezoid"), scalar_periodicity(), ca.DM(X), ca.DM(U),
                     ca.DM(V), 0.4, 0.0)
    # x_i - x_i-1 - h (v_i + v_i-1) / 2
    assert np.asarray(trap[3][0]).ravel() == pytest.approx([-2 - 0.1 * 25, 1 - 0.1 * 15, 2 - 0.1 * 25, -1 - 0.1 * 35])
    assert np.asarray(trap[1]) == pytest.approx(V)


def test_periodicity_shift_and_mirror():
    per = Periodicity.of(planar_collocation_spec("torques"), half_cycle=True)
    x = ca.DM(np.arange(18.0))
    y = np.asarray(per.forward(x, 0.5)).ravel()
    assert y[0] == 0.5 and y[1] == 1.0 and y[2] == 2.0
    assert list(y[3:9]) == [6, 7, 8, 3, 4, 5]  # legs swapped
    assert np.asarray(per.backward(per.forward(x, 0.5), 0.5)).ravel() == pytest.approx(np.arange(18.0))


def periodic_tracking_optimum(scheme: str, nodes: int, weight: float = 0.05, period: float = 1.0):
    """Discretised optimum of min mean((x - sin wt)^2) + w mean(u^2), xdot = -x + u, periodic."""
    prob = GaitProblem(nodes=nodes, scheme=scheme)
    lay = DecisionLayout(nx=1, nu=1, nodes=nodes, has_derivatives=scheme == "trapezoid")
    z = ca.MX.sym("z", lay.size)
    X, U, V, T = lay.unpack(z)
    Xc, Xd, Uc, extra = collocate(prob, scalar_periodicity(), X, U, V, period, 0.0)
    offset = -0.5 if scheme == "midpoint" else 0.0
    t = (np.arange(nodes) + offset) * period / nodes
    ref = np.sin(2 * np.pi * t / period)[None, :]
    cost = ca.sumsqr(Xc - ref) / nodes + weight * ca.sumsqr(Uc) / nodes
    g = ca.vertcat(ca.vec(Xd + Xc - Uc), *extra)
    solver = ca.nlpsol("s", "ipopt", {"x": z, "f": cost, "g": g},
                       {"ipopt.print_level": 0, "print_time": False, "ipopt.tol": 1e-12})
    lo = np.full(lay.size, -np.inf)
    lo[-1] = period
    hi = -lo
    hi[-1] = period
    res = solver(x0=np.zeros(lay.size), lbg=0, ubg=0, lbx=lo, ubx=hi)
    return float(res["f"])


@pytest.mark.parametrize("scheme, order", [("backward_euler", 1), ("midpoint", 2), ("trapezoid", 2)])
def test_convergence_order_against_known_optimum(scheme, order):
    """Closed form (one Fourier harmonic, u = (i w + 1) x): x* = Re[e^{iwt} / (i (1 + W (1 + w^2)))],
    J* = W (1 + w^2) / (2 (1 + W (1 + w^2)))."""
    weight, omega = 0.05, 2 * np.pi
    k = weight * (1 + omega ** 2)
    exact = k / (2 * (1 + k))
    errors = [abs(periodic_tracking_optimum(scheme, n, weight) - exact) for n in (20, 40, 80)]
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert errors[-1] < 0.02 * exact
    assert np.all(np.abs(rates - order) < 0.3)
