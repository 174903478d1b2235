"""The 3D model's `model.interface.CollocationSpec`: what the collocation core reads from `Gait3D`.

  forward coordinate   pelvis_tx (pinned to 0 at point 0; shifted by speed x interval per cycle)
  state scale          q 1 (rad, m), v 3 (rad/s, m/s; as the planar model), a 1, s the reference
                       l_CE,opt of each muscle (s is in metres, 0.02..0.5 m: IPOPT sees s / l_CE,opt)
  residual rows        as state increments over one nominal step h: dq/dt - v and the activation rows
                       times h; eq 4.1 times h / max(M_ii, MIN_INERTIA) (mass-matrix diagonal of the
                       unscaled reference body at the default posture q = 0, the xdot-Jacobian's
                       diagonal there; the contact forces do not depend on xdot); eq 4.6 rows
                       (already / F_iso) unscaled.  The floor keeps the light distal joints (mtp
                       0.0008, pro_sup 0.0013, subtalar 0.008 kg m^2) from reading a 1 N m imbalance
                       as a velocity jump of 50-1000 rad/s over one step
  signals              joint_angles = q[6:33] and joint_velocities = v[6:33] (every coordinate but
                       the six pelvis ones); activations a
  mirror (half cycles) left and right swapped in the coordinates (``_r`` <-> ``_l``), muscles and
                       arm torques; under the reflection z -> -z about the sagittal plane pelvis_list,
                       pelvis_rotation, pelvis_tz, lumbar_bending and lumbar_rotation change sign
                       (the paired leg and arm coordinates are defined mirror-symmetrically)
  point outputs        grf_bw (6: R Fx Fy Fz, L Fx Fy Fz), joint_moments (33)
  tracking             the 17 angles of `reference_gait3d.TRACKED_ANGLES` and the 6 GRF rows
                       against the 3D reference (``ocp.tracking.gait3d_data``, eq 4.14b)
  effort weights       eq 4.14c: stimulation j weighted (V_j / sum V) / 92, V_j = F_iso,j l_CE,opt,j (the
                       volume over a common specific tension; the file's values, so ABLE and TTA share
                       them); arm torque n (N m, as the control is) weighted W_tor / 100 = 1.5
  trunk, shoulder      eq 4.14d: (v_pelvis_tilt + v_lumbar_extension)^2 + (v_pelvis_list +
                       v_lumbar_bending)^2 (the text's x_34 + x_54, x_35 + x_55); eq 4.14e:
                       q_arm_add_r^2 + q_arm_add_l^2 (x_25, x_30)
  not available        asymmetry (planar joint order), metabolic (planar parameter layout and Table I)
"""
from __future__ import annotations

import numpy as np

from gaitstudy.model.interface import CollocationSpec
from gaitstudy.model.osim.reference_gait3d import TRACKED_ANGLES

VELOCITY_SCALE = 3.0
MIN_INERTIA = 0.05  # kg m^2 (or kg): the smallest divisor of an eq 4.1 row (module docstring)
MIRROR_SIGN_FLIPS = ("pelvis_list", "pelvis_rotation", "pelvis_tz", "lumbar_bending", "lumbar_rotation")
UNSUPPORTED_TERMS = ("asymmetry", "metabolic")
ARM_TORQUE_EFFORT_WEIGHT = 150.0 / 100.0  # eq 4.14c: W_tor / 100, W_tor = 150 (section 4.2.2)
TRUNK_VELOCITY_PAIRS = (("pelvis_tilt", "lumbar_extension"), ("pelvis_list", "lumbar_bending"))
SHOULDER_COORDINATES = ("arm_add_r", "arm_add_l")
N_PELVIS = 6


def _swap(name: str) -> str:
    if name.endswith("_r"):
        return name[:-2] + "_l"
    if name.endswith("_l"):
        return name[:-2] + "_r"
    return name


def _mirror(names) -> np.ndarray:
    """Permutation that swaps the _r and _l entries of ``names`` (others stay)."""
    names = list(names)
    return np.array([names.index(_swap(n)) for n in names])


def mirror_maps(model) -> dict[str, np.ndarray]:
    """{"x", "x_sign", "u", "u_sign"}: the mirrored state is x_sign * x[x] (likewise u)."""
    nq, nm = model.nq, model.nm
    q = _mirror(model.coordinates)
    m = _mirror(model.muscles)
    arms = _mirror(model.arm_coordinates)
    q_sign = np.array([-1.0 if c in MIRROR_SIGN_FLIPS else 1.0 for c in model.coordinates])
    x = np.concatenate([q, q + nq, m + 2 * nq, m + 2 * nq + nm])
    x_sign = np.concatenate([q_sign, q_sign, np.ones(2 * nm)])
    u = np.concatenate([m, arms + nm])
    return {"x": x, "x_sign": x_sign, "u": u, "u_sign": np.ones(model.nu)}


def effort_weights(model) -> tuple:
    """Eq 4.14c's weight per control (module docstring)."""
    volume = model.muscle_file.fiso_n * model.muscle_file.lceopt_m
    muscles = volume / volume.sum() / model.nm
    arms = np.full(len(model.arm_coordinates), ARM_TORQUE_EFFORT_WEIGHT)
    return tuple(float(w) for w in np.concatenate([muscles, arms]))


def collocation_spec(model) -> CollocationSpec:
    """The `CollocationSpec` of a `Gait3D` (module docstring)."""
    nq, nx = model.nq, model.nx
    p0 = model.reference_parameters()
    lceopt = model.param_layout.unpack(p0)["lceopt_m"]
    scale = np.ones(nx)
    scale[model.V] = VELOCITY_SCALE
    scale[model.S] = lceopt
    df_dxdot = np.asarray(model.jacobians(np.zeros(nx), np.zeros(nx), np.zeros(model.nu), p0)[2])
    mass_diagonal = np.diag(df_dxdot)
    divisors = [None] * nx
    for i in range(nq):
        divisors[i] = 1.0
        divisors[nq + i] = max(float(mass_diagonal[nq + i]), MIN_INERTIA)
    for i in range(model.A.start, model.A.stop):
        divisors[i] = 1.0
    mirror = mirror_maps(model)
    return CollocationSpec(
        forward_index=model.coordinates.index("pelvis_tx"),
        state_scale=tuple(float(v) for v in scale),
        residual_divisors=tuple(divisors),
        joint_angles=(N_PELVIS, nq), joint_velocities=(nq + N_PELVIS, 2 * nq),
        activations=(model.A.start, model.A.stop),
        mirror_x=tuple(int(i) for i in mirror["x"]), mirror_u=tuple(int(i) for i in mirror["u"]),
        mirror_x_sign=tuple(float(v) for v in mirror["x_sign"]), mirror_u_sign=None,
        point_output_rows=(6, nq), unsupported_terms=UNSUPPORTED_TERMS,
        tracked_states=tuple(model.coordinates.index(c) for c in TRACKED_ANGLES),
        tracked_grf_rows=tuple(range(6)), tracking_reference="gait3d",
        effort_weights=effort_weights(model),
        trunk_velocity_pairs=tuple((nq + model.coordinates.index(a), nq + model.coordinates.index(b))
                                   for a, b in TRUNK_VELOCITY_PAIRS),
        shoulder_states=tuple(model.coordinates.index(c) for c in SHOULDER_COORDINATES))
