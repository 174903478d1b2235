"""Pennated three-element Hill-type muscle of the three-dimensional model (dissertation section
4.2.1, eq 4.6-4.10, with the force-length and force-velocity relations of section 2.6.1).

States per muscle: the contraction state s = l_CE cos(phi) in m (the fibre length projected on the
tendon line, eq 4.6) and the activation a (dimensionless). Lengths in m, forces in N, velocities in
m/s unless a name says otherwise (``_norm``: in units of l_CE,opt, or l_CE,opt/s).

Geometry (constant muscle thickness, so the pennation never reaches 90 degrees while s > 0):
  l_CE sin(phi) = h = l_CE,opt sin(phi_opt)
  l_CE = sqrt(s^2 + h^2),  cos(phi) = s / l_CE,  phi = atan2(h, s)
  dl_CE/dt = (s / l_CE) ds/dt = cos(phi) ds/dt                      (chain rule)

Forces, with l = l_CE / l_CE,opt and v = (dl_CE/dt) / l_CE,opt (l_CE,opt/s, lengthening +):
  F_CE  = F_iso (a f(l) g(v) + beta v)            eq 2.19-2.22 (f, g from ``gaitstudy.model.muscles``)
  F_PEE = F_iso (k1 l_CE,opt x + (k_PEE / W^2) x^2),  x = l - l_PEE,slack (x^2 term for x > 0 only)
  F_SEE = F_iso (k1 y + y^2 / (u_max l_SEE,slack)^2),  y = l_m - s - l_SEE,slack in m (y > 0 only)
Implicit dynamics (eq 4.6, divided by F_iso so that every row is O(1)) and eq 4.7:
  R_s = [F_SEE - (F_CE + F_PEE) cos(phi)] / F_iso = 0
  R_a = da/dt - r(u) (u - a),  r(u) = u / T_act + (1 - u) / T_deact  = c1 u + c2   (1/s)

Readings of the text (all stated values are used as given):

- k1 = 0.0022 F_iso/m (eq 4.8 text) acts on the elongation in m of either element, so in the
  normalized PEE it appears as k1 l_CE,opt (as in the planar ``muscles.pee_force``).
- k2 "in F_ISO/m": eq 4.9 k2(PEE) = k_PEE / W^2 only makes sense for an elongation measured in
  l_CE,opt, i.e. k2 = F_iso k_PEE / (W l_CE,opt)^2 in N/m^2 (read literally, with l in m, a
  5 cm fibre would carry a passive force of 0.0025/W^2 F_iso at 100 % strain). This is the planar
  eq 2.25 (F_iso k_PEE / l_CE,opt^2) with the extra 1/W^2: the PEE reaches F_iso one width
  W l_CE,opt beyond its slack length, and with l_PEE,slack = l_CE,opt the isometric fibre force
  f(l) + k_PEE (l - 1)^2 / W^2 never decreases with l (its slope is 2 x (1 - exp(-x^2/W^2)) / W^2
  for k_PEE = 1), so eq 4.6 has a single root in s. Eq 4.10 k2(SEE) = 1/(u_max l_SEE,slack)^2 is in
  F_iso/m^2 with the tendon elongation in m (F_SEE = F_iso at a strain of u_max = 4 %).
- PEE slack length: chapter IV gives none and the OpenSim file has none; l_PEE,slack = l_CE,opt
  (``pee_slack = 1``), where the passive fibre force of the file's Thelen2003Muscle also starts.
  (The planar Table I values of 1.2 and 1.4 l_CE,opt belong to its eight lumped muscles.)
- Width W: chapter IV gives no values, but varies "the square of the width parameter (eq 2.20)"
  per subject; the file's Thelen2003Muscle active force-length curve is exp(-(l - 1)^2 / gamma)
  with gamma = KshapeActive, identical to eq 2.20 with W^2 = gamma, so W = sqrt(KshapeActive)
  (0.707 for every Hamner muscle). ``from_osim(width=...)`` overrides it.
- Force-velocity: eq 2.21-2.22 with the planar constants A = 0.25, g_max = 1.5 and
  beta = 0.001 F_iso per l_CE,opt/s; v_max from the file's max_contraction_velocity (10 l_CE,opt/s,
  the value of eq 2.21). As in the planar ``muscles.contraction_residual``, beta v is added outside
  a f(l): its stated purpose, a force-velocity slope that never vanishes, needs it at a = 0 too.
  ``MuscleState.f_ce_n`` includes it (it is the force the fibre carries).
- Activation: chapter IV does not define r(u) and refers to section 2.6.1 only for the force-length
  and force-velocity relations, while its virtual subjects vary "activation time, deactivation
  time" per muscle; so r(u) is He's form of eq 2.23 built from each muscle's time constants in the
  file (c2 = 1/T_deact, c1 = 1/T_act - 1/T_deact; Hamner: 10 ms and 40 ms), not the planar
  c1 = 3.3, c2 = 16.7 1/s.
- u_max = 0.04 (text) although the file's FmaxTendonStrain is 0.033.

All functions take CasADi SX/MX/DM or floats/numpy arrays and work elementwise over muscles (the
parameter arrays become DM columns, so a numeric input gives a DM result).
"""
from __future__ import annotations

from dataclasses import dataclass, fields
from typing import NamedTuple, Sequence

import casadi as ca
import numpy as np

from gaitstudy.model import muscles as planar
from gaitstudy.model.osim.arrays import per_entry
from gaitstudy.model.osim.elements import Muscle
from gaitstudy.model.parameters import MuscleConstants

_PLANAR = MuscleConstants()

#: k1 of eq 4.8 (F_iso per m of elongation), section 4.2.1 text.
K_LINEAR_FISO_PER_M = 0.0022


@dataclass(frozen=True, eq=False)
class PennatedMuscleParameters:
    """Per-muscle parameters (numpy arrays of equal length, in ``names`` order) and the constants
    shared by all muscles. Units in the names; ``width`` and ``pee_slack`` are in l_CE,opt."""

    names: tuple[str, ...]
    fiso_n: np.ndarray
    lceopt_m: np.ndarray
    pennation_opt_rad: np.ndarray
    lslack_see_m: np.ndarray
    vmax_lceopt_per_s: np.ndarray
    width: np.ndarray
    pee_slack: np.ndarray
    t_act_s: np.ndarray
    t_deact_s: np.ndarray
    hill_a: float = _PLANAR.hill_a
    gmax: float = _PLANAR.gmax
    kpee: float = _PLANAR.kpee
    umax: float = _PLANAR.umax
    k_linear_fiso_per_m: float = K_LINEAR_FISO_PER_M
    damping_fiso_s_per_lceopt: float = _PLANAR.damping_fiso_s_per_lceopt

    _ARRAYS = ("fiso_n", "lceopt_m", "pennation_opt_rad", "lslack_see_m", "vmax_lceopt_per_s",
               "width", "pee_slack", "t_act_s", "t_deact_s")

    def __post_init__(self) -> None:
        n = len(self.names)
        for name in self._ARRAYS:
            value = per_entry("muscle", name, getattr(self, name), n)
            if name != "pennation_opt_rad" and np.any(value <= 0):
                raise ValueError(f"muscle parameter {name!r} must be positive")
            object.__setattr__(self, name, value)
        if np.any(self.pennation_opt_rad < 0) or np.any(self.pennation_opt_rad >= np.pi / 2):
            raise ValueError("muscle parameter 'pennation_opt_rad' must lie in [0, pi/2)")

    @property
    def count(self) -> int:
        return len(self.names)

    @property
    def thickness_m(self) -> np.ndarray:
        """h = l_CE,opt sin(phi_opt), the constant muscle thickness (m)."""
        return self.lceopt_m * np.sin(self.pennation_opt_rad)

    def replace(self, **changes) -> "PennatedMuscleParameters":
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values.update(changes)
        return PennatedMuscleParameters(**values)

    def subset(self, indices: Sequence[int]) -> "PennatedMuscleParameters":
        """The parameters of the muscles at ``indices`` (in that order)."""
        idx = list(indices)
        changes = {name: getattr(self, name)[idx] for name in self._ARRAYS}
        return self.replace(names=tuple(self.names[i] for i in idx), **changes)

    @classmethod
    def from_osim(cls, muscles: Sequence[Muscle], width=None, pee_slack=1.0,
                  t_act_s=None, t_deact_s=None) -> "PennatedMuscleParameters":
        """From the file's Thelen2003Muscle parameters: F_iso, l_CE,opt, phi_opt, tendon slack
        length (= l_SEE,slack), max contraction velocity (l_CE,opt/s), activation and deactivation
        time constants; W = sqrt(KshapeActive) unless ``width`` is given (scalar or per muscle)."""
        muscles = list(muscles)
        if not muscles:
            raise ValueError("no muscles")

        def column(attr):
            return np.array([getattr(m, attr) for m in muscles], dtype=float)

        return cls(
            names=tuple(m.name for m in muscles),
            fiso_n=column("max_isometric_force_N"),
            lceopt_m=column("optimal_fiber_length_m"),
            pennation_opt_rad=column("pennation_angle_at_optimal_rad"),
            lslack_see_m=column("tendon_slack_length_m"),
            vmax_lceopt_per_s=column("max_contraction_velocity"),
            width=np.sqrt(column("kshape_active")) if width is None else width,
            pee_slack=pee_slack,
            t_act_s=column("activation_time_constant_s") if t_act_s is None else t_act_s,
            t_deact_s=column("deactivation_time_constant_s") if t_deact_s is None else t_deact_s,
        )


class MuscleState(NamedTuple):
    """Everything eq 4.6 uses, per muscle (CasADi columns): forces in N, lengths in m, velocities
    in m/s, angles in rad, factors dimensionless."""

    f_see_n: object
    f_ce_n: object  # F_iso (a f g + beta v), including the damping
    f_pee_n: object
    l_ce_m: object
    v_ce_m_per_s: object  # dl_CE/dt, lengthening positive
    force_length: object  # f(l_CE), eq 2.20
    force_velocity: object  # g(v_CE), eq 2.21 without damping
    pennation_rad: object
    cos_pennation: object


def _col(values):
    """Numpy/float -> DM column; CasADi passes unchanged."""
    if isinstance(values, (ca.SX, ca.MX, ca.DM)):
        return values
    return ca.DM(np.asarray(values, dtype=float).reshape(-1, 1))


def fiber_geometry(s, sdot, p: PennatedMuscleParameters):
    """(l_CE (m), cos phi, phi (rad), dl_CE/dt (m/s)) from s (m) and ds/dt (m/s):
    l_CE = sqrt(s^2 + h^2), cos phi = s / l_CE, phi = atan2(h, s), dl_CE/dt = cos(phi) ds/dt,
    with h = l_CE,opt sin(phi_opt) (section 4.2.1, constant thickness)."""
    s, sdot = _col(s), _col(sdot)
    h = _col(p.thickness_m)
    l_ce = ca.sqrt(s ** 2 + h ** 2)
    cos_phi = s / l_ce
    return l_ce, cos_phi, ca.atan2(h, s), cos_phi * sdot


def see_force_norm(l_m, s, p: PennatedMuscleParameters):
    """F_SEE / F_iso (eq 4.8, 4.10) for the tendon length l_m - s (m):
    k1 y + y^2 / (u_max l_SEE,slack)^2 (y > 0), y = l_m - s - l_SEE,slack."""
    slack = _col(p.lslack_see_m)
    stretch = _col(l_m) - _col(s) - slack
    return planar.elastic_force(stretch, p.k_linear_fiso_per_m, 1.0 / (p.umax * slack) ** 2)


def pee_force_norm(l_ce_m, p: PennatedMuscleParameters):
    """F_PEE / F_iso (eq 4.8, 4.9) at the fibre length l_CE (m): with x = l_CE/l_CE,opt - PEE slack,
    k1 l_CE,opt x + (k_PEE / W^2) x^2 (x > 0)."""
    lceopt, width = _col(p.lceopt_m), _col(p.width)
    return planar.pee_force(_col(l_ce_m) / lceopt, _col(p.pee_slack), lceopt,
                            p.k_linear_fiso_per_m, p.kpee / width ** 2)


def muscle_state(a, s, sdot, l_m, p: PennatedMuscleParameters) -> MuscleState:
    """All element forces and fibre kinematics at activation a, state s (m), ds/dt (m/s) and
    muscle-tendon length l_m (m). F_CE = F_iso (a f(l) g(v) + beta v), eq 2.19-2.22 with
    l = l_CE/l_CE,opt and v = (dl_CE/dt)/l_CE,opt in l_CE,opt/s."""
    a = _col(a)
    fiso, lceopt = _col(p.fiso_n), _col(p.lceopt_m)
    l_ce, cos_phi, phi, v_ce = fiber_geometry(s, sdot, p)
    l_norm, v_norm = l_ce / lceopt, v_ce / lceopt
    fl = planar.force_length(l_norm, _col(p.width))
    fv = planar.force_velocity(v_norm, _col(p.vmax_lceopt_per_s), p.hill_a, p.gmax)
    f_ce = a * fl * fv + p.damping_fiso_s_per_lceopt * v_norm
    return MuscleState(
        f_see_n=fiso * see_force_norm(l_m, s, p),
        f_ce_n=fiso * f_ce,
        f_pee_n=fiso * pee_force_norm(l_ce, p),
        l_ce_m=l_ce,
        v_ce_m_per_s=v_ce,
        force_length=fl,
        force_velocity=fv,
        pennation_rad=phi,
        cos_pennation=cos_phi,
    )


def contraction_residual(a, s, sdot, l_m, p: PennatedMuscleParameters):
    """Eq 4.6 divided by F_iso (dimensionless, O(1)):
    [F_SEE(l_m - s) - (F_CE(a, s, ds/dt) + F_PEE(s)) cos(phi(s))] / F_iso."""
    st = muscle_state(a, s, sdot, l_m, p)
    fiso = _col(p.fiso_n)
    return (st.f_see_n - (st.f_ce_n + st.f_pee_n) * st.cos_pennation) / fiso


def activation_rate(u, p: PennatedMuscleParameters):
    """r(u) = u / T_act + (1 - u) / T_deact = c1 u + c2 (1/s), eq 2.23 / 4.7."""
    c1, c2 = planar.activation_rates(_col(p.t_act_s), _col(p.t_deact_s))
    return c1 * _col(u) + c2


def activation_residual(adot, a, u, p: PennatedMuscleParameters):
    """Eq 4.7: da/dt - r(u) (u - a), in 1/s."""
    return planar.activation_residual(_col(adot), _col(a), _col(u), _col(p.t_act_s), _col(p.t_deact_s))


def equilibrium_state(a, l_m, p: PennatedMuscleParameters, tol: float = 1e-12) -> np.ndarray:
    """s (m, numpy, per muscle) at which eq 4.6 holds with ds/dt = 0, for activation a (scalar or
    per muscle) and muscle-tendon length l_m (m, per muscle).

    As s grows the tendon force falls and the isometric fibre force projected on the tendon grows
    (see the module docstring), so the residual decreases and its root in (0, l_m) is unique; it is
    found by bisection on all muscles at once. The residual at s = 0 is F_SEE(l_m) (cos phi = 0
    there), so a root needs l_m above the tendon slack length: otherwise ValueError.
    ``tol`` is the final bracket width relative to l_m; a result whose residual is not below
    ``1e-6`` (no sign change in the bracket) raises RuntimeError."""
    n = p.count
    a_arr = np.broadcast_to(np.asarray(a, dtype=float).reshape(-1), (n,)).copy()
    lm = np.broadcast_to(np.asarray(l_m, dtype=float).reshape(-1), (n,)).copy()
    if np.any(a_arr < 0):
        raise ValueError("activation must be non-negative")
    short = lm <= p.lslack_see_m
    if np.any(short):
        names = [p.names[i] for i in np.flatnonzero(short)]
        raise ValueError(f"muscle-tendon length not above the tendon slack length for {names}: "
                         "no equilibrium with s > 0")
    s_sym = ca.SX.sym("s", n)
    a_sym = ca.SX.sym("a", n)
    lm_sym = ca.SX.sym("lm", n)
    fn = ca.Function("r", [s_sym, a_sym, lm_sym],
                     [contraction_residual(a_sym, s_sym, ca.DM.zeros(n), lm_sym, p)])
    lo, hi = np.zeros(n), lm.copy()
    a_dm, lm_dm = ca.DM(a_arr), ca.DM(lm)
    while np.any(hi - lo > tol * lm):
        mid = 0.5 * (lo + hi)
        r = np.array(fn(ca.DM(mid), a_dm, lm_dm)).reshape(-1)
        positive = r > 0  # root lies above mid
        lo = np.where(positive, mid, lo)
        hi = np.where(positive, hi, mid)
    s = 0.5 * (lo + hi)
    r = np.abs(np.array(fn(ca.DM(s), a_dm, lm_dm)).reshape(-1))
    if np.any(~(r < 1e-6)):
        names = [p.names[i] for i in np.flatnonzero(~(r < 1e-6))]
        raise RuntimeError(f"no equilibrium of eq 4.6 in (0, l_m) for {names}")
    return s
