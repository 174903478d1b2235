"""Muscle path geometry of an OpenSim model (`elements.OsimModel`), as OpenSim 4's GeometryPath
computes it for paths without wrap objects (the reader refuses wraps):

- the path is the sequence of its *active* points in file order: a PathPoint is always active; a
  MovingPathPoint is always active, at body-frame location (x(q_x), y(q_y), z(q_z)) from its three
  functions; a ConditionalPathPoint is active while its coordinate's value v satisfies
  range[0] - 1e-5 <= v <= range[1] + 1e-5 (OpenSim's `ConditionalPathPoint::isActive` widens the
  inclusive range by 1e-5);
- the length is the sum of the straight distances between consecutive active points in ground.

The moment arm about coordinate q_j is -dl/dq_j (OpenSim's `computeMomentArm` agrees with this
sign; see tools/opensim_reference/README.md).

Two implementations of the same geometry, checked against each other and against OpenSim:

- `path_length` / `path_points_in_ground`: plain numpy for one state (Python decides which points
  are active);
- `path_length_expression` / `path_function`: CasADi, with each conditional point's activity an
  `if_else` on its coordinate, so the length of every state comes from one expression and its
  derivative (the exact moment arms away from the switches) from AD; `lengths_and_moment_arms`
  maps that Function over many states, which is what the polynomial fitting samples with.
"""
from __future__ import annotations

from functools import lru_cache
from typing import Mapping, Sequence

import casadi as ca
import numpy as np

from gaitstudy.model.osim import kinematics as kin
from gaitstudy.model.osim.elements import (AnyPathPoint, ConditionalPathPoint, MovingPathPoint, Muscle,
                                           OsimModel, PathPoint)
from gaitstudy.model.osim.functions import evaluate

CONDITIONAL_TOLERANCE = 1e-5  # OpenSim's ConditionalPathPoint::isActive widens the range by this


# ----------------------------------------------------------------------------- points

def point_coordinates(point: AnyPathPoint) -> tuple[str, ...]:
    """The coordinates a point's activity or body-frame location depends on (not its body's)."""
    if isinstance(point, ConditionalPathPoint):
        return (point.coordinate,)
    if isinstance(point, MovingPathPoint):
        return tuple(dict.fromkeys((point.x_coordinate, point.y_coordinate, point.z_coordinate)))
    if isinstance(point, PathPoint):
        return ()
    raise TypeError(f"not a path point: {point!r}")


def is_active(point: AnyPathPoint, values: Mapping[str, float]) -> bool:
    """Whether the point is part of the path at these coordinate values (name -> float)."""
    if not isinstance(point, ConditionalPathPoint):
        return True
    value = float(values[point.coordinate])
    low, high = point.range
    return low - CONDITIONAL_TOLERANCE <= value <= high + CONDITIONAL_TOLERANCE


def active_flag(point: AnyPathPoint, values: Mapping[str, object]):
    """CasADi 0/1 for `is_active` (constant 1 for points that are always active)."""
    if not isinstance(point, ConditionalPathPoint):
        return 1.0
    value = values[point.coordinate]
    low, high = point.range
    inside = ca.logic_and(value >= low - CONDITIONAL_TOLERANCE, value <= high + CONDITIONAL_TOLERANCE)
    return ca.if_else(inside, 1.0, 0.0)


def point_location(point: AnyPathPoint, values: Mapping[str, object]):
    """The point's location in its body frame: a numpy 3-vector for float values, else CasADi."""
    if isinstance(point, MovingPathPoint):
        parts = [evaluate(point.x, values[point.x_coordinate]), evaluate(point.y, values[point.y_coordinate]),
                 evaluate(point.z, values[point.z_coordinate])]
        if any(isinstance(p, (ca.SX, ca.MX, ca.DM)) for p in parts):
            return ca.vertcat(*parts)
        return np.array([float(p) for p in parts])
    return np.asarray(point.location_m, dtype=float)


# ----------------------------------------------------------------------------- spanned coordinates

def _parents(model: OsimModel) -> dict[str, tuple[str, object]]:
    """Child body -> (parent body, joint)."""
    return {child: (parent, joint) for joint, parent, child in kin.joint_tree(model)}


def spanned_coordinates(model: OsimModel, muscle: Muscle) -> tuple[str, ...]:
    """The coordinates whose change can change the muscle's length, in model coordinate order: those
    of every joint on the kinematic tree between the bodies its points are on (the joints below the
    bodies' lowest common ancestor on the way to each body), plus the coordinates of its conditional
    and moving points. Locked coordinates are included (fixing them is the caller's choice)."""
    parents = _parents(model)

    def chain(body: str) -> list[str]:  # body, its parent, ..., ground
        out = [body]
        while out[-1] != kin.GROUND:
            out.append(parents[out[-1]][0])
        return out

    chains = [chain(p.body) for p in muscle.path]
    common = set(chains[0]).intersection(*chains[1:])
    names: set[str] = set()
    for body_chain in chains:
        for body in body_chain:
            if body in common:
                break
            names.update(c.name for c in parents[body][1].coordinates)
    for point in muscle.path:
        names.update(point_coordinates(point))
    return tuple(n for n in kin.coordinate_names(model) if n in names)


def spanned_indices(model: OsimModel, muscle: Muscle) -> tuple[int, ...]:
    index = {n: i for i, n in enumerate(kin.coordinate_names(model))}
    return tuple(index[n] for n in spanned_coordinates(model, muscle))


# ----------------------------------------------------------------------------- numpy, one state

def _numeric_poses(model: OsimModel, q) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    poses = kin.body_poses(model, ca.DM(np.asarray(q, dtype=float).reshape(-1, 1)))
    return {b: (np.array(r), np.array(p).reshape(3)) for b, (r, p) in poses.items()}


def _check_q(model: OsimModel, q) -> np.ndarray:
    q = np.asarray(q, dtype=float).reshape(-1)
    n = len(model.coordinates())
    if q.size != n:
        raise ValueError(f"q has {q.size} entries, the model has {n} coordinates")
    return q


def path_points_in_ground(model: OsimModel, muscle: Muscle, q,
                          poses: Mapping[str, tuple[np.ndarray, np.ndarray]] | None = None
                          ) -> list[tuple[str, np.ndarray]]:
    """(name, position in ground) of the active points at the numeric state q, in path order."""
    q = _check_q(model, q)
    values = dict(zip(kin.coordinate_names(model), q.tolist()))
    poses = poses or _numeric_poses(model, q)
    out = []
    for point in muscle.path:
        if is_active(point, values):
            rot, pos = poses[point.body]
            out.append((point.name, pos + rot @ point_location(point, values)))
    return out


def path_length(model: OsimModel, muscle: Muscle, q,
                poses: Mapping[str, tuple[np.ndarray, np.ndarray]] | None = None) -> float:
    """The muscle-tendon length (m) at the numeric state q (model coordinate order)."""
    points = [p for _, p in path_points_in_ground(model, muscle, q, poses)]
    return float(sum(np.linalg.norm(b - a) for a, b in zip(points, points[1:])))


def path_lengths(model: OsimModel, q, muscles: Sequence[Muscle] | None = None) -> np.ndarray:
    """Lengths (N x M) of the muscles (default: all) at the states q (N x nq), numpy one state at a
    time (poses computed once per state); `lengths_and_moment_arms` is the fast form."""
    muscles = model.muscles if muscles is None else tuple(muscles)
    q = np.atleast_2d(np.asarray(q, dtype=float))
    out = np.empty((q.shape[0], len(muscles)))
    for i, qi in enumerate(q):
        poses = _numeric_poses(model, _check_q(model, qi))
        out[i] = [path_length(model, m, qi, poses) for m in muscles]
    return out


# ----------------------------------------------------------------------------- CasADi

def path_length_expression(model: OsimModel, muscle: Muscle, q, poses=None):
    """The length as a CasADi expression of q (SX/MX/DM, model order). With a_i the activity of
    point i (1, or an if_else for a conditional point), it is the sum over point pairs i < j of
    a_i a_j prod_{i<k<j} (1 - a_k) |P_j - P_i|: each pair counts when both are active and every
    point between them is not. Pairs separated by an always-active point are left out."""
    q = kin.as_casadi(q)
    values = {name: q[i] for i, name in enumerate(kin.coordinate_names(model))}
    poses = poses or kin.body_poses(model, q)
    flags = [active_flag(p, values) for p in muscle.path]
    positions = [kin.station_position(model, q, p.body, point_location(p, values), poses) for p in muscle.path]
    total = 0
    for i in range(len(muscle.path)):
        between = 1.0
        for j in range(i + 1, len(muscle.path)):
            distance = ca.norm_2(positions[j] - positions[i])
            weight = flags[i] * flags[j] * between
            total = total + (distance if _is_one(weight) else ca.if_else(weight > 0.5, distance, 0.0))
            if not isinstance(muscle.path[j], ConditionalPathPoint):
                break  # an always-active point ends every pair that would straddle it
            between = between * (1 - flags[j])
    return total


def _is_one(value) -> bool:
    return isinstance(value, float) and value == 1.0


@lru_cache(maxsize=16)
def path_function(model: OsimModel, muscles: tuple[str, ...] | None = None) -> ca.Function:
    """SX Function q (nq) -> (l (M), dl_dq (M x nq)) for the named muscles (default: all, model
    order). dl_dq is the AD derivative (the moment arms are its negative); at a conditional point's
    switch it is one side's derivative."""
    names = tuple(m.name for m in model.muscles) if muscles is None else tuple(muscles)
    by_name = {m.name: m for m in model.muscles}
    q = ca.SX.sym("q", len(model.coordinates()))
    poses = kin.body_poses(model, q)
    lengths = ca.vertcat(*[path_length_expression(model, by_name[n], q, poses) for n in names])
    return ca.Function("muscle_paths", [q], [lengths, ca.jacobian(lengths, q)], ["q"], ["l", "dl_dq"])


@lru_cache(maxsize=16)
def length_function(model: OsimModel, muscles: tuple[str, ...] | None = None) -> ca.Function:
    """SX Function q (nq) -> l (M), the lengths only (cheaper than `path_function`)."""
    full = path_function(model, muscles)
    q = ca.SX.sym("q", full.size1_in(0))
    return ca.Function("muscle_lengths", [q], [full(q)[0]], ["q"], ["l"])


def lengths(model: OsimModel, q, muscles: Sequence[str] | None = None, chunk: int = 4000) -> np.ndarray:
    """Lengths (N x M) at the states q (N x nq), from `length_function` mapped over the states."""
    function = length_function(model, None if muscles is None else tuple(muscles))
    q = np.atleast_2d(np.asarray(q, dtype=float))
    out = np.empty((q.shape[0], function.size1_out(0)))
    for start in range(0, q.shape[0], chunk):
        block = q[start:start + chunk]
        out[start:start + block.shape[0]] = np.array(function.map(block.shape[0])(block.T)).T
    return out


def conditional_switches(model: OsimModel, muscle: Muscle,
                         ranges: Mapping[str, tuple[float, float]] | None = None) -> list[tuple[str, float, float]]:
    """(coordinate, inactive value, active value) for each end of a conditional point's range that
    lies strictly inside the coordinate's range (`ranges`, default the model file's): the values just
    outside and just inside OpenSim's widened range end (1e-6 either side of it)."""
    if ranges is None:
        ranges = {c.name: c.range for c in model.coordinates()}
    out = []
    for point in muscle.path:
        if not isinstance(point, ConditionalPathPoint):
            continue
        low, high = ranges[point.coordinate]
        edge_low = point.range[0] - CONDITIONAL_TOLERANCE
        edge_high = point.range[1] + CONDITIONAL_TOLERANCE
        if low < edge_low < high:
            out.append((point.coordinate, edge_low - 1e-6, edge_low + 1e-6))
        if low < edge_high < high:
            out.append((point.coordinate, edge_high + 1e-6, edge_high - 1e-6))
    return out


def conditional_jumps(model: OsimModel, muscle: Muscle, q,
                      ranges: Mapping[str, tuple[float, float]] | None = None) -> np.ndarray:
    """For the states q (N x nq): the largest change of the muscle's length across any of its
    `conditional_switches` (the switching coordinate set to either side of the switch, the others as
    in q), per state (zeros if the muscle has no switch inside the ranges)."""
    q = np.atleast_2d(np.asarray(q, dtype=float))
    switches = conditional_switches(model, muscle, ranges)
    if not switches:
        return np.zeros(q.shape[0])
    index = {n: i for i, n in enumerate(kin.coordinate_names(model))}
    stacked = []
    for name, inactive, active in switches:
        for value in (inactive, active):
            qs = q.copy()
            qs[:, index[name]] = value
            stacked.append(qs)
    values = lengths(model, np.vstack(stacked), (muscle.name,))[:, 0].reshape(len(switches), 2, q.shape[0])
    return np.max(np.abs(values[:, 1] - values[:, 0]), axis=0)


def lengths_and_moment_arms(model: OsimModel, q, muscles: Sequence[str] | None = None,
                            chunk: int = 2000) -> tuple[np.ndarray, np.ndarray]:
    """Lengths (N x M) and moment arms -dl/dq (N x M x nq) at the states q (N x nq), from
    `path_function` mapped over the states (in chunks of `chunk`)."""
    function = path_function(model, None if muscles is None else tuple(muscles))
    q = np.atleast_2d(np.asarray(q, dtype=float))
    n_states, nq = q.shape
    n_muscles = function.size1_out(0)
    lengths = np.empty((n_states, n_muscles))
    arms = np.empty((n_states, n_muscles, nq))
    for start in range(0, n_states, chunk):
        block = q[start:start + chunk]
        mapped = function.map(block.shape[0])
        l_out, j_out = mapped(block.T)
        lengths[start:start + block.shape[0]] = np.array(l_out).T
        # the mapped Jacobian is M x (nq * n), the states' blocks side by side
        arms[start:start + block.shape[0]] = -np.array(j_out).reshape(n_muscles, block.shape[0], nq).transpose(1, 0, 2)
    return lengths, arms
