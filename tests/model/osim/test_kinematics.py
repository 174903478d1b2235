"""Kinematics of OpenSim models: hand-built joints against the conventions written out by hand, the
velocity recursion against AD of the positions, and the Hamner 2010 model against OpenSim 4.6
(tests/model/osim/fixtures/hamner_opensim.npz: 200 random states)."""

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from gaitstudy.model.osim import kinematics as kin
from gaitstudy.model.osim.elements import (Body, Constant, Coordinate, Frame, Joint, LinearFunction, Marker,
                                           OsimModel, SimmSpline, Source, TransformAxis)
from gaitstudy.model.osim.functions import evaluate
from gaitstudy.model.osim.gait3d import HAMNER_PATH
from opensim_fixture import load_reference

HAMNER = Path(HAMNER_PATH)
SRC = Source("test", 1)
UNIT = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


# ----------------------------------------------------------------------------- hand-built models

def custom_joint(name, parent, child, coords, rotations=(), translations=()):
    """rotations/translations: up to three (axis, coordinate name or None, function); the rest are
    Constant(0) about/along x, y, z."""
    axes = []
    for kind, given in (("rotation", rotations), ("translation", translations)):
        given = list(given) + [None] * (3 - len(given))
        for i, spec in enumerate(given):
            if spec is None:
                axes.append(TransformAxis(f"{kind}{i + 1}", UNIT[i], (), Constant(0.0)))
            else:
                axis, coordinate, function = spec
                axes.append(TransformAxis(f"{kind}{i + 1}", axis, (coordinate,) if coordinate else (), function))
    coordinates = tuple(Coordinate(c, 0.0, (-3.0, 3.0), False, False, "rotational", SRC) for c in coords)
    return Joint(name, "CustomJoint", parent, child, coordinates, tuple(axes), SRC)


def frame(body, translation=(0.0, 0.0, 0.0), orientation=(0.0, 0.0, 0.0)):
    return Frame(f"{body}_offset", body, tuple(map(float, translation)), tuple(map(float, orientation)))


def body(name, mass=1.0, com=(0.0, 0.0, 0.0), inertia=(0.1, 0.1, 0.1, 0.0, 0.0, 0.0)):
    return Body(name, float(mass), tuple(map(float, com)), tuple(map(float, inertia)), SRC)


def model(bodies, joints, markers=(), gravity=(0.0, -9.81, 0.0)):
    return OsimModel("test", "none", gravity, tuple(bodies), tuple(joints), (), tuple(markers))


def rot(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def numeric(expr_fn, *args):
    return np.array(ca.DM(expr_fn(*args)))


LINEAR = LinearFunction(1.0, 0.0)
AXIS_A, AXIS_B, AXIS_C = (0.3, -0.2, 0.93), (0.81393611, 0.0, 0.58095440), (-0.05, 0.998, 0.1)
SPLINE = SimmSpline((-2.0, -1.0, 0.0, 0.5, 2.0), (0.1, -0.02, 0.03, 0.0, 0.05))


@pytest.fixture(scope="module")
def chain():
    """ground -> a (3 oblique rotations, a spline translation, offset frames rotated) -> b (weld) ->
    c (one rotation, linear translation along an oblique axis)."""
    joints = (
        custom_joint("ja", frame("ground", (0.1, 0.9, -0.2), (0.3, -0.5, 1.1)),
                     frame("a", (0.02, -0.3, 0.05), (-0.2, 0.4, 0.7)), ("a1", "a2", "a3"),
                     [(AXIS_A, "a1", LINEAR), (AXIS_B, "a2", LinearFunction(0.5, 0.1)), (AXIS_C, "a3", LINEAR)],
                     [(UNIT[0], "a1", SPLINE), None, (UNIT[2], None, Constant(0.07))]),
        Joint("weld", "WeldJoint", frame("a", (0.0, -0.4, 0.0), (0.1, 0.2, 0.3)), frame("b", (0.01, 0.02, 0.0)),
              (), (), SRC),
        custom_joint("jc", frame("b", (0.05, -0.1, 0.0)), frame("c", (0.0, 0.2, 0.0), (0.0, 0.0, 0.4)), ("c1",),
                     [(UNIT[2], "c1", LINEAR)], [(AXIS_A, "c1", LinearFunction(0.2, -0.01))]),
    )
    markers = (Marker("m_c", "c", (0.1, -0.2, 0.3), SRC),)
    return model([body("a"), body("b"), body("c")], joints, markers)


def test_offset_orientation_is_body_fixed_xyz():
    angles = (0.3, -1.1, 2.0)
    expected = rot(UNIT[0], angles[0]) @ rot(UNIT[1], angles[1]) @ rot(UNIT[2], angles[2])
    np.testing.assert_allclose(kin.body_fixed_xyz(angles), expected, rtol=0, atol=1e-15)


def test_rotation_about_coordinate_axis_is_exact():
    r = numeric(kin.rotation_about_axis, (0.0, 0.0, 1.0), ca.DM(0.4))
    assert r[2, 2] == 1.0 and r[0, 2] == r[2, 0] == 0.0
    np.testing.assert_allclose(r, rot(UNIT[2], 0.4), rtol=0, atol=1e-16)
    np.testing.assert_allclose(numeric(kin.rotation_about_axis, (0.0, 3.0, 4.0), ca.DM(-0.7)),
                               rot((0.0, 0.6, 0.8), -0.7), rtol=0, atol=1e-15)


def test_spatial_transform_composes_rotations_body_fixed_and_translates_in_parent(chain):
    """R_FM = R(f1, a1) R(f2, a2) R(f3, a3); p_FM = sum f_i a_i in F; X_GB = X_GF X_FM X_BM^-1."""
    q = np.array([0.4, -0.9, 1.3, 0.6])
    poses = kin.body_poses(chain, q)
    a1, a2, a3 = q[:3]
    r_fm = rot(AXIS_A, a1) @ rot(AXIS_B, 0.5 * a2 + 0.1) @ rot(AXIS_C, a3)
    p_fm = np.array([evaluate(SPLINE, a1), 0.0, 0.07])
    r_gf = kin.body_fixed_xyz((0.3, -0.5, 1.1))
    r_bm = kin.body_fixed_xyz((-0.2, 0.4, 0.7))
    r_a = r_gf @ r_fm @ r_bm.T
    p_a = np.array([0.1, 0.9, -0.2]) + r_gf @ (p_fm - r_fm @ r_bm.T @ np.array([0.02, -0.3, 0.05]))
    np.testing.assert_allclose(np.array(poses["a"][0]), r_a, rtol=0, atol=1e-14)
    np.testing.assert_allclose(np.array(poses["a"][1]).ravel(), p_a, rtol=0, atol=1e-14)
    # weld: b fixed on a
    r_af = kin.body_fixed_xyz((0.1, 0.2, 0.3))
    np.testing.assert_allclose(np.array(poses["b"][0]), r_a @ r_af, rtol=0, atol=1e-14)
    np.testing.assert_allclose(np.array(poses["b"][1]).ravel(),
                               p_a + r_a @ (np.array([0.0, -0.4, 0.0]) - r_af @ np.array([0.01, 0.02, 0.0])),
                               rtol=0, atol=1e-14)
    # c: the translation along AXIS_A is not rotated by the joint's own rotation about z
    c1 = q[3]
    r_bc = rot(UNIT[2], c1) @ kin.body_fixed_xyz((0.0, 0.0, 0.4)).T
    p_bc = np.array([0.05, -0.1, 0.0]) + (0.2 * c1 - 0.01) * np.asarray(AXIS_A) / np.linalg.norm(AXIS_A) \
        - r_bc @ np.array([0.0, 0.2, 0.0])
    r_b, p_b = np.array(poses["b"][0]), np.array(poses["b"][1]).ravel()
    np.testing.assert_allclose(np.array(poses["c"][0]), r_b @ r_bc, rtol=0, atol=1e-14)
    np.testing.assert_allclose(np.array(poses["c"][1]).ravel(), p_b + r_b @ p_bc, rtol=0, atol=1e-14)
    marker = np.array(kin.marker_positions(chain, q)["m_c"]).ravel()
    np.testing.assert_allclose(marker, p_b + r_b @ p_bc + r_b @ r_bc @ np.array([0.1, -0.2, 0.3]), atol=1e-14)


def test_velocity_recursion_matches_ad_of_the_poses(chain):
    n = len(chain.coordinates())
    q, qd = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    poses = kin.body_poses(chain, q)
    twists = kin.body_velocities(chain, q, qd)
    point = (0.3, -0.1, 0.2)
    outputs = []
    for name in ("a", "b", "c"):
        r, p = poses[name]
        outputs += [twists[name][0], kin.vee(ca.mtimes(ca.jtimes(r, q, qd), r.T)),
                    twists[name][1], ca.jtimes(p, q, qd),
                    kin.station_velocity(chain, q, qd, name, point, poses, twists),
                    ca.jtimes(kin.station_position(chain, q, name, point, poses), q, qd)]
    f = ca.Function("v", [q, qd], outputs)
    rng = np.random.default_rng(5)
    for _ in range(3):
        values = [np.array(v).ravel() for v in f(rng.uniform(-1.5, 1.5, n), rng.uniform(-3, 3, n))]
        for recursion, ad in zip(values[::2], values[1::2]):
            np.testing.assert_allclose(recursion, ad, rtol=0, atol=1e-13)
        assert max(np.abs(v).max() for v in values) > 0.5


def test_fix_coordinates_welds_the_transform(chain):
    reduced = kin.fix_coordinates(chain, {"a2": 0.3, "c1": -0.5})
    assert kin.coordinate_names(reduced) == ("a1", "a3")
    full, red = kin.body_poses(chain, [0.2, 0.3, -0.4, -0.5]), kin.body_poses(reduced, [0.2, -0.4])
    for name in ("a", "b", "c"):
        for x, y in zip(full[name], red[name]):
            np.testing.assert_allclose(np.array(x), np.array(y), rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match="no such"):
        kin.fix_coordinates(chain, {"nope": 0.0})


# ----------------------------------------------------------------------------- Hamner vs OpenSim

@pytest.fixture(scope="module")
def hamner():
    reader = pytest.importorskip("gaitstudy.model.osim.reader", reason="reader.py not written yet")
    return reader.read_osim(HAMNER)


@pytest.fixture(scope="module")
def reference():
    return load_reference()


@pytest.fixture(scope="module")
def hamner_kinematics(hamner, reference):
    """Every fixture quantity at the 200 states, from one mapped SX Function."""
    names = kin.coordinate_names(hamner)
    assert tuple(reference["coordinate_names"]) == names
    n = len(names)
    q, qd = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    poses = kin.body_poses(hamner, q)
    twists = kin.body_velocities(hamner, q, qd)
    bodies = list(reference["body_names"])
    out = {
        "body_rotation": ca.vertcat(*[ca.reshape(poses[b][0].T, 9, 1) for b in bodies]),
        "body_origin_position": ca.vertcat(*[poses[b][1] for b in bodies]),
        "body_angular_velocity": ca.vertcat(*[twists[b][0] for b in bodies]),
        "body_origin_velocity": ca.vertcat(*[twists[b][1] for b in bodies]),
        "marker_position": ca.vertcat(*[kin.marker_positions(hamner, q, poses)[m]
                                        for m in reference["marker_names"]]),
        "probe_position": ca.vertcat(*[kin.station_position(hamner, q, b, p, poses)
                                       for b, p in zip(reference["probe_body"], reference["probe_local"])]),
        "probe_velocity": ca.vertcat(*[kin.station_velocity(hamner, q, qd, b, p, poses, twists)
                                       for b, p in zip(reference["probe_body"], reference["probe_local"])]),
    }
    f = ca.Function("k", [q, qd], list(out.values()))
    count = reference["q"].shape[0]
    values = f.map(count)(reference["q"].T, reference["qd"].T)
    result = {}
    for key, value in zip(out, values):
        shape = reference[key].shape
        result[key] = np.array(value).T.reshape(shape)  # rows of R were stacked: R[i, j] at 3 i + j
    return result


@pytest.mark.parametrize("key", ["body_rotation", "body_origin_position", "marker_position", "probe_position",
                                 "body_angular_velocity", "body_origin_velocity", "probe_velocity"])
def test_hamner_kinematics_match_opensim(hamner_kinematics, reference, key):
    error = np.abs(hamner_kinematics[key] - reference[key]).max()
    print(f"{key}: max abs error {error:.2e}")
    assert error < 1e-9
    assert np.abs(reference[key]).max() > 0.1  # compared something non-trivial
