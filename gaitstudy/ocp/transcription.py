"""Decision-vector layout and collocation schemes for periodic gait.

Dimensions: N collocation points (``problem.nodes``), n_x states, n_u controls.
Decision vector z (all column-major, one column per point i = 0..N-1):
  z = [ vec(X) (n_x N) | vec(U) (n_u N) | vec(V) (n_x N, trapezoid only) | T (1) ]
T is the duration of the full gait cycle; the simulated interval is T (full cycle) or T/2 (half cycle
with left/right symmetry), with step h = interval / N.  Point i is at cycle phase i h / T.

Periodicity closes the trajectory through the map S from the state at the interval's start to the state
one interval later: S(x) = x + [d, 0, ...] (full cycle) or mirror(x) + [d, 0, ...] (half cycle, eq 6.31),
with d = speed * interval.  The point before 0 is x_-1 = S^-1(x_N-1).

Dynamics at each point i (f(x, xdot, u) = 0, eq 2.10):
  backward_euler (eq 2.16): f(x_i, (x_i - x_i-1)/h, u_i)
  midpoint:                 f((x_i + x_i-1)/2, (x_i - x_i-1)/h, u_i)   (u piecewise constant)
  trapezoid:                f(x_i, v_i, u_i) and x_i - x_i-1 - h (v_i + v_i-1)/2 = 0
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..model.interface import CollocationSpec
from .problem import GaitProblem


@dataclass(frozen=True)
class DecisionLayout:
    """Sizes and slices of z (see module docstring)."""

    nx: int
    nu: int
    nodes: int
    has_derivatives: bool

    @property
    def slices(self) -> dict[str, slice]:
        n = self.nodes
        sx, su = self.nx * n, self.nu * n
        sv = sx if self.has_derivatives else 0
        return {"X": slice(0, sx), "U": slice(sx, sx + su), "V": slice(sx + su, sx + su + sv),
                "T": slice(sx + su + sv, sx + su + sv + 1)}

    @property
    def size(self) -> int:
        return self.slices["T"].stop

    def unpack(self, z):
        """(X, U, V or None, T) from z (numpy or CasADi)."""
        s = self.slices
        shape = (self.nx, self.nodes)
        reshape = np.reshape if isinstance(z, np.ndarray) else ca.reshape
        order = {"order": "F"} if isinstance(z, np.ndarray) else {}
        X = reshape(z[s["X"]], shape, **order)
        U = reshape(z[s["U"]], (self.nu, self.nodes), **order)
        V = reshape(z[s["V"]], shape, **order) if self.has_derivatives else None
        return X, U, V, z[s["T"]]

    def pack(self, X, U, V, T) -> np.ndarray:
        parts = [np.asarray(X).ravel(order="F"), np.asarray(U).ravel(order="F")]
        if self.has_derivatives:
            parts.append(np.asarray(V).ravel(order="F"))
        return np.concatenate(parts + [np.atleast_1d(float(T))])


class Periodicity:
    """The map S (and its inverse) between the start of one simulated interval and the next: the
    forward translation d on entry ``forward_index``; for a half cycle first the mirror map,
    x -> sign * x[perm] (``sign`` None: all +1), an involution."""

    def __init__(self, forward_index: int = 0, state_perm=None, control_perm=None,
                 state_sign=None, control_sign=None):
        self.forward_index = forward_index
        self.state_perm, self.control_perm = state_perm, control_perm
        self.state_sign, self.control_sign = state_sign, control_sign

    @classmethod
    def of(cls, spec: CollocationSpec, half_cycle: bool) -> "Periodicity":
        """The periodicity of a model (its `CollocationSpec`) for a full or a half cycle."""
        if not half_cycle:
            return cls(spec.forward_index)
        if spec.mirror_x is None:
            raise ValueError("a half cycle needs a model with a left/right mirror map")
        return cls(spec.forward_index, np.array(spec.mirror_x), np.array(spec.mirror_u),
                   spec.mirror_x_sign, spec.mirror_u_sign)

    def _shift(self, x, d):
        """x + d e_k (the forward translation acts on the forward coordinate, e.g. the hip x)."""
        unit = np.zeros((x.shape[0], 1))
        unit[self.forward_index] = 1.0
        return x + d * unit

    @staticmethod
    def _permute(x, perm, sign=None):
        if perm is None:
            return x
        x = x[perm.tolist()]
        return x if sign is None else x * np.asarray(sign, dtype=float).reshape(-1, 1)

    def forward(self, x, d):
        """S(x) = mirror(x) + [d, 0, ...]."""
        return self._shift(self._permute(x, self.state_perm, self.state_sign), d)

    def backward(self, x, d):
        """S^-1(x): undo the shift, then mirror (an involution)."""
        return self._permute(self._shift(x, -d), self.state_perm, self.state_sign)

    def next_control(self, u):
        """The controls at the start of the next interval (mirrored for a half cycle)."""
        return self._permute(u, self.control_perm, self.control_sign)


def cycle_fraction(cycle: str) -> float:
    """Simulated interval as a fraction of the gait cycle: 1 ('full') or 0.5 ('half')."""
    return 1.0 if cycle == "full" else 0.5


def interval_fraction(problem: GaitProblem) -> float:
    return cycle_fraction(problem.cycle)


def point_phases(nodes: int, scheme: str, cycle: str) -> np.ndarray:
    """Cycle phase of each collocation point (midpoint: halfway between points)."""
    offset = -0.5 if scheme == "midpoint" else 0.0
    return (np.arange(nodes) + offset) * cycle_fraction(cycle) / nodes


def collocation_phases(problem: GaitProblem) -> np.ndarray:
    return point_phases(problem.nodes, problem.scheme, problem.cycle)


def step_and_previous(problem: GaitProblem, per: Periodicity, X, T, speed):
    """Step h and the states one step earlier (x_-1 = S^-1(x_N-1) closes the cycle)."""
    n = problem.nodes
    interval = T * interval_fraction(problem)
    x_prev = ca.horzcat(per.backward(X[:, n - 1], speed * interval), X[:, :n - 1])
    return interval / n, x_prev


def collocate(problem: GaitProblem, per: Periodicity, X, U, V, T, speed):
    """Collocation-point states, derivatives and controls, plus the trapezoid integration defects.

    Returns (Xc, Xdotc, Uc, extra) with extra = [] unless the scheme is trapezoid.
    """
    n = problem.nodes
    h, x_prev = step_and_previous(problem, per, X, T, speed)
    if problem.scheme == "backward_euler":
        return X, (X - x_prev) / h, U, []
    if problem.scheme == "midpoint":
        return (X + x_prev) / 2, (X - x_prev) / h, U, []
    v_prev = ca.horzcat(per.backward(V[:, n - 1], 0.0), V[:, :n - 1])
    defects = X - x_prev - h * (V + v_prev) / 2
    return X, V, U, [ca.vec(defects)]
