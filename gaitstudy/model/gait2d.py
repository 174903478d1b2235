"""The planar 9-DOF gait model as CasADi Functions: implicit dynamics f(x, xdot, u, p) = 0 and outputs.

Residual rows (same layout as the state, see layout.py):
  [0, 9)    qdot - dq/dt                              (m/s, rad/s)
  [9, 18)   M(q) qdd + C qdot + G - Q                 (N, N m), eq 2.18
  [18, 34)  F_SEE - F_CE - beta v - F_PEE             (Fiso), eq 2.28       (muscle-driven only)
  [34, 50)  adot - (u - a)(c1 u + c2)                 (1/s), eq 2.23        (muscle-driven only)
Joint moments Q[3:] = sum_i d_ij F_SEE,i (eq 2.27, muscle-driven) or u (torque-driven), plus passive
range-of-motion moments (the prosthetic ankle has the spring-damper instead).
Variants (torque-driven, prosthesis side, alignment, subject) come from ModelParameters; the numbers a
study sweeps are in p (parameter_vector.py), with ``model.p0`` the value for ``model.params``.
"""

from __future__ import annotations

from functools import lru_cache

import casadi as ca
import numpy as np

from . import layout, multibody, muscles, passive
from .contact import contact_force
from .interface import CollocationSpec
from .joint_loads import joint_contact_forces
from .parameter_vector import ParameterLayout, pack
from .parameters import ModelParameters

RANGE_FIELDS = {"hip": "hip_range_deg", "knee": "knee_range_deg", "ankle": "ankle_range_deg"}
# Typical magnitudes IPOPT divides the states by.  Generalised velocities at 3 (rad/s, m/s) took
# the 60-point chain from standing from 41 s to 26 s (same optimum); 2 or 5 were slower, scaling
# the angles (0.5) or the hip height (0.2) much slower.
VARIABLE_SCALE = {"q": 1.0, "hip_y": 1.0, "qdot": 3.0}


class Gait2D:
    """One model instance.  Functions (all with inputs x, xdot, u, p):
    ``dynamics`` -> f (nx residual); ``outputs`` -> named signals (see OUTPUT_DOC);
    ``jacobians`` -> f, df/dx, df/dxdot, df/du."""

    OUTPUT_DOC = {
        "joint_moments": "6 joint moments (N m), layout.JOINTS order, + = CCW on the distal segment",
        "grf": "[R Fx, R Fy, L Fx, L Fy] (N), sums of heel and toe",
        "grf_bw": "grf divided by body weight",
        "contact_forces": "[Fx, Fy] per contact point in layout.CONTACT_POINTS order (N)",
        "contact_positions": "[x, y] per contact point (m)",
        "contact_velocities": "[xdot, ydot] per contact point (m/s)",
        "points": "[x, y] per stick point in layout.STICK_POINTS order (m)",
        "com": "whole-body centre of mass [x, y] (m)",
        "muscle_forces": "16 muscle forces F_SEE (N)",
        "ce_forces": "16 contractile forces a f(l) g(v) Fiso, without damping (N)",
        "force_length": "16 force-length factors f(l)",
        "lce_m": "16 contractile element lengths (m)",
        "vce_m_per_s": "16 contractile element velocities (m/s, lengthening +)",
        "muscle_lengths_m": "16 muscle-tendon lengths L0 - sum d q (m)",
        "activations": "16 activations a",
        "joint_contact_forces": "hip_r, knee_r, hip_l, knee_l bone-on-bone force magnitudes (N)",
        "joint_contact_forces_bw": "joint_contact_forces divided by body weight",
    }

    def __init__(self, params: ModelParameters):
        self.params = params
        self.muscle_driven = params.muscle_driven
        self.prosthesis_side = params.prosthesis.side if params.prosthesis else None
        self.nq = layout.NQ
        self.nx = 2 * layout.NQ + (2 * layout.NM if self.muscle_driven else 0)
        self.nu = layout.NM if self.muscle_driven else layout.NJ
        self.param_layout = ParameterLayout.default()
        self.np = self.param_layout.size
        self.p0 = pack(params, self.param_layout)
        self.state_names = layout.state_names(self.muscle_driven)
        self.control_names = layout.control_names(self.muscle_driven)
        self._build()

    # ------------------------------------------------------------------ construction
    def _build(self) -> None:
        x = ca.SX.sym("x", self.nx)
        xdot = ca.SX.sym("xdot", self.nx)
        u = ca.SX.sym("u", self.nu)
        p = ca.SX.sym("p", self.np)
        P = self.param_layout.unpack(p)
        g = self.params.gravity_m_per_s2
        q, qd, qdd = x[layout.Q], x[layout.QDOT], xdot[layout.QDOT]

        kin = multibody.pose(q, P, self.prosthesis_side)
        out: dict[str, ca.SX] = {}
        rows = [qd - xdot[layout.Q]]

        if self.muscle_driven:
            joint_moments, muscle_rows = self._muscles(x, xdot, u, P, out)
        else:
            joint_moments, muscle_rows = u, []
        joint_moments = joint_moments + self._passive(q, qd, P)

        generalised = ca.vertcat(ca.SX.zeros(3), joint_moments)
        grf = ca.SX.zeros(4)
        forces, positions, velocities = [], [], []
        for k, name in enumerate(layout.CONTACT_POINTS):
            pos = kin.contacts[name]
            vel = multibody.point_velocity(pos, q, qd)
            fx, fy = contact_force(pos[1], vel[0], vel[1], self.params.contact)
            generalised += multibody.point_forces(pos, ca.vertcat(fx, fy), q)
            foot = 0 if name.endswith("_r") else 2
            grf[foot] += fx
            grf[foot + 1] += fy
            forces += [fx, fy]
            positions.append(pos)
            velocities.append(vel)
        rows.append(multibody.inertial_forces(kin, q, qd, qdd, g) - generalised)
        rows += muscle_rows

        total_mass = sum(seg.mass for seg in kin.segments)
        arms = {j: np.asarray(getattr(self.params.muscles, f"arm_{j}_m")) for j in ("hip", "knee")}
        jcf = joint_contact_forces(kin, q, qd, qdd, g, grf, out.get("muscle_forces"), arms)
        out.update(
            joint_moments=joint_moments,
            grf=grf,
            grf_bw=grf / (total_mass * g),
            contact_forces=ca.vertcat(*forces),
            contact_positions=ca.vertcat(*positions),
            contact_velocities=ca.vertcat(*velocities),
            points=ca.vertcat(*[kin.points[n] for n in layout.STICK_POINTS]),
            com=sum(seg.mass * seg.com for seg in kin.segments) / total_mass,
            joint_contact_forces=jcf,
            joint_contact_forces_bw=jcf / (total_mass * g),
        )
        f = ca.vertcat(*rows)
        args, names = [x, xdot, u, p], ["x", "xdot", "u", "p"]
        self.dynamics = ca.Function("gait2d_dynamics", args, [f], names, ["f"])
        self.output_names = list(out)
        self.outputs = ca.Function("gait2d_outputs", args, list(out.values()), names, self.output_names)
        self.jacobians = ca.Function(
            "gait2d_jacobians", args,
            [f, ca.jacobian(f, x), ca.jacobian(f, xdot), ca.jacobian(f, u)],
            names, ["f", "df_dx", "df_dxdot", "df_du"])
        self.energy = ca.Function(
            "gait2d_energy", [q, qd, p], [multibody.mechanical_energy(kin, q, qd, g)],
            ["q", "qdot", "p"], ["energy"])

    def _muscles(self, x, xdot, u, P, out):
        """Muscle moments (6) and the contraction and activation residual rows."""
        k = self.params.muscle_constants
        q = x[layout.Q]
        lce, act = x[layout.LCE], x[layout.ACT]
        v = xdot[layout.LCE]
        angle = {j: ca.vertcat(ca.repmat(q[3 + i], layout.NLEG, 1), ca.repmat(q[6 + i], layout.NLEG, 1))
                 for i, j in enumerate(("hip", "knee", "ankle"))}
        arms = {j: P[f"arm_{j}_m"] for j in angle}
        lm = P["l0_m"] - sum(arms[j] * angle[j] for j in angle)
        lceopt = P["lceopt_m"]
        f_see = muscles.see_force(lm, lce, lceopt, P["see_slack_m"], k.k_linear_fiso_per_m, k.umax)
        f_pee = muscles.pee_force(lce, P["pee_slack"], lceopt, k.k_linear_fiso_per_m, k.kpee)
        f_ce = muscles.contractile_force(act, lce, v, P["width"], P["vmax_lceopt_per_s"], k.hill_a, k.gmax)
        force = P["fmax_n"] * f_see
        moments = []
        for side in layout.SIDES:
            sl = layout.side_slice(side)
            for j in ("hip", "knee", "ankle"):
                moments.append(ca.dot(arms[j][sl], force[sl]))
        out.update(
            muscle_forces=force,
            ce_forces=P["fmax_n"] * f_ce,
            force_length=muscles.force_length(lce, P["width"]),
            lce_m=lce * lceopt,
            vce_m_per_s=v * lceopt,
            muscle_lengths_m=lm,
            activations=act,
        )
        rows = [muscles.contraction_residual(f_see, f_ce, f_pee, v, k.damping_fiso_s_per_lceopt),
                muscles.activation_residual(xdot[layout.ACT], act, u, P["t_act_s"], P["t_deact_s"])]
        return ca.vertcat(*moments), rows

    def _passive(self, q, qd, P):
        """Range-of-motion moments of the six joints; spring-damper at a prosthetic ankle."""
        moments = []
        for side in layout.SIDES:
            for j in ("hip", "knee", "ankle"):
                i = layout.joint_index(side, j)
                phi, phidot = q[3 + i], qd[3 + i]
                if j == "ankle" and side == self.prosthesis_side:
                    moments.append(passive.spring_damper_moment(
                        phi, phidot, P["prosthesis_stiffness"], P["prosthesis_damping"],
                        P["prosthesis_neutral"]))
                else:
                    lo, hi = getattr(self.params.passive, RANGE_FIELDS[j])
                    moments.append(passive.range_of_motion_moment(phi, phidot, lo, hi, self.params.passive))
        return ca.vertcat(*moments)

    def collocation_spec(self) -> CollocationSpec:
        """What the collocation core reads from the model (`interface.CollocationSpec`); depends on
        the actuation only (:func:`planar_collocation_spec`)."""
        return planar_collocation_spec(self.params.actuation)

    def structure_key(self) -> tuple:
        """What is compiled into the Functions (everything except the vector p)."""
        pr = self.params
        return (pr.actuation, self.prosthesis_side, pr.muscles, pr.muscle_constants, pr.contact,
                pr.passive, pr.gravity_m_per_s2)

    def description(self, p=None) -> dict:
        """The model as a solution records it: actuation, prosthesis side, height (m), mass (kg) and
        the names of p's entries (from ``params``: ``p`` is accepted for the protocol, not read)."""
        return {"actuation": self.params.actuation, "prosthesis_side": self.prosthesis_side,
                "height_m": self.params.body.height_m, "mass_kg": self.params.body.total_mass_kg,
                "parameter_names": self.param_layout.names()}

    # ------------------------------------------------------------------ numeric helpers
    def _p(self, p):
        return self.p0 if p is None else p

    def residual(self, x, xdot, u, p=None) -> np.ndarray:
        """Numeric residual f (nx,) at one state."""
        return np.asarray(self.dynamics(x, xdot, u, self._p(p))).ravel()

    def evaluate(self, x, xdot, u, p=None) -> dict[str, np.ndarray]:
        """Numeric outputs at one state, as flat arrays."""
        res = self.outputs(x=x, xdot=xdot, u=u, p=self._p(p))
        return {k: np.asarray(v).ravel() for k, v in res.items()}

    def slack_fibre_lengths(self, x, p=None) -> np.ndarray:
        """Normalised CE lengths that put every SEE at its slack length in the pose of x:
        (l_m(q) - SEEslack) / Lceopt, clipped to [0.3, 2] (for initial guesses)."""
        p = self._p(p)
        blocks = self.param_layout.unpack(np.asarray(p, dtype=float))
        lm = self.evaluate(x, np.zeros(self.nx), np.zeros(self.nu), p)["muscle_lengths_m"]
        return np.clip((lm - blocks["see_slack_m"]) / blocks["lceopt_m"], 0.3, 2.0)

    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Excitations in [0, 1] (removed prosthesis muscles [0, 0]); torques in [-1000, 1000] N m
        (a prosthetic ankle's torque control [0, 0])."""
        if self.muscle_driven:
            hi = self.params.muscle_arrays()["present"].copy()
            return np.zeros(self.nu), hi
        hi = np.full(self.nu, 1000.0)
        if self.prosthesis_side:
            hi[layout.joint_index(self.prosthesis_side, "ankle")] = 0.0
        return -hi, hi

    def state_bounds(self, p=None) -> tuple[np.ndarray, np.ndarray]:
        """Generous physical bounds: hip height in [0.5, 1.5] x standing hip height, trunk within
        +-45 deg, joint angles within their range of motion widened by 10 deg, velocities +-50,
        normalised fibre lengths in [0.2, 2.5], activations in [0, 1] (from ``params``: ``p`` is
        accepted for the model protocol and not read)."""
        pas = self.params.passive
        standing_hip = 0.53 * self.params.body.height_m
        lo = np.full(self.nx, -np.inf)
        hi = np.full(self.nx, np.inf)
        lo[1], hi[1] = 0.5 * standing_hip, 1.5 * standing_hip
        lo[2], hi[2] = -np.pi / 4, np.pi / 4
        for side in layout.SIDES:
            for j, fname in RANGE_FIELDS.items():
                a, b = getattr(pas, fname)
                i = 3 + layout.joint_index(side, j)
                lo[i], hi[i] = np.radians(a - 10.0), np.radians(b + 10.0)
        lo[layout.QDOT], hi[layout.QDOT] = -50.0, 50.0
        if self.muscle_driven:
            lo[layout.LCE], hi[layout.LCE] = 0.2, 2.5
            lo[layout.ACT], hi[layout.ACT] = 0.0, 1.0
        return lo, hi


@lru_cache(maxsize=None)
def planar_collocation_spec(actuation: str) -> CollocationSpec:
    """The planar model's `interface.CollocationSpec`: hip x forward; states scaled by VARIABLE_SCALE;
    residual rows as state increments over one step h: kinematic and activation rows times h,
    equations of motion times h / M_ii (the mass matrix diagonal of the reference 75 kg / 1.80 m
    body standing upright, so the scale, and with it the compiled NLP, depends on the actuation
    only), contraction rows (Fiso) unscaled; joint angles q[3:] (tracked with the four GRF rows against
    Winter's data, ``ocp.tracking.TRACKED``), the legs swapped by
    `layout.mirror_permutation` (no sign changes in the sagittal plane)."""
    from . import default_parameters
    reference = Gait2D(default_parameters(actuation=actuation))
    x = np.zeros(reference.nx)
    x[1] = 0.53 * reference.params.body.height_m
    df_dxdot = np.asarray(reference.jacobians(x, np.zeros(reference.nx), np.zeros(reference.nu),
                                              reference.p0)[2])
    divisors = [None] * reference.nx
    mass_diagonal = np.diag(df_dxdot)
    for i in range(layout.NQ):
        divisors[i] = 1.0
        divisors[layout.NQ + i] = float(mass_diagonal[layout.NQ + i])
    if reference.muscle_driven:
        for i in range(layout.ACT.start, layout.ACT.stop):
            divisors[i] = 1.0
    scale = np.ones(reference.nx)
    scale[layout.Q] = VARIABLE_SCALE["q"]
    scale[1] = VARIABLE_SCALE["hip_y"]
    scale[layout.QDOT] = VARIABLE_SCALE["qdot"]
    mirror = layout.mirror_permutation(reference.muscle_driven)
    return CollocationSpec(
        forward_index=layout.COORDINATES.index("hip_x"),
        state_scale=tuple(float(v) for v in scale),
        residual_divisors=tuple(divisors),
        joint_angles=(3, layout.NQ), joint_velocities=(layout.NQ + 3, 2 * layout.NQ),
        activations=(layout.ACT.start, layout.ACT.stop) if reference.muscle_driven else None,
        mirror_x=tuple(int(i) for i in mirror["x"]), mirror_u=tuple(int(i) for i in mirror["u"]),
        mirror_x_sign=None, mirror_u_sign=None,
        point_output_rows=(4, layout.NJ),
        tracked_states=tuple(range(3, layout.NQ)), tracked_grf_rows=tuple(range(4)), tracking_reference="winter")
