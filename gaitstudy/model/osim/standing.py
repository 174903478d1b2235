"""Static standing of the 3D model (`gait3d.Gait3D`) with IPOPT.

Unknowns z = [q (33), a (92), s (92), u (102: stimulations, arm torques)], with v = 0 and xdot = 0,
scaled for IPOPT as z = D z~ (s in units of l_CE,opt, arm torques in 10 N m, the rest as is).
Constraints: the model residual f(x, 0, u, p) = 0 without the trivial dq/dt - v rows, i.e. eq 4.1
(static equilibrium with ground contact; rows divided by body weight, so every row is O(1)), eq 4.7
(so u = a) and eq 4.6 (isometric fibres) -- except the pelvis_tx and pelvis_tz rows of eq 4.1 (see
"Why the able-bodied model failed"). Bounds: the model's state and control bounds, and pelvis_tx =
pelvis_tz = pelvis_rotation = 0 (standing is invariant to them). Objective:
sum a^2 + 1e-2 sum (rotational q)^2 + 1e-4 sum (tau_arm / 10 N m)^2, the small regularisation
choosing an upright posture among the many statically admissible ones.

Why the able-bodied model failed (IPOPT at 1000 iterations, dual infeasibility 1e5..1e8, inertia
corrections 1e6..1e7): not the near-free MTP and subtalar joints, but degenerate constraint rows.
With v = 0 the friction of eq 4.4-4.5 vanishes (F_x, F_z ~ xdot, zdot), so every contact force is
vertical, as is gravity. Hence (i) the horizontal force balance, the pelvis_tx and pelvis_tz rows of
eq 4.1, holds for every z (rows and Jacobian rows zero, |df/dz| ~ 1e-13), and (ii) the total
external moment about the pelvis has no vertical component, so the three pelvis rotation rows
(projections of that moment on the tilt, list and rotation axes) carry only two equations: with
pelvis_rotation = 0 the pelvis_rotation row is a combination of the tilt and list rows. The
constraint Jacobian was rank-deficient by three, which IPOPT's inertia correction handles badly (the
TTA model converged by luck, in 638 iterations, to a lopsided posture). The NLP leaves out these
three rows (`DEGENERATE_ROWS`); the final residual, which includes them, confirms they vanish
(< 1e-10). Then the able-bodied model converges in 23-29 iterations (reference body, 60 kg/BMI 21,
90 kg/BMI 26; symmetric stance, 0.500/0.500 BW, MTP ~ +14 deg, subtalar ~ -1 deg) and the TTA model
with 10 deg abduction in 43. Tried and not needed: holding MTP and subtalar at 0 first (the
continuation below; without the row fix it failed as well, with held joints) and a larger posture
weight. The variable scaling (s / l_CE,opt, tau / 10 N m) evens the column norms (s in m spans
0.02..0.5 m); it is kept but is not what made the solve work.

Strategy (`solve_standing`): (1) IPOPT from the guess; (2) if that fails, the continuation: MTP and
subtalar of both feet held at 0 by their bounds, then released from that solution (the final model
always has them free); (3) a Newton polish of the equality constraints (minimum-norm steps on the
variables off their bounds) so that the raw residual (N m, N, 1/s, -) is below `residual_tol`
(1e-8): IPOPT's stopping test is on the body-weight-scaled rows.

Since the pelvis_ty row of eq 4.1 holds, the total vertical ground reaction equals body weight to
the constraint tolerance (checked by `StandingResult.vertical_grf_bw`).
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from gaitstudy.model.osim.gait3d import Gait3D
from gaitstudy.model.osim.gait_guess import muscle_states, on_ground

FIXED_AT_ZERO = ("pelvis_tx", "pelvis_tz", "pelvis_rotation")


@dataclass(frozen=True)
class StandingResult:
    x: np.ndarray  # state (v = 0)
    u: np.ndarray
    p: np.ndarray
    success: bool
    status: str
    iterations: int
    solve_seconds: float
    build_seconds: float
    objective: float
    max_residual: float
    grf: np.ndarray  # [R Fx Fy Fz, L Fx Fy Fz] (N)
    grf_bw: np.ndarray
    coordinates: tuple[str, ...]

    @property
    def vertical_grf_bw(self) -> float:
        """Sum of both feet's vertical force / body weight (1 at equilibrium)."""
        return float(self.grf_bw[1] + self.grf_bw[4])

    def posture_deg(self) -> dict[str, float]:
        """Coordinate -> value (deg for angles, m for pelvis translations)."""
        out = {}
        for i, name in enumerate(self.coordinates):
            value = float(self.x[i])
            out[name] = value if name in ("pelvis_tx", "pelvis_ty", "pelvis_tz") else float(np.degrees(value))
        return out


def initial_guess(model: Gait3D, p) -> tuple[np.ndarray, np.ndarray]:
    """x0, u0: default posture with the soles 0.5 mm in the ground, a = u = 0.02, fibres in
    isometric equilibrium (eq 4.6) where the muscle-tendon length exceeds the tendon slack length."""
    x = on_ground(model, np.zeros(model.nx), p)
    x[model.A] = 0.02
    x[model.S] = muscle_states(model, x[model.Q], p, 0.02)
    u = np.zeros(model.nu)
    u[:model.nm] = 0.02
    lo, hi = model.control_bounds()
    xlo, xhi = model.state_bounds(p)
    return np.clip(x, xlo, xhi), np.clip(u, lo, hi)


HELD_IN_CONTINUATION = ("mtp_angle_r", "mtp_angle_l", "subtalar_angle_r", "subtalar_angle_l")
#: eq 4.1 rows that vanish identically at v = 0 (all contact forces vertical, see the docstring)
DEGENERATE_ROWS = ("pelvis_tx", "pelvis_tz", "pelvis_rotation")
ARM_TORQUE_SCALE_NM = 10.0


@dataclass
class _Problem:
    solver: object
    jac: object  # z~ -> (g, dg/dz~)
    scale: np.ndarray
    lbz: np.ndarray
    ubz: np.ndarray
    build_seconds: float


def _problem(model: Gait3D, p, print_level: int, tol: float, max_iter: int, ipopt: dict | None) -> _Problem:
    start = time.perf_counter()
    nq, nm, nu = model.nq, model.nm, model.nu
    P = model.param_layout.unpack(p)
    scale = np.concatenate([np.ones(nq + nm), P["lceopt_m"], np.ones(nm),
                            np.full(nu - nm, ARM_TORQUE_SCALE_NM)])
    zt = ca.SX.sym("z", nq + 2 * nm + nu)
    z = ca.DM(scale) * zt
    q, a, s, u = z[:nq], z[nq:nq + nm], z[nq + nm:nq + 2 * nm], z[nq + 2 * nm:]
    x = ca.vertcat(q, ca.SX.zeros(nq), a, s)
    f = model.dynamics(x, ca.SX.zeros(model.nx), u, p)
    bw = model.body_weight(p)
    keep = [i for i, c in enumerate(model.coordinates) if c not in DEGENERATE_ROWS]
    g = ca.vertcat(f[nq:2 * nq][keep] / bw, f[2 * nq:])  # eq 4.1 rows in body weights (m for moments)
    rotational = np.array([c.motion != "translational" for c in model.base.coordinates()], dtype=float)
    objective = (ca.sumsqr(a) + 1e-2 * ca.sumsqr(ca.DM(rotational) * q)
                 + 1e-4 * ca.sumsqr(u[nm:] / 10.0))
    options = {"print_level": print_level, "tol": tol, "constr_viol_tol": 1e-10, "max_iter": max_iter,
               "sb": "yes", "mu_strategy": "adaptive"}
    options.update(ipopt or {})
    solver = ca.nlpsol("standing", "ipopt", {"x": zt, "f": objective, "g": g},
                       {"print_time": False, "ipopt": options})
    jac = ca.Function("standing_jac", [zt], [g, ca.jacobian(g, zt)])
    xlo, xhi = model.state_bounds(p)
    ulo, uhi = model.control_bounds()
    lbz = np.concatenate([xlo[model.Q], xlo[model.A], xlo[model.S], ulo]) / scale
    ubz = np.concatenate([xhi[model.Q], xhi[model.A], xhi[model.S], uhi]) / scale
    for name in FIXED_AT_ZERO:
        i = model.coordinates.index(name)
        lbz[i] = ubz[i] = 0.0
    return _Problem(solver, jac, scale, lbz, ubz, time.perf_counter() - start)


def _polish(prob: _Problem, zt: np.ndarray, steps: int = 6, target: float = 1e-13) -> np.ndarray:
    """Minimum-norm Newton steps on g(z~) = 0 over the variables strictly inside their bounds."""
    zt = np.clip(zt, prob.lbz, prob.ubz)
    for _ in range(steps):
        g, J = prob.jac(zt)
        g, J = np.asarray(g).ravel(), np.asarray(J)
        if np.max(np.abs(g)) < target:
            break
        free = (zt > prob.lbz + 1e-9) & (zt < prob.ubz - 1e-9)
        step = np.linalg.lstsq(J[:, free], -g, rcond=None)[0]
        trial = zt.copy()
        trial[free] += step
        trial = np.clip(trial, prob.lbz, prob.ubz)
        g_trial = np.asarray(prob.jac(trial)[0]).ravel()
        if np.max(np.abs(g_trial)) >= np.max(np.abs(g)):
            break
        zt = trial
    return zt


def solve_standing(model: Gait3D, p=None, print_level: int = 0, tol: float = 1e-9,
                   max_iter: int = 1000, guess: tuple[np.ndarray, np.ndarray] | None = None,
                   continuation: bool | None = None, residual_tol: float = 1e-8,
                   ipopt: dict | None = None) -> StandingResult:
    """Solve; `guess` = (x, u) replaces `initial_guess` (e.g. another subject's standing solution).
    `continuation`: None = only if the direct solve fails, True = always (hold MTP and subtalar at
    0, then release), False = never. `ipopt`: extra IPOPT options. `success` needs IPOPT's success
    and a raw residual max below `residual_tol` after the polish; `iterations` sums all solves."""
    p = np.asarray(model.p0 if p is None else p, dtype=float)
    nq, nm = model.nq, model.nm
    prob = _problem(model, p, print_level, tol, max_iter, ipopt)
    xlo, xhi = model.state_bounds(p)
    ulo, uhi = model.control_bounds()
    x0, u0 = initial_guess(model, p) if guess is None else (np.clip(guess[0], xlo, xhi), np.clip(guess[1], ulo, uhi))
    z0 = np.concatenate([x0[model.Q], x0[model.A], x0[model.S], u0]) / prob.scale
    z0 = np.clip(z0, prob.lbz, prob.ubz)
    iterations, solve = 0, 0.0

    def run(start, lbz, ubz, warm=None):
        nonlocal iterations, solve
        t = time.perf_counter()
        kwargs = {} if warm is None else {"lam_x0": warm["lam_x"], "lam_g0": warm["lam_g"]}
        sol = prob.solver(x0=start, lbx=lbz, ubx=ubz, lbg=0.0, ubg=0.0, **kwargs)
        solve += time.perf_counter() - t
        stats = prob.solver.stats()
        iterations += int(stats["iter_count"])
        return sol, bool(stats["success"]), str(stats["return_status"])

    sol, ok, status = (None, False, "not run") if continuation else run(z0, prob.lbz, prob.ubz)
    if not ok and continuation is not False:
        lb1, ub1 = prob.lbz.copy(), prob.ubz.copy()
        for name in HELD_IN_CONTINUATION:
            i = model.coordinates.index(name)
            lb1[i] = ub1[i] = 0.0
        held, ok_held, status_held = run(z0, lb1, ub1)
        if ok_held:
            sol, ok, status = run(np.asarray(held["x"]).ravel(), prob.lbz, prob.ubz, warm=held)
        elif sol is None:
            sol, ok, status = held, False, f"continuation (MTP, subtalar held): {status_held}"
    zs = _polish(prob, np.asarray(sol["x"]).ravel()) * prob.scale
    xs = np.concatenate([zs[:nq], np.zeros(nq), zs[nq:nq + 2 * nm]])
    us = zs[nq + 2 * nm:]
    out = model.evaluate(xs, np.zeros(model.nx), us, p)
    residual = model.residual(xs, np.zeros(model.nx), us, p)
    max_residual = float(np.max(np.abs(residual)))
    if ok and not max_residual < residual_tol:
        ok, status = False, f"{status}, but residual {max_residual:.2g} >= {residual_tol:g} after the polish"
    return StandingResult(x=xs, u=us, p=p, success=ok, status=status, iterations=iterations,
                          solve_seconds=solve, build_seconds=prob.build_seconds,
                          objective=float(sol["f"]), max_residual=max_residual,
                          grf=out["grf"], grf_bw=out["grf_bw"], coordinates=model.coordinates)
