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
from dataclasses import dataclass, replace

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


@dataclass(frozen=True)
class _Leg:
    """One leg's solve: IPOPT's status, success, iterations, wall time, objective and the leg's
    (8, N) l_CE, a and u."""

    status: str
    success: bool
    iterations: int
    wall_time_s: float
    build_time_s: float
    objective: float
    LCE: np.ndarray
    A: np.ndarray
    U: np.ndarray


def _solve_leg(model: Gait2D, cycle: MeasuredCycle, side: str, settings: SolverSettings,
               passive_moments: bool, guess: tuple[np.ndarray, np.ndarray]) -> _Leg:
    """Eqs 5.7-5.10 for the 8 muscles and 3 joints of one leg (the other leg's muscles held at the
    guess: no row of this leg depends on them)."""
    n, h = cycle.nodes, cycle.duration_s / cycle.nodes
    legs, joints = layout.side_slice(side), [layout.JOINTS.index(f"{j}_{side[0]}") for j in ("hip", "knee", "ankle")]
    built = time.perf_counter()
    lce0, act0 = guess
    leg_lce, leg_act, leg_u = (ca.MX.sym(name, layout.NLEG, n) for name in ("lce", "a", "u"))
    lce, act, u = ca.MX(ca.DM(lce0)), ca.MX(ca.DM(act0)), ca.MX(ca.DM(act0))
    lce[legs, :], act[legs, :], u[legs, :] = leg_lce, leg_act, leg_u
    x = _states(cycle, lce, act)
    xdot = ca.vertcat(ca.DM.zeros(2 * layout.NQ, n), (lce - _previous(lce)) / h, (act - _previous(act)) / h)
    p = ca.repmat(ca.DM(model.p0), 1, n)
    f = model.dynamics.map(n)(x, xdot, u, p)
    out = model.outputs.map(n)(x=x, xdot=xdot, u=u, p=p)
    moments = out["joint_moments"] if passive_moments else _muscle_moments(model, out["muscle_forces"], model.p0)
    rows = [layout.LCE.start + i for i in range(legs.start, legs.stop)]
    contraction = f[rows, :]
    activation = f[[layout.ACT.start + i for i in range(legs.start, legs.stop)], :] * h
    balance = (moments[joints, :] - cycle.moments_nm[joints]) / model.params.body.total_mass_kg
    w = ca.veccat(leg_lce, leg_act, leg_u)
    solver = ca.nlpsol(f"muscle_states_{side}", "ipopt",
                       {"x": w, "f": ca.sumsqr(leg_act) / n, "g": ca.veccat(contraction, activation, balance)},
                       {**settings.ipopt_options(), "expand": True})
    build = time.perf_counter() - built
    u_lo, u_hi = (bound[legs] for bound in model.control_bounds())
    nl = layout.NLEG * n
    lbw = np.concatenate([np.full(nl, LCE_BOUNDS[0]), np.zeros(nl), np.tile(u_lo, n)])
    ubw = np.concatenate([np.full(nl, LCE_BOUNDS[1]), np.tile(u_hi, n), np.tile(u_hi, n)])
    w0 = np.concatenate([lce0[legs].ravel(order="F"), act0[legs].ravel(order="F"), act0[legs].ravel(order="F")])
    start = time.perf_counter()
    res = solver(x0=np.clip(w0, lbw, ubw), lbx=lbw, ubx=ubw, lbg=0, ubg=0)
    wall = time.perf_counter() - start
    stats = solver.stats()
    z = np.asarray(res["x"]).ravel()
    LCE, A, U = (z[k * nl:(k + 1) * nl].reshape((layout.NLEG, n), order="F") for k in range(3))
    return _Leg(stats["return_status"], bool(stats["success"]), int(stats["iter_count"]), wall, build,
                float(res["f"]), LCE, A, U)


def _mirrored(cycle: MeasuredCycle) -> bool:
    """Whether the left leg's data are exactly the right leg's half a cycle later (an average cycle
    of both sides, lab/trial.py), so that the left leg's solution is the right one's shifted."""
    if cycle.nodes % 2:
        return False
    right = [layout.JOINTS.index(f"{j}_r") for j in ("hip", "knee", "ankle")]
    left = [layout.JOINTS.index(f"{j}_l") for j in ("hip", "knee", "ankle")]
    return all(np.array_equal(np.roll(a[right], cycle.nodes // 2, axis=1), a[left])
               for a in (cycle.angles_rad, cycle.velocities_rad_per_s, cycle.moments_nm))


def solve_muscle_states(model: Gait2D, cycle: MeasuredCycle, settings: SolverSettings = SolverSettings(),
                        passive_moments: bool = False) -> MuscleStates:
    """Solve eqs 5.7-5.10 (module docstring) for ``model`` (a muscle-driven Gait2D scaled to the
    subject) and the measured ``cycle``.  The problem separates into the two legs (the objective is a
    sum, every constraint belongs to one leg), so each leg is its own NLP; when the left leg's data
    are the right leg's half a cycle later (:func:`_mirrored`) the left solution is the right one
    shifted, exactly, and only the right leg is solved.  Status, success and iterations cover the
    solves made; the objective is the sum over both legs."""
    if not model.muscle_driven:
        raise ValueError("muscle states need the muscle-driven model")
    n, h = cycle.nodes, cycle.duration_s / cycle.nodes
    guess = guess_states(model, cycle)
    right = _solve_leg(model, cycle, "right", settings, passive_moments, guess)
    if _mirrored(cycle):
        shift = n // 2
        left = replace(right, iterations=0, wall_time_s=0.0, build_time_s=0.0, LCE=np.roll(right.LCE, shift, axis=1),
                       A=np.roll(right.A, shift, axis=1), U=np.roll(right.U, shift, axis=1))
    else:
        left = _solve_leg(model, cycle, "left", settings, passive_moments, guess)
    LCE, A, U = (np.vstack([getattr(right, k), getattr(left, k)]) for k in ("LCE", "A", "U"))
    x = _states(cycle, LCE, A)
    xdot = np.vstack([np.zeros((2 * layout.NQ, n)), (LCE - np.roll(LCE, 1, axis=1)) / h,
                      (A - np.roll(A, 1, axis=1)) / h])
    out = model.outputs.map(n)(x=x, xdot=xdot, u=U, p=np.tile(np.asarray(model.p0)[:, None], n))
    signals = {k: np.asarray(out[k]) for k in SIGNALS}
    moments = signals["joint_moments"] if passive_moments else \
        np.asarray(_muscle_moments(model, ca.DM(signals["muscle_forces"]), model.p0))
    legs = (right, left)
    failed = [leg for leg in legs if not leg.success]
    return MuscleStates(status=(failed[0] if failed else right).status, success=not failed,
                        iterations=sum(leg.iterations for leg in legs), wall_time_s=sum(leg.wall_time_s for leg in legs),
                        objective=right.objective + left.objective, U=U, A=A, LCE=LCE, signals={**signals, "controls": U},
                        moment_error_nm=float(np.abs(moments - cycle.moments_nm).max()), step_s=h,
                        build_time_s=sum(leg.build_time_s for leg in legs))


#: Model outputs kept as signals of the solution (the metabolic models read them, outcomes.py).
SIGNALS = ("ce_forces", "force_length", "lce_m", "vce_m_per_s", "activations", "muscle_forces",
           "joint_moments")
