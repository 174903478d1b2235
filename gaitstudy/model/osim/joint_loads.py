"""Intersegmental (joint reaction) loads of an OpenSim model as CasADi expressions, for chapter IV's
outcomes (section 4.2.3: resultant knee and hip reaction force, knee abduction moment).

The load of a joint is the force F (N) and moment M (N m) its parent side exerts on its child body,
i.e. what keeps the child subtree S (the child and every body distal to it) in its motion:

    F = sum_{i in S} (m_i a_ci - m_i g) - sum_{k on S} F_k
    M = dH_J/dt - sum_{i in S} (c_i - J) x m_i g - sum_{k on S} (r_k - J) x F_k

with a_ci, c_i the mass-centre accelerations and positions, H_J = sum (c_i - J) x m_i v_ci + I_i w_i
the subtree's angular momentum about the joint centre J, dH_J/dt its rate with J held fixed in
ground at its current place (so M is the moment about J), and F_k the external point forces at r_k.
J is the origin of the joint's child offset frame M (OpenSim's JointReaction point for a load
"on the child"); for Hamner's knee it moves on the femur with the SimmSpline translations.

These are the total loads across the joint: in these models the muscles are not point forces on the
bodies (they act as generalized forces through their moment arms), so F and M hold the joint
contact, the ligaments and the muscles crossing the joint together. They are not OpenSim's
JointReaction loads (which leave out the muscles' path forces), and their projection on the joint's
motion subspace is the joint's generalized force (S^T [M; F] = tau of `inverse_dynamics`).

Computed by the RNEA of `dynamics.newton_euler` (its f_i, moved from the body origin to J).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import casadi as ca
import numpy as np

from gaitstudy.model.osim import dynamics as dyn
from gaitstudy.model.osim.elements import OsimModel, Vec3
from gaitstudy.model.osim.kinematics import joint_tree

LEFT_RIGHT = ("r", "l")


@dataclass(frozen=True)
class JointLoad:
    """The load of one joint (parent side on child), about the joint centre J (the origin of the
    child offset frame), with its components in three frames: child body, parent body, ground.
    Forces in N, moments in N m (3 x 1 CasADi columns)."""

    joint: str
    parent: str
    child: str
    centre_child: np.ndarray  # J in child body coordinates (m)
    force_child: object
    moment_child: object
    force_parent: object
    moment_parent: object
    force_ground: object
    moment_ground: object

    def in_frame(self, frame: str):
        """[F; M] (6 x 1) with components in "child", "parent" or "ground" axes."""
        if frame not in ("child", "parent", "ground"):
            raise ValueError(f"frame must be child, parent or ground, got {frame!r}")
        return ca.vertcat(getattr(self, f"force_{frame}"), getattr(self, f"moment_{frame}"))


def joint_loads(model: OsimModel, q, qd, qdd, external: Sequence[dyn.ExternalForce] = (),
                gravity: Vec3 | None = None, joints: Sequence[str] | None = None) -> dict[str, JointLoad]:
    """Joint name -> `JointLoad` for the named joints (all by default), at the state (q, qd, qdd)
    in the order of `model.coordinates()` (SX, MX or DM; numpy is taken as DM). `external` lists
    (body, local point, force in ground) and `gravity` overrides model.gravity_m_s2, as in
    `dynamics.inverse_dynamics`. Module docstring for the definition."""
    tree = {joint.name: (joint, parent, child) for joint, parent, child in joint_tree(model)}
    names = list(tree) if joints is None else list(joints)
    unknown = [n for n in names if n not in tree]
    if unknown:
        raise ValueError(f"no such joints: {unknown}")
    ne = dyn.newton_euler(model, q, qd, qdd, external, gravity)
    out = {}
    for name in names:
        joint, parent, child = tree[name]
        moment_origin, force = ne.transmitted[child]
        centre = np.asarray(joint.child.translation_m, dtype=float)
        moment = moment_origin - ca.cross(ca.DM(centre), force)  # n_J = n_O - (J - O) x f
        r_parent, _ = ne.relative[child]
        r_ground = ne.rotation[child]
        out[name] = JointLoad(
            name, parent, child, centre, force, moment,
            ca.mtimes(r_parent, force), ca.mtimes(r_parent, moment),
            ca.mtimes(r_ground, force), ca.mtimes(r_ground, moment))
    return out


def abduction_moment(moment_x, side: str):
    """Abduction (valgus) component of a moment on the tibia from its x component in a frame whose
    x axis is anterior (femur or tibia; OpenSim leg frames, x forward, y up, z right on both sides):
    positive = turning the distal tibia away from the midline, i.e. about -x on the right and +x on
    the left (the sense of `modifications.ALIGNMENT_AXES`' abduction)."""
    if side not in LEFT_RIGHT:
        raise ValueError(f"side must be 'r' or 'l', got {side!r}")
    return -moment_x if side == "r" else moment_x
