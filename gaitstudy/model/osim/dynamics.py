"""Inverse dynamics of an OpenSim model as CasADi expressions: dissertation eq. 4.1,
M(q) qdd + C(q, qd) qd + G(q) = tau + J_c^T F_c (+ T_pas, not here), solved for

    tau = M(q) qdd + C(q, qd) qd + G(q) - J_c^T F_c

by the recursive Newton-Euler algorithm over the joint tree, in body coordinates (Featherstone's
RNEA with spatial vectors written as pairs of 3-vectors [angular; linear], linear part at the body
origin). Each joint's motion subspace S(q) and its velocity product c = (dS/dt) qd come from AD of
the joint's pose (`kinematics.joint_function`); gravity enters as an upward acceleration of ground
(a_0 = -g), so tau includes G. External forces are point forces given in ground on stations of
bodies; they are subtracted (tau is what the joints must supply besides them), the sign of OpenSim's
InverseDynamicsSolver with applied forces (the OpenSim fixture has none, so that part is checked
against -J^T F only). Massless bodies have no inertia, as in OpenSim.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Sequence

import casadi as ca
import numpy as np

from gaitstudy.model.osim.elements import Body, OsimModel, Vec3
from gaitstudy.model.osim.kinematics import (GROUND, as_casadi, body_poses, body_velocities,
                                             coordinate_slices, joint_function, joint_tree)

ExternalForce = tuple  # (body name, local point (3,), force in ground (3,))


def inertia_matrix(body: Body) -> np.ndarray:
    """The 3x3 inertia about the mass centre, in body coordinates (Ixx Iyy Izz Ixy Ixz Iyz). As in
    OpenSim (Body::getInertia), a massless body (|mass| <= machine epsilon) has zero inertia whatever
    the file says."""
    if abs(body.mass_kg) <= np.finfo(float).eps:
        return np.zeros((3, 3))
    ixx, iyy, izz, ixy, ixz, iyz = body.inertia_kg_m2
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]], dtype=float)


def _inertia_times(body: Body, motion):
    """Spatial inertia about the body origin times a spatial motion (w, v): the momentum-like force
    (Ic w + c x h, h) with h = m (v + w x c)."""
    w, v = motion
    m = float(body.mass_kg)
    c = ca.DM(np.asarray(body.mass_center_m, dtype=float))
    h = m * (v + ca.cross(w, c))
    return ca.mtimes(ca.DM(inertia_matrix(body)), w) + ca.cross(c, h), h


def _cross_motion(a, b):
    """Spatial cross product of motions a x b."""
    (wa, va), (wb, vb) = a, b
    return ca.cross(wa, wb), ca.cross(wa, vb) + ca.cross(va, wb)


def _cross_force(motion, force):
    """Spatial cross product of a motion with a force, v x* f."""
    (w, v), (n, f) = motion, force
    return ca.cross(w, n) + ca.cross(v, f), ca.cross(w, f)


@dataclass(frozen=True)
class NewtonEuler:
    """What one RNEA pass (`newton_euler`) computes.

    tau          generalized forces (n x 1), as `inverse_dynamics`
    rotation     body name -> R ground-from-body (3 x 3); ground included
    relative     child body name -> (R, p), its pose in its parent body (joint_function's R, p)
    transmitted  child body name -> (n, f), body coordinates: the spatial force its joint's parent
                 side exerts on it (N m about the body origin, N), i.e. the subtree's
                 I a + v x* I v - gravity - external (Featherstone's f_i)
    """

    tau: object
    rotation: dict
    relative: dict
    transmitted: dict


def inverse_dynamics(model: OsimModel, q, qd, qdd, external: Sequence[ExternalForce] = (),
                     gravity: Vec3 | None = None):
    """tau (n x 1) = M qdd + C qd + G - sum over `external` of J_p^T F, with q, qd, qdd in the order
    of `model.coordinates()` (SX, MX or DM; numpy is taken as DM). `external` lists
    (body, local point, force in ground). `gravity` overrides model.gravity_m_s2 (e.g. zeros; may be a CasADi 3-vector)."""
    return newton_euler(model, q, qd, qdd, external, gravity).tau


def newton_euler(model: OsimModel, q, qd, qdd, external: Sequence[ExternalForce] = (),
                 gravity: Vec3 | None = None) -> NewtonEuler:
    """The RNEA of `inverse_dynamics` (same arguments), keeping the bodies' rotations and the
    spatial forces transmitted across the joints (`NewtonEuler`)."""
    q, qd, qdd = as_casadi(q), as_casadi(qd), as_casadi(qdd)
    n = len(model.coordinates())
    if not (q.shape[0] == qd.shape[0] == qdd.shape[0] == n):
        raise ValueError(f"q, qd, qdd must have {n} rows, got {q.shape[0]}, {qd.shape[0]}, {qdd.shape[0]}")
    if isinstance(gravity, (ca.SX, ca.MX, ca.DM)):
        g = ca.reshape(gravity, 3, 1)  # symbolic gravity (e.g. g / length scale in gait3d)
    else:
        g = ca.DM(np.asarray(model.gravity_m_s2 if gravity is None else gravity, dtype=float))
    bodies = {b.name: b for b in model.bodies}
    slices = coordinate_slices(model)
    tree = joint_tree(model)

    # Forward pass: ground rotation (for external forces), velocities and accelerations in body
    # coordinates.
    rot = {GROUND: ca.DM.eye(3)}
    vel = {GROUND: (ca.DM.zeros(3), ca.DM.zeros(3))}
    acc = {GROUND: (ca.DM.zeros(3), -g)}
    parts = {}
    for joint, parent, child in tree:
        sl = slices[joint.name]
        nj = sl.stop - sl.start
        qj, qdj, qddj = ((x[sl.start:sl.stop] if nj else ca.DM(0, 1)) for x in (q, qd, qdd))
        r_rel, p_rel, motion, bias = joint_function(joint)(qj, qdj)
        rot[child] = ca.mtimes(rot[parent], r_rel)
        w_p, v_p = vel[parent]
        a_wp, a_vp = acc[parent]
        # Parent motion in child coordinates: (R^T w, R^T (v + w x p)).
        w = ca.mtimes(r_rel.T, w_p)
        v = ca.mtimes(r_rel.T, v_p + ca.cross(w_p, p_rel))
        aw = ca.mtimes(r_rel.T, a_wp)
        av = ca.mtimes(r_rel.T, a_vp + ca.cross(a_wp, p_rel))
        if nj:
            v_joint = ca.mtimes(motion, qdj)
            w, v = w + v_joint[:3], v + v_joint[3:]
            a_joint = ca.mtimes(motion, qddj) + bias
            vj_cross = _cross_motion((w, v), (v_joint[:3], v_joint[3:]))
            aw = aw + a_joint[:3] + vj_cross[0]
            av = av + a_joint[3:] + vj_cross[1]
        vel[child], acc[child] = (w, v), (aw, av)
        parts[child] = (r_rel, p_rel, motion)

    # Body forces: I a + v x* I v - external.
    force = {}
    for _, _, child in tree:
        body = bodies[child]
        ia = _inertia_times(body, acc[child])
        vxiv = _cross_force(vel[child], _inertia_times(body, vel[child]))
        force[child] = (ia[0] + vxiv[0], ia[1] + vxiv[1])
    for body_name, point, f_ground in external:
        if body_name == GROUND:
            continue
        if body_name not in force:
            raise ValueError(f"external force on unknown body {body_name}")
        f_body = ca.mtimes(rot[body_name].T, as_casadi(f_ground))
        r = as_casadi(point)
        n_b, f_b = force[body_name]
        force[body_name] = (n_b - ca.cross(r, f_body), f_b - f_body)

    # Backward pass: tau_j = S^T f, parent collects the child's force.
    tau = [None] * len(tree)
    for index in range(len(tree) - 1, -1, -1):
        joint, parent, child = tree[index]
        r_rel, p_rel, motion = parts[child]
        n_c, f_c = force[child]
        if motion.shape[1]:
            tau[index] = ca.mtimes(motion.T, ca.vertcat(n_c, f_c))
        if parent != GROUND:
            f_parent = ca.mtimes(r_rel, f_c)
            n_parent = ca.mtimes(r_rel, n_c) + ca.cross(p_rel, f_parent)
            n_p, f_p = force[parent]
            force[parent] = (n_p + n_parent, f_p + f_parent)
    pieces = [t for t in tau if t is not None]
    tau_all = ca.vertcat(*pieces) if pieces else type(q)(0, 1)
    relative = {child: parts[child][:2] for _, _, child in tree}
    return NewtonEuler(tau_all, rot, relative, {child: force[child] for _, _, child in tree})


def _symbol_like(x, name: str, n: int):
    return ca.MX.sym(name, n) if isinstance(x, ca.MX) else ca.SX.sym(name, n)


def mass_matrix(model: OsimModel, q):
    """M(q) (n x n) = d tau / d qdd at zero speed and gravity."""
    q = as_casadi(q)
    n = len(model.coordinates())
    if isinstance(q, ca.DM):
        sym = ca.SX.sym("q", n)
        return ca.Function("m", [sym], [mass_matrix(model, sym)])(q)
    qdd = _symbol_like(q, "qdd", n)
    tau = inverse_dynamics(model, q, type(q).zeros(n), qdd, gravity=(0.0, 0.0, 0.0))
    return ca.jacobian(tau, qdd)


def kinetic_energy(model: OsimModel, q, qd):
    """Sum of 1/2 m |v_c|^2 + 1/2 w^T Ic w from the bodies' velocities (independent of M)."""
    poses = body_poses(model, q)
    twists = body_velocities(model, q, qd)
    total = 0
    for body in model.bodies:
        rot, _ = poses[body.name]
        omega, v_origin = twists[body.name]
        c = ca.mtimes(rot, ca.DM(np.asarray(body.mass_center_m, dtype=float)))
        v_c = v_origin + ca.cross(omega, c)
        w_body = ca.mtimes(rot.T, omega)
        total = total + 0.5 * body.mass_kg * ca.dot(v_c, v_c) \
            + 0.5 * ca.dot(w_body, ca.mtimes(ca.DM(inertia_matrix(body)), w_body))
    return total


def potential_energy(model: OsimModel, q):
    """-sum m g . (mass centre in ground)."""
    poses = body_poses(model, q)
    g = ca.DM(np.asarray(model.gravity_m_s2, dtype=float))
    total = 0
    for body in model.bodies:
        rot, pos = poses[body.name]
        com = pos + ca.mtimes(rot, ca.DM(np.asarray(body.mass_center_m, dtype=float)))
        total = total - body.mass_kg * ca.dot(g, com)
    return total


def inverse_dynamics_function(model: OsimModel, points: Sequence[tuple[str, Vec3]] = (),
                              name: str = "inverse_dynamics") -> ca.Function:
    """SX Function (q, qd, qdd[, F]) -> tau; with `points` (body, local point) a fourth input F
    (3 x len(points)) holds the point forces in ground, column by column."""
    n = len(model.coordinates())
    q, qd, qdd = (ca.SX.sym(s, n) for s in ("q", "qd", "qdd"))
    inputs, names = [q, qd, qdd], ["q", "qd", "qdd"]
    external = []
    if points:
        forces = ca.SX.sym("F", 3, len(points))
        inputs.append(forces)
        names.append("F")
        external = [(body, point, forces[:, i]) for i, (body, point) in enumerate(points)]
    return ca.Function(name, inputs, [inverse_dynamics(model, q, qd, qdd, external)], names, ["tau"])


def mass_matrix_function(model: OsimModel, name: str = "mass_matrix") -> ca.Function:
    """SX Function q -> M(q)."""
    q = ca.SX.sym("q", len(model.coordinates()))
    return ca.Function(name, [q], [mass_matrix(model, q)], ["q"], ["M"])


def time_per_call(function: ca.Function, args: Sequence, repeats: int = 200) -> float:
    """Mean wall time (s) of one numeric call of `function` on `args`."""
    function(*args)
    start = time.perf_counter()
    for _ in range(repeats):
        function(*args)
    return (time.perf_counter() - start) / repeats
