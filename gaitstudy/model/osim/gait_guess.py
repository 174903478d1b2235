"""Initial guesses of the 3D model's states from joint angles (a standing posture, a reference gait).

  pelvis_ty   so that the lowest contact point sits 0.5 mm in the ground (standing), or, for a gait,
              so that the vertical ground reaction at rest equals a target (default 1 BW) at each
              point (bisection; eq 4.2-4.3 grow monotonically with depth) (m)
  v           periodic central differences of q over the cycle, pelvis_tx advancing speed x T (rad/s, m/s)
  a, u        a constant activation (stimulations equal to it; arm torques 0)
  s           isometric equilibrium of eq 4.6 at that activation where the muscle-tendon length
              exceeds the tendon slack length, else l_m - l_slack within 0.3..1.5 l_CE,opt (m)
Everything is clipped to the model's bounds.
"""
from __future__ import annotations

from typing import Mapping

import numpy as np

from gaitstudy.model.osim.pennated_muscle import equilibrium_state

SOLE_DEPTH_M = 5e-4


def muscle_states(model, q: np.ndarray, p, activation: float) -> np.ndarray:
    """s (92, m) at posture q for a constant activation (module docstring)."""
    P = model.param_layout.unpack(np.asarray(p, dtype=float))
    lm = model.muscle_lengths(q, p)
    slack, lceopt = P["see_slack_m"], P["lceopt_m"]
    s = np.clip(lm - slack, 0.3 * lceopt, 1.5 * lceopt)
    ok = np.flatnonzero(lm > 1.001 * slack)
    mp = model.muscle_file.replace(lceopt_m=lceopt, lslack_see_m=slack, fiso_n=P["fiso_n"],
                                   width=np.sqrt(P["width_sq"]), vmax_lceopt_per_s=P["vmax_lceopt_per_s"])
    s[ok] = equilibrium_state(activation, lm[ok], mp.subset(ok))
    return s


def on_ground(model, x: np.ndarray, p) -> np.ndarray:
    """x with pelvis_ty set so that the lowest contact point is SOLE_DEPTH_M below the ground."""
    x = x.copy()
    iy = model.coordinates.index("pelvis_ty")
    x[iy] = 0.0
    pos = model.evaluate(x, np.zeros(model.nx), np.zeros(model.nu), p)["contact_positions"].reshape(3, -1, order="F")
    x[iy] = -np.min(pos[1]) - SOLE_DEPTH_M
    return x


def loaded(model, x: np.ndarray, p, vertical_bw: float, range_m: float = 0.05) -> np.ndarray:
    """x with pelvis_ty moved from `on_ground` (by at most ``range_m`` down, a fifth of it up) until
    the vertical ground reaction at rest is ``vertical_bw`` body weights (pelvis_ty to 1e-8 m)."""
    x = on_ground(model, x, p)
    iy = model.coordinates.index("pelvis_ty")
    top, bottom = x[iy] + 0.2 * range_m, x[iy] - range_m
    zero_v, zero_u = np.zeros(model.nx), np.zeros(model.nu)
    at_rest = x.copy()
    at_rest[model.V] = 0.0

    def vertical(height):
        at_rest[iy] = height
        grf = model.evaluate(at_rest, zero_v, zero_u, p)["grf_bw"]
        return grf[1] + grf[4]

    while top - bottom > 1e-8:
        middle = 0.5 * (top + bottom)
        top, bottom = (middle, bottom) if vertical(middle) < vertical_bw else (top, middle)
    x[iy] = 0.5 * (top + bottom)
    return x


def gait_guess(model, p, angles: Mapping[str, np.ndarray], duration_s: float, speed_m_per_s: float,
               activation: float = 0.05, vertical_bw=1.0) -> tuple[np.ndarray, np.ndarray]:
    """(X, U) at N points of one cycle: coordinate name -> values at the points (rad, or m for
    pelvis_tz), other coordinates 0, pelvis_tx = speed T i / N, the body lowered until the vertical
    ground reaction is ``vertical_bw`` (BW, a number or one per point) (module docstring)."""
    n = len(next(iter(angles.values())))
    X = np.zeros((model.nx, n))
    for name, values in angles.items():
        if name in ("pelvis_tx", "pelvis_ty"):
            raise ValueError(f"gait_guess: {name} is set by the guess, not taken from the angles")
        X[model.coordinates.index(name)] = values
    ix = model.coordinates.index("pelvis_tx")
    X[ix] = speed_m_per_s * duration_s * np.arange(n) / n
    xlo, xhi = model.state_bounds(p)
    targets = np.broadcast_to(np.asarray(vertical_bw, dtype=float), (n,))
    for k in range(n):
        X[:, k] = loaded(model, np.clip(X[:, k], xlo, xhi), p, targets[k])
    q = X[model.Q]
    ahead, behind = np.roll(q, -1, axis=1), np.roll(q, 1, axis=1)
    ahead[ix, -1] += speed_m_per_s * duration_s
    behind[ix, 0] -= speed_m_per_s * duration_s
    X[model.V] = (ahead - behind) / (2 * duration_s / n)
    X[model.A] = activation
    for k in range(n):
        X[model.S, k] = muscle_states(model, X[model.Q, k], p, activation)
    lo, hi = model.control_bounds()
    U = np.zeros((model.nu, n))
    U[:model.nm] = activation
    return np.clip(X, xlo[:, None], xhi[:, None]), np.clip(U, lo[:, None], hi[:, None])
