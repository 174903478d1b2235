"""The three-dimensional musculoskeletal model of chapter IV (section 4.2.1) as CasADi Functions of
(x, xdot, u, p), with the interface of the planar `gaitstudy.model.gait2d.Gait2D` (the collocation
core's `gaitstudy.model.interface.GaitModel`; its `CollocationSpec` in `gait3d_interface`).

Model: Hamner's OpenSim model with the chapter IV changes (`modifications.chapter4_model`): 33 DOF,
92 muscles (Hamner's order), 10 arm coordinates driven by ideal torques, the 6 pelvis coordinates
unactuated. With a prosthesis side, a fixed knee-alignment transform (`modifications.
insert_knee_alignment`) sits between the knee's child frame and the tibia; its five values come
from p (see "Alignment").

State and controls (names ``q_<coordinate>``, ``v_<coordinate>``, ``a_<muscle>``, ``s_<muscle>``,
``u_<muscle>``, ``tau_<coordinate>``):
  x = [q (33, coordinate order of the reduced model, rad or m), v = dq/dt (33), a (92), s (92, m)]
  u = [stimulations (92), arm torques (10, N m, `ARM_TORQUE_COORDINATES` order)]

Residual rows f(x, xdot, u, p) = 0, one block per state block:
  [0, 33)     dq/dt - v                                           (rad/s, m/s)
  [33, 66)    ID(q, v, dv/dt, F_c) - tau_mus - tau_arm - T_pas    (N m, N)   eq 4.1
              ID the inverse dynamics of the scaled body (gravity, inertia, minus J_c^T F_c),
              tau_mus = R^T F_SEE (R = -dl_m/dq from the polynomial fits, eq 4.11),
              T_pas = passive_moments (section 4.2.1; prosthetic ankle spring-damper from p)
  [66, 158)   eq 4.7: da/dt - r(u)(u - a)                         (1/s)
  [158, 250)  eq 4.6 / F_iso                                      (-)

Subject scaling (uniform, exact). p holds a mass factor mu and a length factor lambda. The scaled
body has masses mu m, mass centres and all frame/joint positions lambda r, inertias mu lambda^2 I,
contact points lambda r, muscle-tendon lengths and moment arms lambda l(q), lambda R(q) (the fits
are functions of angles only). Its inverse dynamics follows from the reference body's by similarity
(Lagrangian L_s(q) = mu lambda^2 L_ref(q~) with g -> g / lambda):
  tau_s(q, v, a, F) = D * ID_ref(q~, v~, a~, F / (mu lambda); gravity g / lambda),
  q~ = q with the translational coordinates divided by lambda (likewise v~, a~),
  D = mu lambda^2 on rotational rows, mu lambda on translational rows.
Contact points move with lambda x (reference positions/velocities at q~, v~). Body weight
BW = mu m_model |g| sets k = 100 BW/m. Virtual subjects (`subject_parameters`): height
sqrt(mass / BMI), lambda = height / reference height, mu = mass / model mass; l_CE,opt and l_SEE,slack
in p are absolute (file value x lambda x any factor). The reference height (`reference_height_m`)
is the height of the acromion markers above the sole plane (lowest contact points) at the default
posture divided by Winter's acromion fraction 0.818 (Hamner model: 1.779 m; its mass with
massless tali: 74.96 kg).

Prosthesis (`prosthesis_side`, right by default in studies): the 12 lower-leg muscles of that side
(`modifications.LOWER_LEG_MUSCLES`) get stimulation and activation bounds [0, 0] and F_iso = 1e-4 N
in p0; ankle: quadratic spring disabled (1 N m/rad^2), linear spring and damper from p
(600 N m/rad, 15 N m s/rad); MTP and subtalar held by 5000 N m/rad (`passive_moments.
prosthesis_passive`).

Alignment (prosthesis side only; values in p, rad and m; signs in `modifications.ALIGNMENT_AXES`):
flexion (+ distal tibia posterior, about the knee frame's -z), abduction (+ distal tibia away from
the midline, about -x on the right), internal rotation (+ tibia's front turns medially, about +y),
anterior translation (+x) and lateral translation (+z on the right), applied as X_A between the
knee's child frame and the tibia (rotations body-fixed in that order, translation not rotated).
Approximation: the muscle path fits are of the unaligned geometry, so knee-crossing muscles that
attach to the tibia (hamstrings, gracilis, sartorius, vasti, rectus femoris, gastrocnemii, tensor
fasciae latae) keep their unaligned lengths and moment arms; ankle muscles of that side are removed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

import casadi as ca
import numpy as np

from gaitstudy.model.osim import dynamics as dyn
from gaitstudy.model.osim import joint_loads as jl
from gaitstudy.model.osim import kinematics as kin
from gaitstudy.model.osim import modifications as mod
from gaitstudy.model.osim import path_fits as pf
from gaitstudy.model.osim import pennated_muscle as pm
from gaitstudy.model.osim.ground_contact import (ContactParameters, contact_force, hamner_contact_points,
                                                 point_kinematics)
from gaitstudy.model.osim.passive_moments import PassiveParameters, passive_moments, prosthesis_passive
from gaitstudy.model.osim.reader import read_osim
from gaitstudy.model.parameter_vector import ParameterLayout

HAMNER_PATH = str(Path(__file__).resolve().parents[2] / "data" / "models" / "FullBodyModel_Hamner2010_v2_0.osim")
REMOVED_FISO_N = 1.0e-4
ARM_TORQUE_LIMIT_NM = 100.0

SCALAR_BLOCKS = ("mass_scale", "length_scale", "friction_velocity_m_per_s")
#: eq 4.4-4.5's v0 (section 4.2.1), p0's value; larger values in p smooth the friction for a continuation
FRICTION_VELOCITY_M_PER_S = 1.0e-4
MUSCLE_BLOCKS = ("fiso_n", "lceopt_m", "see_slack_m", "vmax_lceopt_per_s", "t_act_s", "t_deact_s",
                 "width_sq")
PROSTHESIS_BLOCKS = ("prosthesis_stiffness", "prosthesis_damping", "alignment_flexion",
                     "alignment_abduction", "alignment_rotation", "alignment_ap", "alignment_ml")
ALIGNMENT_BLOCKS = PROSTHESIS_BLOCKS[2:]


@dataclass(frozen=True)
class Layout3D(ParameterLayout):
    """ParameterLayout whose per-muscle blocks are named after the 3D model's muscles. Blocks:
    mass_scale, length_scale, friction_velocity_m_per_s (eq 4.4-4.5's v0, m/s) (1 each); fiso_n,
    lceopt_m, see_slack_m, vmax_lceopt_per_s, t_act_s, t_deact_s, width_sq (92 each);
    prosthesis_stiffness (N m/rad), prosthesis_damping (N m s/rad),
    alignment_flexion, alignment_abduction, alignment_rotation (rad), alignment_ap, alignment_ml (m)."""

    muscle_names: tuple[str, ...] = ()

    @classmethod
    def for_muscles(cls, muscle_names: Sequence[str]) -> "Layout3D":
        n = len(muscle_names)
        blocks = tuple((b, 1) for b in SCALAR_BLOCKS) + tuple((b, n) for b in MUSCLE_BLOCKS)
        blocks += tuple((b, 1) for b in PROSTHESIS_BLOCKS)
        return cls(blocks=blocks, muscle_names=tuple(muscle_names))

    def names(self) -> list[str]:
        out = []
        for name, n in self.blocks:
            out += [name] if n == 1 else [f"{name}[{m}]" for m in self.muscle_names]
        return out


@dataclass(frozen=True)
class _SymbolicMuscles:
    """Duck-typed `PennatedMuscleParameters` whose per-muscle values are CasADi columns (from p),
    so the tested `pennated_muscle` functions apply unchanged."""

    fiso_n: object
    lceopt_m: object
    pennation_opt_rad: np.ndarray
    lslack_see_m: object
    vmax_lceopt_per_s: object
    width: object
    pee_slack: object
    t_act_s: object
    t_deact_s: object
    hill_a: float
    gmax: float
    kpee: float
    umax: float
    k_linear_fiso_per_m: float
    damping_fiso_s_per_lceopt: float

    @property
    def thickness_m(self):
        return self.lceopt_m * ca.DM(np.sin(self.pennation_opt_rad))


class Gait3D:
    """One model variant (able-bodied or prosthesis on `prosthesis_side`). Functions, all with
    inputs (x, xdot, u, p): ``dynamics`` -> f; ``outputs`` -> OUTPUT_DOC signals; ``jacobians`` ->
    f, df/dx, df/dxdot, df/du. Also ``inertial`` (q, v, vdot, p) -> ID without contact (33) and
    ``energy`` (q, v, p) -> kinetic + potential energy of the scaled body."""

    OUTPUT_DOC = {
        "grf": "[R Fx, Fy, Fz, L Fx, Fy, Fz] (N, ground frame: x forward, y up, z right), 8 points per foot",
        "grf_bw": "grf / body weight",
        "contact_forces": "3 x 16 forces (N), column-major, hamner_contact_points order (right then left)",
        "contact_positions": "3 x 16 positions in ground (m)",
        "joint_moments": "muscle + passive + arm torque per coordinate (33, N m; pelvis rows 0)",
        "muscle_moments": "R^T F_SEE per coordinate (33)",
        "passive_moments": "T_pas per coordinate (33)",
        "muscle_forces": "F_SEE (92, N)",
        "muscle_lengths_m": "muscle-tendon lengths l_m (92, m)",
        "activations": "a (92)",
        "lce_m": "contractile element lengths (92, m)",
        "vce_m_per_s": "CE lengthening velocities (92, m/s)",
        "force_length": "force-length factors f(l_CE) (92)",
        "ce_forces": "contractile forces a f(l) g(v) F_iso, without damping (92, N; as Gait2D's ce_forces)",
        "com": "whole-body centre of mass in ground (3, m)",
    }
    # Joint loads (joint_loads.py): the total intersegmental load the parent side exerts on the
    # child through the joint (muscles included, as generalized forces), moment about the joint
    # centre (origin of the child offset frame); side s in (r, l).
    for _s in ("r", "l"):
        OUTPUT_DOC.update({
            f"hip_load_ground_{_s}": "hip load on femur_s: [F xyz (N), M xyz (N m) about the hip centre], ground axes",
            f"hip_load_femur_{_s}": "the same in femur_s axes (x anterior, y up, z right)",
            f"hip_force_{_s}": "resultant hip force |F| (N)",
            f"hip_force_per_kg_{_s}": "|F| / body mass (N/kg; Table IV 'N/BW', BW in kg)",
            f"knee_load_ground_{_s}": "knee load on the tibia side: [F (N), M (N m) about the knee centre], ground axes",
            f"knee_load_femur_{_s}": "the same in femur_s axes (the text's reference frame, section 4.2.3)",
            f"knee_load_tibia_{_s}": "the same in the knee's child frame (tibia_s; before the alignment transform)",
            f"knee_force_{_s}": "resultant knee force |F| (N)",
            f"knee_force_per_kg_{_s}": "|F| / body mass (N/kg)",
            f"knee_abduction_moment_{_s}": "abduction (valgus) moment on the tibia about femur x (N m): -Mx right, +Mx left",
            f"knee_abduction_moment_per_kg_m_{_s}": "knee_abduction_moment / (body mass x height) (N m/(kg m); Table IV x100)",
        })
    del _s

    def __init__(self, prosthesis_side: str | None = None, model_path: str = HAMNER_PATH,
                 fits: pf.PathFits | None = None, arm_torque_limit_nm: float = ARM_TORQUE_LIMIT_NM):
        if prosthesis_side not in (None, "r", "l"):
            raise ValueError(f"prosthesis_side must be None, 'r' or 'l', got {prosthesis_side!r}")
        self.prosthesis_side = prosthesis_side
        self.model_path = str(model_path)
        self.arm_torque_limit_nm = float(arm_torque_limit_nm)
        self.fit_settings = mod.fit_settings()
        self.fits = fits if fits is not None else pf.load_or_fit(model_path, self.fit_settings)
        self.base = mod.chapter4_model(read_osim(model_path))
        self.body_model = (mod.insert_knee_alignment(self.base, prosthesis_side) if prosthesis_side
                           else self.base)
        self.coordinates = kin.coordinate_names(self.base)
        self.muscles = tuple(m.name for m in self.base.muscles)
        if self.fits.muscle_names() != self.muscles:
            raise ValueError("path fits do not belong to this model's muscles")
        self.nq, self.nm = len(self.coordinates), len(self.muscles)
        self.arm_coordinates = mod.ARM_TORQUE_COORDINATES
        self.nx = 2 * self.nq + 2 * self.nm
        self.nu = self.nm + len(self.arm_coordinates)
        self.muscle_driven = True
        self.removed = mod.removed_muscles(prosthesis_side) if prosthesis_side else ()
        self.param_layout = Layout3D.for_muscles(self.muscles)
        self.np = self.param_layout.size
        self.state_names = ([f"q_{c}" for c in self.coordinates] + [f"v_{c}" for c in self.coordinates]
                            + [f"a_{m}" for m in self.muscles] + [f"s_{m}" for m in self.muscles])
        self.control_names = [f"u_{m}" for m in self.muscles] + [f"tau_{c}" for c in self.arm_coordinates]
        self.muscle_file = pm.PennatedMuscleParameters.from_osim(self.base.muscles)
        self.passive = self._passive_parameters()
        self.contact_points = hamner_contact_points()
        self.model_mass_kg = float(sum(b.mass_kg for b in self.base.bodies))
        self.gravity = np.asarray(self.base.gravity_m_s2, dtype=float)
        self.reference_height_m = self._reference_height()
        self.p0 = self.reference_parameters()
        self._build()

    # ------------------------------------------------------------------ indices
    @property
    def Q(self) -> slice:
        return slice(0, self.nq)

    @property
    def V(self) -> slice:
        return slice(self.nq, 2 * self.nq)

    @property
    def A(self) -> slice:
        return slice(2 * self.nq, 2 * self.nq + self.nm)

    @property
    def S(self) -> slice:
        return slice(2 * self.nq + self.nm, self.nx)

    def _passive_parameters(self) -> PassiveParameters:
        params = PassiveParameters.for_model(self.base)
        if self.prosthesis_side:
            params = prosthesis_passive(params, self.prosthesis_side)
            # the ankle's spring and damper come from p (added in _build)
            params = params.with_values(f"ankle_angle_{self.prosthesis_side}", k_linear=0.0, damping=0.0)
        return params

    def _reference_height(self) -> float:
        q0 = np.zeros(self.nq)
        markers = kin.marker_positions(self.base, q0)
        acromion = np.mean([float(markers[n][1]) for n in ("R.Acromium", "L.Acromium")])
        pos, _ = point_kinematics(self.base, q0, q0, self.contact_points)
        sole = float(np.min(np.asarray(pos)[1, :]))
        return (acromion - sole) / mod.ACROMION_HEIGHT_FRACTION

    # ------------------------------------------------------------------ parameters
    def reference_parameters(self) -> np.ndarray:
        """p of the unscaled model (mu = lambda = 1, v0 = 1e-4 m/s, file muscle values, width^2 =
        KshapeActive, prosthesis 600 N m/rad and 15 N m s/rad, no misalignment; removed muscles F_iso
        1e-4)."""
        mp = self.muscle_file
        values = {"mass_scale": 1.0, "length_scale": 1.0, "friction_velocity_m_per_s": FRICTION_VELOCITY_M_PER_S,
                  "fiso_n": mp.fiso_n.copy(), "lceopt_m": mp.lceopt_m,
                  "see_slack_m": mp.lslack_see_m, "vmax_lceopt_per_s": mp.vmax_lceopt_per_s,
                  "t_act_s": mp.t_act_s, "t_deact_s": mp.t_deact_s, "width_sq": mp.width ** 2,
                  "prosthesis_stiffness": 600.0 if self.prosthesis_side else 0.0,
                  "prosthesis_damping": 15.0 if self.prosthesis_side else 0.0}
        for name in ALIGNMENT_BLOCKS:
            values[name] = 0.0
        for name in self.removed:
            values["fiso_n"][self.muscles.index(name)] = REMOVED_FISO_N
        return self.pack(values)

    def pack(self, values: Mapping[str, object]) -> np.ndarray:
        p = np.zeros(self.np)
        slices = self.param_layout.slices()
        missing = set(slices) - set(values)
        if missing:
            raise ValueError(f"missing parameter blocks {sorted(missing)}")
        for name, sl in slices.items():
            p[sl] = values[name]
        return p

    def subject_parameters(self, mass_kg: float, bmi: float, factors: Mapping[str, np.ndarray] | None = None,
                           alignment: Mapping[str, float] | None = None, p=None) -> np.ndarray:
        """p of a virtual subject (section 4.2.3): height sqrt(mass / BMI), lambda = height /
        reference height, mu = mass / model mass; l_CE,opt and l_SEE,slack x lambda; `factors`
        multiply per-muscle blocks (fiso_n, lceopt_m, vmax_lceopt_per_s, t_act_s, t_deact_s,
        width_sq: the +-5 % variation); `alignment` sets alignment_* blocks (rad, m)."""
        base = self.param_layout.unpack(np.asarray(self.p0 if p is None else p, dtype=float).copy())
        lam = math.sqrt(mass_kg / bmi) / self.reference_height_m
        values = {k: np.array(v, dtype=float) for k, v in base.items()}
        values["mass_scale"] = mass_kg / self.model_mass_kg
        values["length_scale"] = lam
        values["lceopt_m"] = values["lceopt_m"] * lam
        values["see_slack_m"] = values["see_slack_m"] * lam
        for name, factor in (factors or {}).items():
            if name not in MUSCLE_BLOCKS:
                raise KeyError(f"no per-muscle block {name!r}")
            values[name] = values[name] * np.asarray(factor, dtype=float)
        for name in self.removed:
            values["fiso_n"][self.muscles.index(name)] = REMOVED_FISO_N
        for name, value in (alignment or {}).items():
            if name not in ALIGNMENT_BLOCKS:
                raise KeyError(f"no alignment block {name!r}")
            values[name] = float(value)
        return self.pack(values)

    def with_friction_velocity(self, v0_m_per_s: float, p=None) -> np.ndarray:
        """``p`` (default p0) with eq 4.4-4.5's v0 (m/s) replaced: the steps of a friction
        continuation (``ocp.continuation.friction_continuation``)."""
        if not v0_m_per_s > 0:
            raise ValueError(f"friction velocity must be positive, got {v0_m_per_s!r}")
        p = np.array(self._p(p), dtype=float)
        p[self.param_layout.slices()["friction_velocity_m_per_s"]] = v0_m_per_s
        return p

    def body_weight(self, p=None) -> float:
        P = self.param_layout.unpack(np.asarray(self.p0 if p is None else p, dtype=float))
        return float(P["mass_scale"][0]) * self.model_mass_kg * float(np.linalg.norm(self.gravity))

    # ------------------------------------------------------------------ construction
    def _reference_vector(self, values, lam, alignment):
        """The body model's q~ (translations / lambda) from the 33 values and, with a prosthesis, the
        five alignment values (rad, m)."""
        index = {c: i for i, c in enumerate(self.coordinates)}
        motion = {c.name: c.motion for c in self.body_model.coordinates()}
        align_names = mod.alignment_coordinate_names(self.prosthesis_side) if self.prosthesis_side else ()
        entries = []
        for name in kin.coordinate_names(self.body_model):
            if name in index:
                value = values[index[name]]
            else:
                value = alignment[align_names.index(name)] if alignment is not None else 0.0
            entries.append(value / lam if motion[name] == "translational" else value)
        return ca.vertcat(*entries)

    def _build(self) -> None:
        nq, nm = self.nq, self.nm
        x, xdot = ca.SX.sym("x", self.nx), ca.SX.sym("xdot", self.nx)
        u, p = ca.SX.sym("u", self.nu), ca.SX.sym("p", self.np)
        P = self.param_layout.unpack(p)
        mu, lam = P["mass_scale"], P["length_scale"]
        q, v, a, s = x[self.Q], x[self.V], x[self.A], x[self.S]
        qdot, vdot, adot, sdot = xdot[self.Q], xdot[self.V], xdot[self.A], xdot[self.S]
        stim, tau_arm_u = u[:nm], u[nm:]
        alignment = ca.vertcat(*[P[b] for b in ALIGNMENT_BLOCKS]) if self.prosthesis_side else None
        zeros5 = ca.DM.zeros(5) if self.prosthesis_side else None

        q_ref = self._reference_vector(q, lam, alignment)
        v_ref = self._reference_vector(v, lam, zeros5)
        a_ref = self._reference_vector(vdot, lam, zeros5)
        keep = [kin.coordinate_names(self.body_model).index(c) for c in self.coordinates]
        translational = np.array([c.motion == "translational" for c in self.base.coordinates()])
        d_scale = ca.vertcat(*[mu * lam if t else mu * lam ** 2 for t in translational])
        g_ref = ca.DM(self.gravity) / lam

        # ground contact on the scaled body
        pos_ref, vel_ref = point_kinematics(self.body_model, q_ref, v_ref, self.contact_points)
        pos, vel = lam * pos_ref, lam * vel_ref
        bw = mu * self.model_mass_kg * float(np.linalg.norm(self.gravity))
        forces = bw * contact_force(pos, vel, ContactParameters(body_weight_n=1.0), P["friction_velocity_m_per_s"])
        external = [(pt.body, pt.location_m, forces[:, i] / (mu * lam)) for i, pt in enumerate(self.contact_points)]

        tau_ref = dyn.inverse_dynamics(self.body_model, q_ref, v_ref, a_ref, external, gravity=g_ref)
        tau_id = d_scale * tau_ref[keep]
        tau_free = dyn.inverse_dynamics(self.body_model, q_ref, v_ref, a_ref, (), gravity=g_ref)
        tau_inertial = d_scale * tau_free[keep]

        # muscles
        lengths_ref, arms_ref = pf.length_and_moment_arms(self.fits, q, coordinate_names=self.coordinates)
        l_m = lam * lengths_ref
        mp = self.muscle_file
        sym = _SymbolicMuscles(
            fiso_n=P["fiso_n"], lceopt_m=P["lceopt_m"], pennation_opt_rad=mp.pennation_opt_rad,
            lslack_see_m=P["see_slack_m"], vmax_lceopt_per_s=P["vmax_lceopt_per_s"], width=ca.sqrt(P["width_sq"]),
            pee_slack=ca.DM(mp.pee_slack), t_act_s=P["t_act_s"], t_deact_s=P["t_deact_s"], hill_a=mp.hill_a,
            gmax=mp.gmax, kpee=mp.kpee, umax=mp.umax, k_linear_fiso_per_m=mp.k_linear_fiso_per_m,
            damping_fiso_s_per_lceopt=mp.damping_fiso_s_per_lceopt)
        st = pm.muscle_state(a, s, sdot, l_m, sym)
        contraction = (st.f_see_n - (st.f_ce_n + st.f_pee_n) * st.cos_pennation) / P["fiso_n"]
        activation = pm.activation_residual(adot, a, stim, sym)
        tau_mus = lam * ca.mtimes(arms_ref.T, st.f_see_n)

        # arm torques and passive moments
        tau_arm = ca.SX.zeros(nq)
        for k, name in enumerate(self.arm_coordinates):
            tau_arm[self.coordinates.index(name)] = tau_arm_u[k]
        t_pas = passive_moments(q, v, self.passive)
        if self.prosthesis_side:
            i = self.coordinates.index(f"ankle_angle_{self.prosthesis_side}")
            spring = ca.SX.zeros(nq)
            spring[i] = -P["prosthesis_stiffness"] * q[i] - P["prosthesis_damping"] * v[i]
            t_pas = t_pas + spring

        f = ca.vertcat(qdot - v, tau_id - tau_mus - tau_arm - t_pas, activation, contraction)

        # outputs
        grf = ca.vertcat(ca.sum2(forces[:, :8]), ca.sum2(forces[:, 8:]))
        poses = kin.body_poses(self.body_model, q_ref)
        com_ref = 0
        for body in self.body_model.bodies:
            rot, origin = poses[body.name]
            com_ref = com_ref + body.mass_kg * (origin + ca.mtimes(rot, ca.DM(body.mass_center_m)))
        out = {
            "grf": grf, "grf_bw": grf / bw,
            "contact_forces": ca.vec(forces), "contact_positions": ca.vec(pos),
            "joint_moments": tau_mus + tau_arm + t_pas, "muscle_moments": tau_mus, "passive_moments": t_pas,
            "muscle_forces": st.f_see_n, "muscle_lengths_m": l_m, "activations": a,
            "lce_m": st.l_ce_m, "vce_m_per_s": st.v_ce_m_per_s, "force_length": st.force_length,
            "ce_forces": P["fiso_n"] * a * st.force_length * st.force_velocity,
            "com": lam * com_ref / self.model_mass_kg,
        }
        out.update(self._joint_load_outputs(q_ref, v_ref, a_ref, external, g_ref, mu, lam))
        args, names = [x, xdot, u, p], ["x", "xdot", "u", "p"]
        self.dynamics = ca.Function("gait3d_dynamics", args, [f], names, ["f"])
        self.output_names = list(out)
        self.outputs = ca.Function("gait3d_outputs", args, list(out.values()), names, self.output_names)
        self.jacobians = ca.Function(
            "gait3d_jacobians", args, [f, ca.jacobian(f, x), ca.jacobian(f, xdot), ca.jacobian(f, u)],
            names, ["f", "df_dx", "df_dxdot", "df_du"])
        self.inertial = ca.Function("gait3d_inertial", [q, v, vdot, p], [tau_inertial],
                                    ["q", "v", "vdot", "p"], ["tau"])
        energy = (mu * lam ** 2 * dyn.kinetic_energy(self.body_model, q_ref, v_ref)
                  + mu * lam * dyn.potential_energy(self.body_model, q_ref))
        self.energy = ca.Function("gait3d_energy", [q, v, p], [energy], ["q", "v", "p"], ["energy"])

    def _joint_load_outputs(self, q_ref, v_ref, a_ref, external, g_ref, mu, lam) -> dict:
        """The joint-load outputs (OUTPUT_DOC) of the scaled body by similarity: the reference
        body's loads at (q~, v~, a~) with g / lambda and the forces / (mu lambda), then forces x
        mu lambda and moments x mu lambda^2 (directions are scale-free)."""
        joints = [f"{j}_{s}" for s in ("r", "l") for j in ("hip", "knee")]
        loads = jl.joint_loads(self.body_model, q_ref, v_ref, a_ref, external, gravity=g_ref, joints=joints)
        mass, height = mu * self.model_mass_kg, lam * self.reference_height_m
        out = {}
        for side in ("r", "l"):
            for j in ("hip", "knee"):
                load = loads[f"{j}_{side}"]
                frames = {"ground": "ground", "femur": "child" if j == "hip" else "parent"}
                if j == "knee":
                    frames["tibia"] = "child"
                for label, frame in frames.items():
                    out[f"{j}_load_{label}_{side}"] = ca.vertcat(mu * lam * getattr(load, f"force_{frame}"),
                                                                mu * lam ** 2 * getattr(load, f"moment_{frame}"))
                resultant = mu * lam * ca.norm_2(load.force_ground)
                out[f"{j}_force_{side}"] = resultant
                out[f"{j}_force_per_kg_{side}"] = resultant / mass
            abduction = jl.abduction_moment(mu * lam ** 2 * loads[f"knee_{side}"].moment_parent[0], side)
            out[f"knee_abduction_moment_{side}"] = abduction
            out[f"knee_abduction_moment_per_kg_m_{side}"] = abduction / (mass * height)
        return out

    # ------------------------------------------------------------------ interface
    def structure_key(self) -> tuple:
        """What is compiled in (everything but p): (actuation, prosthesis side, *constants), the form
        the collocation core reads (`model.interface.GaitModel`)."""
        return ("muscles", self.prosthesis_side, "gait3d", pf.file_sha256(self.model_path),
                pf.settings_key(self.fit_settings), self.arm_torque_limit_nm, tuple(self.passive.k_quadratic), tuple(self.passive.k_linear),
                tuple(self.passive.lower), tuple(self.passive.upper))

    def collocation_spec(self):
        """What the collocation core reads from the model (`gait3d_interface.collocation_spec`)."""
        if getattr(self, "_collocation_spec", None) is None:
            from gaitstudy.model.osim.gait3d_interface import collocation_spec
            self._collocation_spec = collocation_spec(self)
        return self._collocation_spec

    def description(self, p=None) -> dict:
        """The model as a solution records it (as `Gait2D.description`): height lambda x reference
        height and mass mu x model mass of ``p`` (default p0)."""
        P = self.param_layout.unpack(np.asarray(self._p(p), dtype=float))
        return {"actuation": "muscles", "prosthesis_side": self.prosthesis_side,
                "height_m": float(P["length_scale"][0]) * self.reference_height_m,
                "mass_kg": float(P["mass_scale"][0]) * self.model_mass_kg,
                "parameter_names": self.param_layout.names()}

    def _p(self, p):
        return self.p0 if p is None else p

    def residual(self, x, xdot, u, p=None) -> np.ndarray:
        return np.asarray(self.dynamics(x, xdot, u, self._p(p))).ravel()

    def evaluate(self, x, xdot, u, p=None) -> dict[str, np.ndarray]:
        res = self.outputs(x=x, xdot=xdot, u=u, p=self._p(p))
        return {k: np.asarray(v).ravel(order="F") for k, v in res.items()}

    def muscle_lengths(self, q, p=None) -> np.ndarray:
        P = self.param_layout.unpack(np.asarray(self._p(p), dtype=float))
        lengths, _ = pf.length_and_moment_arms(self.fits, np.asarray(q, dtype=float), coordinate_names=self.coordinates)
        return float(P["length_scale"][0]) * np.asarray(lengths).ravel()

    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Stimulations in [0, 1] ([0, 0] for removed muscles), arm torques +-arm_torque_limit_nm."""
        lo, hi = np.zeros(self.nu), np.ones(self.nu)
        for name in self.removed:
            hi[self.muscles.index(name)] = 0.0
        lo[self.nm:], hi[self.nm:] = -self.arm_torque_limit_nm, self.arm_torque_limit_nm
        return lo, hi

    def state_bounds(self, p=None) -> tuple[np.ndarray, np.ndarray]:
        """q within the coordinate ranges (gait ranges, file ranges for pelvis and arms; pelvis
        translations x lambda), v within +-50, a in [0, 1] ([0, 0] removed), s in
        [0.05, 2.5] l_CE,opt (of p)."""
        P = self.param_layout.unpack(np.asarray(self._p(p), dtype=float))
        lam = float(P["length_scale"][0])
        lo, hi = np.full(self.nx, -np.inf), np.full(self.nx, np.inf)
        for i, c in enumerate(self.base.coordinates()):
            f = lam if c.motion == "translational" else 1.0
            lo[i], hi[i] = c.range[0] * f, c.range[1] * f
        lo[self.V], hi[self.V] = -50.0, 50.0
        lo[self.A], hi[self.A] = 0.0, 1.0
        for name in self.removed:
            hi[self.A.start + self.muscles.index(name)] = 0.0
        lo[self.S], hi[self.S] = 0.05 * P["lceopt_m"], 2.5 * P["lceopt_m"]
        return lo, hi
