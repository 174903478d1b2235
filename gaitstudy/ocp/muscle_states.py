"""Muscle states from measured joint angles and moments (dissertation section 5.2.1, step 2).

Given one average gait cycle (joint angles θ, angular velocities θ̇ and moments M_winter of the six
joints, at N points of a periodic grid, duration T), find the stimulations u, activations a and
normalised contractile-element lengths l_CE of the planar model's 16 muscles that solve

  minimise   (1/T) ∫ Σ_i a_i² dt  ≈  (1/N) Σ_k Σ_i a_ik²                          (eq 5.7)
  subject to F_SEE(θ, l_CE) − F_CE(a, l_CE, v_CE) − β v_CE − F_PEE(l_CE) = 0        (eq 5.8, Fiso)
             ȧ − (u − a)(c1 u + c2) = 0                                             (eq 5.9, 1/s)
             D F_SEE (+ M_passive(θ, θ̇) with ``passive_moments``) − M_winter = 0      (eq 5.10, N m)
             u(T) = u(0), a(T) = a(0), l_CE(T) = l_CE(0)   (periodic grid)

by backward Euler (eq 2.16): at point k the derivatives are (x_k − x_k−1)/h, x_−1 = x_N−1, h = T/N.
The muscle rows are the gait model's own (``Gait2D.dynamics`` rows 18..49 with the measured angles in
the state), the moments its ``muscle_forces`` and ``joint_moments`` outputs, so the muscles are exactly
those of the predictive problems.  Eq 5.10 as written has the muscle moments D F_SEE only; the
model's passive range-of-motion moments (small inside the joint ranges) are added with
``passive_moments=True``, which is what a predictive solution's own moments contain.  Moment rows are
divided by the body mass (N m/kg) for IPOPT.

A failed solve returns ``success=False`` with IPOPT's status; nothing raises for a bad fit.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..model import layout
from ..model.gait2d import Gait2D
from .problem import SolverSettings

#: Initial activations and stimulations of the guess (l_CE from slack tendons, see guess_states).
GUESS_ACTIVATION = 0.05
#: Bounds of the normalised fibre length (the predictive problems' state bounds).
LCE_BOUNDS = (0.2, 2.5)


@dataclass(frozen=True)
class MeasuredCycle:
    """One periodic cycle at N points (phase k/N, closing point excluded): joint angles (rad),
    angular velocities (rad/s) and net joint moments (N m) of layout.JOINTS (6, N), in the model's
    conventions (hip flexion, knee extension, ankle dorsiflexion positive; moment on the distal
    segment, CCW +); duration (s) and walking speed (m/s)."""

    angles_rad: np.ndarray
    velocities_rad_per_s: np.ndarray
    moments_nm: np.ndarray
    duration_s: float
    speed_m_per_s: float

    def __post_init__(self) -> None:
        shapes = {a.shape for a in (self.angles_rad, self.velocities_rad_per_s, self.moments_nm)}
        if len(shapes) != 1 or next(iter(shapes))[0] != layout.NJ:
            raise ValueError(f"angles, velocities and moments need equal shapes ({layout.NJ}, N), got "
                             f"{sorted(shapes)}")
        if not self.duration_s > 0 or not self.speed_m_per_s > 0:
            raise ValueError("duration_s and speed_m_per_s must be positive")

    @property
    def nodes(self) -> int:
        return self.angles_rad.shape[1]


@dataclass(frozen=True)
class MuscleStates:
    """The solve's outcome: status/success/iterations/wall time/objective (mean Σa²); U, A, LCE
    (16, N: stimulation, activation, l_CE in Lceopt); ``signals``: the model outputs at the points
    (ce_forces, force_length, lce_m, vce_m_per_s, activations, muscle_forces, joint_moments) and
    ``controls`` (u), each (rows, N); ``moment_error_nm`` the largest |model moment − M_winter|;
    ``build_time_s`` the time to build the NLP and its solver, ``wall_time_s`` IPOPT's."""

    status: str
    success: bool
    iterations: int
    wall_time_s: float
    objective: float
    U: np.ndarray
    A: np.ndarray
    LCE: np.ndarray
    signals: dict
    moment_error_nm: float
    step_s: float
    build_time_s: float


def _states(cycle: MeasuredCycle, lce, act):
    """Model states x (nx, N): q = [0, 0, 0, joint angles], qdot = [0, 0, 0, joint velocities]."""
    zeros = np.zeros((3, cycle.nodes))
    parts = (zeros, cycle.angles_rad, zeros, cycle.velocities_rad_per_s, lce, act)
    return ca.vertcat(*parts) if isinstance(lce, ca.MX) else np.vstack(parts)


def _previous(x):
    """Columns shifted by one point around the periodic grid (x_k−1, x_−1 = x_N−1)."""
    return ca.horzcat(x[:, -1], x[:, :-1])


def _muscle_moments(model: Gait2D, forces, p):
    """D F_SEE (6, N) from muscle forces (16, N): per side and joint, Σ moment arm × force."""
    blocks = model.param_layout.unpack(np.asarray(p, dtype=float))
    rows = []
    for side in layout.SIDES:
        sl = layout.side_slice(side)
        for joint in ("hip", "knee", "ankle"):
            rows.append(ca.mtimes(ca.DM(blocks[f"arm_{joint}_m"][sl]).T, forces[sl, :]))
    return ca.vertcat(*rows)


def guess_states(model: Gait2D, cycle: MeasuredCycle) -> tuple[np.ndarray, np.ndarray]:
    """(l_CE, a) of the initial guess: slack tendons in the measured pose, a = GUESS_ACTIVATION.
    (A static optimisation of the forces at each point as the guess, measured on the round-trip
    gait, took more iterations and twice ended infeasible.)"""
    x = np.asarray(_states(cycle, np.ones((layout.NM, cycle.nodes)), np.zeros((layout.NM, cycle.nodes))))
    lce = np.column_stack([model.slack_fibre_lengths(x[:, k]) for k in range(cycle.nodes)])
    return lce, np.full_like(lce, GUESS_ACTIVATION)


def solve_muscle_states(model: Gait2D, cycle: MeasuredCycle, settings: SolverSettings = SolverSettings(),
                        passive_moments: bool = False) -> MuscleStates:
    """Solve eqs 5.7-5.10 (module docstring) for ``model`` (a muscle-driven Gait2D scaled to the
    subject) and the measured ``cycle``."""
    if not model.muscle_driven:
        raise ValueError("muscle states need the muscle-driven model")
    n, nm = cycle.nodes, layout.NM
    h = cycle.duration_s / n
    built = time.perf_counter()
    mass = model.params.body.total_mass_kg
    lce, act, u = (ca.MX.sym(name, nm, n) for name in ("lce", "a", "u"))
    x = _states(cycle, lce, act)
    xdot = ca.vertcat(ca.DM.zeros(2 * layout.NQ, n), (lce - _previous(lce)) / h, (act - _previous(act)) / h)
    p = ca.repmat(ca.DM(model.p0), 1, n)
    f = model.dynamics.map(n)(x, xdot, u, p)
    out = model.outputs.map(n)(x=x, xdot=xdot, u=u, p=p)
    moments = out["joint_moments"] if passive_moments else _muscle_moments(model, out["muscle_forces"], model.p0)
    contraction = f[layout.LCE, :]
    activation = f[layout.ACT, :] * h
    balance = (moments - cycle.moments_nm) / mass
    g = ca.veccat(contraction, activation, balance)
    w = ca.veccat(lce, act, u)
    objective = ca.sumsqr(act) / n
    solver = ca.nlpsol("muscle_states", "ipopt", {"x": w, "f": objective, "g": g},
                       {**settings.ipopt_options(), "expand": True})
    build = time.perf_counter() - built
    lce0, act0 = guess_states(model, cycle)
    u_lo, u_hi = model.control_bounds()
    lbw = np.concatenate([np.full(nm * n, LCE_BOUNDS[0]), np.zeros(nm * n), np.tile(u_lo, n)])
    ubw = np.concatenate([np.full(nm * n, LCE_BOUNDS[1]), np.tile(u_hi, n), np.tile(u_hi, n)])
    w0 = np.clip(np.concatenate([lce0.ravel(order="F"), act0.ravel(order="F"), act0.ravel(order="F")]),
                 lbw, ubw)
    start = time.perf_counter()
    res = solver(x0=w0, lbx=lbw, ubx=ubw, lbg=0, ubg=0)
    wall = time.perf_counter() - start
    stats = solver.stats()
    z = np.asarray(res["x"]).ravel()
    LCE, A, U = (z[k * nm * n:(k + 1) * nm * n].reshape((nm, n), order="F") for k in range(3))
    signal_fn = ca.Function("signals", [w], [out[k] for k in SIGNALS] + [moments])
    values = [np.asarray(v) for v in signal_fn(z)]
    signals = dict(zip(SIGNALS, values[:-1]), controls=U)
    return MuscleStates(status=stats["return_status"], success=bool(stats["success"]),
                        iterations=int(stats["iter_count"]), wall_time_s=wall, objective=float(res["f"]),
                        U=U, A=A, LCE=LCE, signals=signals,
                        moment_error_nm=float(np.abs(values[-1] - cycle.moments_nm).max()), step_s=h,
                        build_time_s=build)


#: Model outputs kept as signals of the solution (the metabolic models read them, outcomes.py).
SIGNALS = ("ce_forces", "force_length", "lce_m", "vce_m_per_s", "activations", "muscle_forces",
           "joint_moments")
