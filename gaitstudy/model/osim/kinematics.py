"""Kinematics of an OpenSim model (`elements.OsimModel`) as CasADi expressions, following OpenSim 4
and Simbody exactly.

Conventions (OpenSim's CustomJoint builds a Simbody `MobilizedBody::FunctionBased`):

- A joint connects the parent offset frame F (fixed on the parent body P) to the child offset frame
  M (fixed on the child body B). X_PF and X_BM are the offset frames' poses in their bodies: origin
  at `translation_m`, rotation body-fixed X-Y-Z, R = Rx(a) Ry(b) Rz(c) (Simbody's
  `setRotationToBodyFixedXYZ`).
- SpatialTransform, with f_i the value of TransformAxis i's function and a_i its axis (normalised):
  R_FM = R(f_1, a_1) R(f_2, a_2) R(f_3, a_3), each factor a right-handed rotation about its axis; so
  the first axis is fixed in F, the second is expressed in the frame after the first rotation and the
  third in the frame after the first two (body-fixed, like Euler angles about arbitrary axes);
  p_FM = f_4 a_4 + f_5 a_5 + f_6 a_6, the origin of M in F expressed in F (the translations are
  along axes fixed in the parent offset frame, not rotated with the body).
- X_GB = X_GP X_PF X_FM X_BM^-1. A WeldJoint has X_FM = identity.
- Generalised speeds are the coordinate derivatives (u = qdot for FunctionBased mobilizers).
- Locked and clamped flags are not applied here: every coordinate of `model.coordinates()` is free;
  `fix_coordinates` / `fix_locked_coordinates` give the model with some of them welded.

A pose is (R, p): R the rotation ground-from-body (columns: body axes in ground), p the body origin
in ground. Everything here is a pure function of the model and CasADi values; q may be SX, MX or DM
(a numpy vector is taken as DM), in the order of `model.coordinates()`.
"""
from __future__ import annotations

import dataclasses
from functools import lru_cache
from typing import Mapping, Sequence

import casadi as ca
import numpy as np

from gaitstudy.model.osim.elements import Constant, Frame, Joint, OsimModel, TransformAxis
from gaitstudy.model.osim.functions import evaluate

GROUND = "ground"

Pose = tuple  # (R 3x3, p 3x1), CasADi


# ----------------------------------------------------------------------------- rotations

def body_fixed_xyz(angles) -> np.ndarray:
    """Rx(a) Ry(b) Rz(c) for the numeric angles (a, b, c): OpenSim's <orientation>."""
    a, b, c = (float(v) for v in angles)
    return (_axis_rotation_numeric((1.0, 0.0, 0.0), a) @ _axis_rotation_numeric((0.0, 1.0, 0.0), b)
            @ _axis_rotation_numeric((0.0, 0.0, 1.0), c))


def _axis_rotation_numeric(axis, angle: float) -> np.ndarray:
    return np.array(rotation_about_axis(axis, ca.DM(angle)))


def _unit(axis) -> np.ndarray:
    a = np.asarray(axis, dtype=float)
    norm = np.linalg.norm(a)
    if not norm > 0.0:
        raise ValueError(f"zero axis {axis}")
    return a / norm


def rotation_about_axis(axis, angle):
    """Right-handed rotation by `angle` about the (numeric, normalised here) `axis`:
    R = cos I + sin [a]x + (1 - cos) a a^T, built entry by entry so that terms which are zero in
    the axis are left out (a coordinate axis gives the plain elementary rotation, with exact 1s)."""
    a = _unit(axis)
    if not isinstance(angle, (ca.SX, ca.MX, ca.DM)):
        angle = ca.DM(float(angle))
    cos, sin = ca.cos(angle), ca.sin(angle)
    one_minus_cos = 1 - cos
    cross = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    rows = []
    for i in range(3):
        row = []
        for j in range(3):
            outer = a[i] * a[j]
            if i == j and outer == 1.0:
                entry = type(angle)(1.0)
            else:
                entry = type(angle)(0.0)
                if i == j:
                    entry = entry + cos
                if outer != 0.0:
                    entry = entry + outer * one_minus_cos
                if cross[i, j] != 0.0:
                    entry = entry + cross[i, j] * sin
            row.append(entry)
        rows.append(ca.horzcat(*row))
    return ca.vertcat(*rows)


# ----------------------------------------------------------------------------- frames and joints

def offset_frame_pose(frame: Frame) -> tuple[np.ndarray, np.ndarray]:
    """(R, p) of a PhysicalOffsetFrame in its body (numeric)."""
    return body_fixed_xyz(frame.orientation_rad), np.asarray(frame.translation_m, dtype=float)


def _axis_value(axis: TransformAxis, values: Mapping[str, object]):
    if not axis.coordinates:
        if not isinstance(axis.function, Constant):
            raise ValueError(f"TransformAxis {axis.name} has no coordinate but a {type(axis.function).__name__}")
        return evaluate(axis.function)
    if len(axis.coordinates) != 1:
        raise ValueError(f"TransformAxis {axis.name} depends on {len(axis.coordinates)} coordinates; one is supported")
    return evaluate(axis.function, values[axis.coordinates[0]])


def spatial_transform(joint: Joint, values: Mapping[str, object]):
    """(R_FM, p_FM) of the joint's child offset frame M in its parent offset frame F, with
    `values` mapping the joint's coordinate names to CasADi scalars."""
    if joint.kind == "WeldJoint":
        return ca.DM.eye(3), ca.DM.zeros(3)
    if joint.kind != "CustomJoint":
        raise ValueError(f"joint {joint.name}: kind {joint.kind} is not supported")
    by_name = {a.name: a for a in joint.axes}
    try:
        rotations = [by_name[f"rotation{i}"] for i in (1, 2, 3)]
        translations = [by_name[f"translation{i}"] for i in (1, 2, 3)]
    except KeyError as missing:
        raise ValueError(f"joint {joint.name} lacks TransformAxis {missing}") from None
    rot = ca.DM.eye(3)
    for axis in rotations:
        angle = _axis_value(axis, values)
        if isinstance(axis.function, Constant) and float(angle) == 0.0:
            continue  # R(0, a) = I exactly
        rot = ca.mtimes(rot, rotation_about_axis(axis.axis, angle))
    pos = ca.DM.zeros(3)
    for axis in translations:
        amount = _axis_value(axis, values)
        if isinstance(axis.function, Constant) and float(amount) == 0.0:
            continue
        pos = pos + ca.DM(_unit(axis.axis)) * amount
    return rot, pos


def joint_relative_pose(joint: Joint, values: Mapping[str, object]):
    """(R, p) of the child body in the parent body: X_PF X_FM X_BM^-1."""
    r_pf, p_pf = offset_frame_pose(joint.parent)
    r_bm, p_bm = offset_frame_pose(joint.child)
    r_fm, p_fm = spatial_transform(joint, values)
    r_fm_mb = ca.mtimes(r_fm, ca.DM(r_bm.T))
    rot = ca.mtimes(ca.DM(r_pf), r_fm_mb)
    pos = ca.DM(p_pf) + ca.mtimes(ca.DM(r_pf), p_fm - ca.mtimes(r_fm_mb, ca.DM(p_bm)))
    return rot, pos


@lru_cache(maxsize=None)
def joint_function(joint: Joint) -> ca.Function:
    """SX Function (qj, qdj) -> (R, p, S, c) for one joint, qj its coordinates in joint order:
    R, p the child body's pose in the parent body; S (6 x nj) the joint's motion subspace in child
    body coordinates, [angular; linear] with the linear part the velocity of the child origin
    relative to the parent body, so the joint's relative twist is S qdj; c = (dS/dt) qdj, the
    derivative of the components of S qdj at constant qdj (the velocity-product acceleration of the
    joint). S and c come from AD of the pose."""
    n = len(joint.coordinates)
    qj, qdj = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    values = {c.name: qj[i] for i, c in enumerate(joint.coordinates)}
    for axis in joint.axes:
        for name in axis.coordinates:
            if name not in values:
                raise ValueError(f"joint {joint.name}: TransformAxis {axis.name} uses coordinate {name}, "
                                 f"which is not one of the joint's")
    rot, pos = joint_relative_pose(joint, values)
    rot, pos = ca.SX(rot), ca.SX(pos)
    if n:
        rot_dot = ca.jtimes(rot, qj, qdj)
        omega = vee(ca.mtimes(rot.T, rot_dot))
        vel = ca.mtimes(rot.T, ca.jtimes(pos, qj, qdj))
        twist = ca.vertcat(omega, vel)
        motion = ca.jacobian(twist, qdj)
        bias = ca.jtimes(twist, qj, qdj)
    else:
        motion, bias = ca.SX(6, 0), ca.SX.zeros(6)
    return ca.Function(f"joint_{joint.name}", [qj, qdj], [rot, pos, motion, bias],
                       ["q", "qd"], ["R", "p", "S", "c"])


def vee(skew):
    """The vector w of a skew matrix [w]x (the mean of its two halves)."""
    return 0.5 * ca.vertcat(skew[2, 1] - skew[1, 2], skew[0, 2] - skew[2, 0], skew[1, 0] - skew[0, 1])


# ----------------------------------------------------------------------------- model level

def as_casadi(v):
    """CasADi values pass; anything else (float list, numpy) becomes a DM column."""
    return v if isinstance(v, (ca.SX, ca.MX, ca.DM)) else ca.DM(np.asarray(v, dtype=float).reshape(-1, 1))


def coordinate_slices(model: OsimModel) -> dict[str, slice]:
    """Joint name -> slice of q holding its coordinates."""
    out, start = {}, 0
    for joint in model.joints:
        out[joint.name] = slice(start, start + len(joint.coordinates))
        start += len(joint.coordinates)
    return out


def joint_tree(model: OsimModel) -> list[tuple[Joint, str, str]]:
    """(joint, parent body, child body) in tree order; checks that every parent comes first and every
    body has exactly one joint."""
    known = {GROUND}
    out = []
    for joint in model.joints:
        parent, child = joint.parent.body, joint.child.body
        if parent not in known:
            raise ValueError(f"joint {joint.name}: parent body {parent} has no joint before it")
        if child in known:
            raise ValueError(f"joint {joint.name}: body {child} has a second joint (closed loops are not supported)")
        known.add(child)
        out.append((joint, parent, child))
    missing = {b.name for b in model.bodies} - known
    if missing:
        raise ValueError(f"bodies without a joint: {sorted(missing)}")
    return out


def _joint_values(joint_fn: ca.Function, q, sl: slice, qd=None):
    qj = q[sl.start:sl.stop] if sl.stop > sl.start else ca.DM(0, 1)
    if qd is None:
        qdj = ca.DM.zeros(sl.stop - sl.start)
    else:
        qdj = qd[sl.start:sl.stop] if sl.stop > sl.start else ca.DM(0, 1)
    return joint_fn(qj, qdj)


def body_poses(model: OsimModel, q) -> dict[str, Pose]:
    """Body name -> (R ground-from-body, origin in ground); ground first, then joint order."""
    q = as_casadi(q)
    slices = coordinate_slices(model)
    poses = {GROUND: (ca.DM.eye(3), ca.DM.zeros(3))}
    for joint, parent, child in joint_tree(model):
        r_rel, p_rel, _, _ = _joint_values(joint_function(joint), q, slices[joint.name])
        r_parent, p_parent = poses[parent]
        poses[child] = (ca.mtimes(r_parent, r_rel), p_parent + ca.mtimes(r_parent, p_rel))
    return poses


def body_velocities(model: OsimModel, q, qd) -> dict[str, tuple]:
    """Body name -> (angular velocity, origin velocity), both in ground, by a forward recursion over
    the joints' motion subspaces (no differentiation of q needed, so q may be any CasADi value)."""
    q, qd = as_casadi(q), as_casadi(qd)
    slices = coordinate_slices(model)
    poses = {GROUND: (ca.DM.eye(3), ca.DM.zeros(3))}
    twists = {GROUND: (ca.DM.zeros(3), ca.DM.zeros(3))}
    for joint, parent, child in joint_tree(model):
        sl = slices[joint.name]
        r_rel, p_rel, motion, _ = _joint_values(joint_function(joint), q, sl)
        r_parent, p_parent = poses[parent]
        rot, pos = ca.mtimes(r_parent, r_rel), p_parent + ca.mtimes(r_parent, p_rel)
        poses[child] = (rot, pos)
        omega_parent, vel_parent = twists[parent]
        if sl.stop > sl.start:
            rel = ca.mtimes(motion, qd[sl.start:sl.stop])
            omega = omega_parent + ca.mtimes(rot, rel[:3])
            vel = vel_parent + ca.cross(omega_parent, pos - p_parent) + ca.mtimes(rot, rel[3:])
        else:
            omega, vel = omega_parent, vel_parent + ca.cross(omega_parent, pos - p_parent)
        twists[child] = (omega, vel)
    return twists


def station_position(model: OsimModel, q, body: str, point, poses: Mapping[str, Pose] | None = None):
    """A point fixed on `body` (local coordinates `point`) in ground."""
    rot, pos = (poses or body_poses(model, q))[body]
    return pos + ca.mtimes(rot, as_casadi(point))


def station_velocity(model: OsimModel, q, qd, body: str, point,
                     poses: Mapping[str, Pose] | None = None, twists: Mapping[str, tuple] | None = None):
    """Velocity in ground of a point fixed on `body`."""
    rot, _ = (poses or body_poses(model, q))[body]
    omega, vel = (twists or body_velocities(model, q, qd))[body]
    return vel + ca.cross(omega, ca.mtimes(rot, as_casadi(point)))


def marker_positions(model: OsimModel, q, poses: Mapping[str, Pose] | None = None) -> dict[str, object]:
    """Marker name -> position in ground."""
    poses = poses or body_poses(model, q)
    return {m.name: station_position(model, q, m.body, m.location_m, poses) for m in model.markers}


# ----------------------------------------------------------------------------- reduced models

def fix_coordinates(model: OsimModel, values: Mapping[str, float]) -> OsimModel:
    """The model with the named coordinates welded at the given values: each TransformAxis driven by
    one of them gets the Constant its function takes there, and the coordinate leaves its joint, so
    the returned model's `coordinates()` is the reduced list (the other coordinates keep their
    order). A joint left without coordinates stays a CustomJoint with a constant transform."""
    unknown = set(values) - {c.name for c in model.coordinates()}
    if unknown:
        raise ValueError(f"no such coordinates: {sorted(unknown)}")
    joints = []
    for joint in model.joints:
        if not any(c.name in values for c in joint.coordinates):
            joints.append(joint)
            continue
        axes = []
        for axis in joint.axes:
            if any(name in values for name in axis.coordinates):
                if len(axis.coordinates) != 1:
                    raise ValueError(f"TransformAxis {axis.name} of {joint.name} depends on several coordinates")
                constant = Constant(float(evaluate(axis.function, float(values[axis.coordinates[0]]))))
                axis = dataclasses.replace(axis, coordinates=(), function=constant)
            axes.append(axis)
        joints.append(dataclasses.replace(
            joint, axes=tuple(axes), coordinates=tuple(c for c in joint.coordinates if c.name not in values)))
    return dataclasses.replace(model, joints=tuple(joints))


def fix_locked_coordinates(model: OsimModel) -> OsimModel:
    """`fix_coordinates` for every coordinate the file marks locked, at its default value."""
    return fix_coordinates(model, {c.name: c.default for c in model.coordinates() if c.locked})


def coordinate_names(model: OsimModel) -> tuple[str, ...]:
    return tuple(c.name for c in model.coordinates())


def select_rows(full: OsimModel, reduced_names: Sequence[str]) -> list[int]:
    """Indices in `full`'s q of the named coordinates (e.g. a reduced model's)."""
    index = {name: i for i, name in enumerate(coordinate_names(full))}
    return [index[name] for name in reduced_names]
