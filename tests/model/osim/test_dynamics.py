"""Inverse dynamics (recursive Newton-Euler) of OpenSim models: hand-derived pendulums, the Lagrangian
of the Hamner model, energy conservation in free flight, AD against finite differences, welded
coordinates, point forces, and OpenSim 4.6's inverse dynamics and mass matrix
(tests/model/osim/fixtures/hamner_opensim.npz).

Tolerance against OpenSim: |ours - OpenSim| <= 1e-8 * max(1, |OpenSim|), element by element."""

import dataclasses
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from gaitstudy.model.osim import dynamics as dyn
from gaitstudy.model.osim import kinematics as kin
from gaitstudy.model.osim.elements import (Body, Constant, Coordinate, Frame, Joint, LinearFunction, OsimModel,
                                           Source, TransformAxis)
from gaitstudy.model.osim.gait3d import HAMNER_PATH
from opensim_fixture import load_reference

HAMNER = Path(HAMNER_PATH)
SRC = Source("test", 1)
UNIT = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
G = 9.81


# ----------------------------------------------------------------------------- hand-built models

def hinge(name, parent, child, coordinate, axis=(0.0, 0.0, 1.0)):
    """CustomJoint with one rotation (rotation1 = coordinate about `axis`), everything else Constant 0."""
    axes = [TransformAxis("rotation1", axis, (coordinate,), LinearFunction(1.0, 0.0))]
    axes += [TransformAxis(f"rotation{i + 1}", UNIT[i], (), Constant(0.0)) for i in (1, 2)]
    axes += [TransformAxis(f"translation{i + 1}", UNIT[i], (), Constant(0.0)) for i in range(3)]
    coordinates = (Coordinate(coordinate, 0.0, (-3.0, 3.0), False, False, "rotational", SRC),)
    return Joint(name, "CustomJoint", parent, child, coordinates, tuple(axes), SRC)


def frame(body, translation=(0.0, 0.0, 0.0), orientation=(0.0, 0.0, 0.0)):
    return Frame(f"{body}_offset", body, tuple(map(float, translation)), tuple(map(float, orientation)))


def body(name, mass, com, inertia):
    return Body(name, float(mass), tuple(map(float, com)), tuple(map(float, inertia)), SRC)


def model(bodies, joints, gravity=(0.0, -G, 0.0)):
    return OsimModel("test", "none", gravity, tuple(bodies), tuple(joints), (), ())


def tau_of(m, q, qd, qdd, external=()):
    return np.array(ca.DM(dyn.inverse_dynamics(m, q, qd, qdd, external))).ravel()


def test_single_pendulum_by_hand():
    """Link hinged about ground z at (0, 1, 0); the joint sits at link point j = (0, 0.5, 0), the mass
    centre at c = (0.1, -0.2, 0), so d = c - j = (0.1, -0.7, 0) and
    tau = (Izz + m |d|^2) thdd + m g (cos th dx - sin th dy) - (dp/dth) . F for a point force F."""
    m, izz = 2.0, 0.03
    link = body("link", m, (0.1, -0.2, 0.0), (0.02, 0.01, izz, 0.004, -0.003, 0.002))
    pendulum = model([link], [hinge("pin", frame("ground", (0.0, 1.0, 0.0)), frame("link", (0.0, 0.5, 0.0)), "th")])
    dx, dy = 0.1, -0.7
    for th, thd, thdd in ((0.3, 1.2, -0.7), (-2.0, -3.0, 4.0), (0.0, 0.0, 0.0)):
        expected = (izz + m * (dx ** 2 + dy ** 2)) * thdd + m * G * (np.cos(th) * dx - np.sin(th) * dy)
        assert tau_of(pendulum, [th], [thd], [thdd]) == pytest.approx([expected], rel=1e-13, abs=1e-13)
    # a point force at link point r: p = (0, 1, 0) + Rz(th) (r - j)
    th, r, force = 0.4, np.array([0.3, -0.6, 0.2]), np.array([5.0, -2.0, 1.0])
    rel = r - np.array([0.0, 0.5, 0.0])
    dp = np.array([-np.sin(th) * rel[0] - np.cos(th) * rel[1], np.cos(th) * rel[0] - np.sin(th) * rel[1], 0.0])
    gravity_only = m * G * (np.cos(th) * dx - np.sin(th) * dy)
    got = tau_of(pendulum, [th], [0.0], [0.0], [("link", tuple(r), ca.DM(force))])
    assert got == pytest.approx([gravity_only - dp @ force], rel=1e-13)


@pytest.fixture(scope="module")
def double_pendulum():
    l1, lc1, lc2, m1, m2, i1, i2 = 0.8, 0.35, 0.45, 3.0, 2.0, 0.12, 0.09
    links = [body("upper", m1, (0.0, -lc1, 0.0), (0.05, 0.01, i1, 0.0, 0.0, 0.0)),
             body("lower", m2, (0.0, -lc2, 0.0), (0.04, 0.01, i2, 0.0, 0.0, 0.0))]
    joints = [hinge("shoulder", frame("ground", (0.0, 2.0, 0.0)), frame("upper"), "th1"),
              hinge("elbow", frame("upper", (0.0, -l1, 0.0)), frame("lower"), "th2")]
    return model(links, joints), (l1, lc1, lc2, m1, m2, i1, i2)


def test_double_pendulum_closed_form(double_pendulum):
    """Angles from the downward vertical, th2 relative: the textbook M(q), Coriolis and gravity terms."""
    pend, (l1, lc1, lc2, m1, m2, i1, i2) = double_pendulum
    f = dyn.inverse_dynamics_function(pend)
    mass = dyn.mass_matrix_function(pend)
    rng = np.random.default_rng(2)
    for _ in range(5):
        (t1, t2), (w1, w2), qdd = rng.uniform(-3, 3, 2), rng.uniform(-4, 4, 2), rng.uniform(-10, 10, 2)
        h = m2 * l1 * lc2
        mm = np.array([[i1 + i2 + m1 * lc1 ** 2 + m2 * (l1 ** 2 + lc2 ** 2) + 2 * h * np.cos(t2),
                        i2 + m2 * lc2 ** 2 + h * np.cos(t2)],
                       [i2 + m2 * lc2 ** 2 + h * np.cos(t2), i2 + m2 * lc2 ** 2]])
        coriolis = np.array([-h * np.sin(t2) * (2 * w1 * w2 + w2 ** 2), h * np.sin(t2) * w1 ** 2])
        gravity = G * np.array([(m1 * lc1 + m2 * l1) * np.sin(t1) + m2 * lc2 * np.sin(t1 + t2),
                                m2 * lc2 * np.sin(t1 + t2)])
        expected = mm @ qdd + coriolis + gravity
        np.testing.assert_allclose(np.array(f([t1, t2], [w1, w2], qdd)).ravel(), expected, rtol=1e-13, atol=1e-12)
        np.testing.assert_allclose(np.array(mass([t1, t2])), mm, rtol=1e-13, atol=1e-14)


# ----------------------------------------------------------------------------- Hamner model

@pytest.fixture(scope="module")
def hamner():
    reader = pytest.importorskip("gaitstudy.model.osim.reader", reason="reader.py not written yet")
    return reader.read_osim(HAMNER)


@pytest.fixture(scope="module")
def hamner_functions(hamner):
    return dyn.inverse_dynamics_function(hamner), dyn.mass_matrix_function(hamner)


@pytest.fixture(scope="module")
def reference():
    return load_reference()


def random_state(model, rng, speed=2.0, accel=10.0):
    """Coordinates uniform in their ranges (pelvis translations near standing), speeds and
    accelerations uniform in +-speed, +-accel (a quarter of that for translations)."""
    coords = model.coordinates()
    q = np.array([rng.uniform(*c.range) for c in coords])
    scale = np.array([0.25 if c.motion == "translational" else 1.0 for c in coords])
    return q, rng.uniform(-speed, speed, len(coords)) * scale, rng.uniform(-accel, accel, len(coords)) * scale


def stacked(matrices, count):
    """A mapped n x (n count) output as count x n x n."""
    return np.stack(np.split(np.array(matrices), count, axis=1))


def relative_error(ours, theirs):
    return float(np.max(np.abs(ours - theirs) / np.maximum(1.0, np.abs(theirs))))


def test_hamner_inverse_dynamics_matches_opensim(hamner, hamner_functions, reference):
    inverse, mass = hamner_functions
    assert tuple(reference["coordinate_names"]) == kin.coordinate_names(hamner)
    count = reference["q"].shape[0]
    tau = np.array(inverse.map(count)(reference["q"].T, reference["qd"].T, reference["qdd"].T)).T
    matrices = stacked(mass.map(count)(reference["q"].T), count)
    tau_error, mass_error = relative_error(tau, reference["tau_id"]), relative_error(matrices, reference["mass_matrix"])
    print(f"tau_id: max rel error {tau_error:.2e} (max |tau| {np.abs(reference['tau_id']).max():.0f}); "
          f"mass matrix: max rel error {mass_error:.2e}")
    assert tau_error < 1e-8 and mass_error < 1e-8


def test_hamner_with_massless_tali_matches_opensim(hamner, reference):
    bodies = tuple(dataclasses.replace(b, mass_kg=0.0, inertia_kg_m2=(0.0,) * 6) if b.name in ("talus_r", "talus_l")
                   else b for b in hamner.bodies)
    light = dataclasses.replace(hamner, bodies=bodies)
    count = reference["talus0_q"].shape[0]
    tau = np.array(dyn.inverse_dynamics_function(light).map(count)(
        reference["talus0_q"].T, reference["talus0_qd"].T, reference["talus0_qdd"].T)).T
    matrices = stacked(dyn.mass_matrix_function(light).map(count)(reference["talus0_q"].T), count)
    assert relative_error(tau, reference["talus0_tau_id"]) < 1e-8
    assert relative_error(matrices, reference["talus0_mass_matrix"]) < 1e-8
    # OpenSim ignores the inertia of a massless body; so does inertia_matrix
    assert not np.any(dyn.inertia_matrix(dataclasses.replace(hamner.bodies[3], mass_kg=0.0)))


def test_rnea_equals_the_lagrangian_of_body_energies(hamner, hamner_functions):
    """tau = d/dt dT/dqd - dT/dq + dV/dq with T, V summed over the bodies (from their velocities and
    mass centres, no RNEA), and M = d2T/dqd2."""
    n = len(hamner.coordinates())
    q, qd, qdd = (ca.SX.sym(s, n) for s in ("q", "qd", "qdd"))
    kinetic, potential = dyn.kinetic_energy(hamner, q, qd), dyn.potential_energy(hamner, q)
    momentum = ca.gradient(kinetic, qd)
    lagrange = (ca.mtimes(ca.jacobian(momentum, qd), qdd) + ca.mtimes(ca.jacobian(momentum, q), qd)
                - ca.gradient(kinetic, q) + ca.gradient(potential, q))
    f = ca.Function("lagrange", [q, qd, qdd], [lagrange, ca.jacobian(momentum, qd)])
    inverse, mass = hamner_functions
    rng = np.random.default_rng(11)
    for _ in range(3):
        state = random_state(hamner, rng)
        tau_l, mass_l = (np.array(v) for v in f(*state))
        np.testing.assert_allclose(np.array(inverse(*state)), tau_l, rtol=0, atol=1e-10)
        np.testing.assert_allclose(np.array(mass(state[0])), mass_l, rtol=0, atol=1e-11)


def test_free_flight_conserves_energy(hamner, hamner_functions):
    """Passive model, gravity only: RK4 (h = 0.5 ms) of M qdd = -(C qd + G) for 0.2 s; T + V from
    the body velocities and mass centres stays within 1e-9 of its start, relative to T(0)."""
    inverse, mass = hamner_functions
    n = len(hamner.coordinates())
    q, qd = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    accel = ca.Function("accel", [q, qd], [-ca.solve(mass(q), inverse(q, qd, ca.DM.zeros(n)))])
    energy = ca.Function("energy", [q, qd], [dyn.kinetic_energy(hamner, q, qd), dyn.potential_energy(hamner, q)])
    names = kin.coordinate_names(hamner)
    rng = np.random.default_rng(4)
    q0 = rng.uniform(-0.3, 0.3, n)
    q0[names.index("pelvis_ty")] = 1.0
    for knee in ("knee_angle_r", "knee_angle_l"):
        q0[names.index(knee)] = -0.8
    v0 = rng.uniform(-2.0, 2.0, n)
    y = np.concatenate([q0, v0])

    def rhs(state):
        return np.concatenate([state[n:], np.array(accel(state[:n], state[n:])).ravel()])

    step, steps = 5e-4, 400
    start = [float(v) for v in energy(y[:n], y[n:])]
    drift = 0.0
    for _ in range(steps):
        k1 = rhs(y)
        k2 = rhs(y + 0.5 * step * k1)
        k3 = rhs(y + 0.5 * step * k2)
        k4 = rhs(y + step * k3)
        y = y + step / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        drift = max(drift, abs(sum(float(v) for v in energy(y[:n], y[n:])) - sum(start)))
    kinetic_end = float(energy(y[:n], y[n:])[0])
    print(f"free flight: T(0) {start[0]:.3f} J, T(end) {kinetic_end:.3f} J, max |E - E0| {drift:.2e} J")
    assert abs(kinetic_end - start[0]) > 1.0  # energy really moved between T and V and within the tree
    assert drift < 1e-9 * start[0]


def test_ad_derivatives_match_central_differences(hamner, hamner_functions):
    inverse, _ = hamner_functions
    n = len(hamner.coordinates())
    q, qd, qdd = (ca.SX.sym(s, n) for s in ("q", "qd", "qdd"))
    tau = inverse(q, qd, qdd)
    jac = ca.Function("jacobian", [q, qd, qdd], [ca.jacobian(tau, ca.vertcat(q, qd, qdd))])
    state = random_state(hamner, np.random.default_rng(8))
    x0 = np.concatenate(state)
    ad = np.array(jac(*state))
    h = 1e-6
    fd = np.empty_like(ad)
    for i in range(3 * n):
        up, down = x0.copy(), x0.copy()
        up[i] += h
        down[i] -= h
        fd[:, i] = (np.array(inverse(up[:n], up[n:2 * n], up[2 * n:])) -
                    np.array(inverse(down[:n], down[n:2 * n], down[2 * n:]))).ravel() / (2 * h)
    error = np.abs(ad - fd).max() / max(1.0, np.abs(ad).max())
    print(f"AD vs central differences: max error {np.abs(ad - fd).max():.2e} (max |dtau| {np.abs(ad).max():.0f})")
    assert error < 1e-7


def test_welded_coordinates_give_the_full_models_rows(hamner, hamner_functions):
    inverse, _ = hamner_functions
    fixed = {"wrist_flex_r": 0.3, "wrist_dev_r": -0.2, "wrist_flex_l": -0.5, "wrist_dev_l": 0.1, "knee_angle_l": -1.1}
    reduced = kin.fix_coordinates(hamner, fixed)
    names, reduced_names = kin.coordinate_names(hamner), kin.coordinate_names(reduced)
    assert len(reduced_names) == len(names) - len(fixed) and not set(reduced_names) & set(fixed)
    rows = kin.select_rows(hamner, reduced_names)
    q, qd, qdd = random_state(hamner, np.random.default_rng(21))
    for name, value in fixed.items():
        i = names.index(name)
        q[i], qd[i], qdd[i] = value, 0.0, 0.0
    full = np.array(inverse(q, qd, qdd)).ravel()
    small = np.array(dyn.inverse_dynamics_function(reduced)(q[rows], qd[rows], qdd[rows])).ravel()
    np.testing.assert_allclose(small, full[rows], rtol=1e-12, atol=1e-10)
    # the file locks the subtalar, mtp and wrist angles
    assert set(names) - set(kin.coordinate_names(kin.fix_locked_coordinates(hamner))) == {
        f"{c}_{side}" for c in ("subtalar_angle", "mtp_angle", "wrist_flex", "wrist_dev") for side in "rl"}


def test_point_forces_enter_as_minus_jacobian_transpose(hamner):
    points = [("calcn_r", (0.05, -0.02, 0.01)), ("toes_l", (0.03, 0.0, -0.02)), ("hand_r", (0.0, -0.08, 0.0))]
    f = dyn.inverse_dynamics_function(hamner, points)
    assert f.name_in() == ["q", "qd", "qdd", "F"]
    n = len(hamner.coordinates())
    q = ca.SX.sym("q", n)
    poses = kin.body_poses(hamner, q)
    jacobians = ca.Function("J", [q], [ca.jacobian(kin.station_position(hamner, q, b, p, poses), q) for b, p in points])
    q0, qd0, qdd0 = random_state(hamner, np.random.default_rng(3))
    forces = np.array([[100.0, -20.0, 5.0], [-30.0, 600.0, 12.0], [3.0, 4.0, -5.0]]).T
    with_forces = np.array(f(q0, qd0, qdd0, forces)).ravel()
    without = np.array(f(q0, qd0, qdd0, np.zeros((3, 3)))).ravel()
    expected = -sum(np.array(jac).T @ forces[:, i] for i, jac in enumerate(jacobians(q0)))
    np.testing.assert_allclose(with_forces - without, expected, rtol=0, atol=1e-11)


def test_expression_sizes_and_speed(hamner, hamner_functions):
    """Reported numbers (printed with -s); bounds only catch a blow-up of the expressions."""
    inverse, mass = hamner_functions
    state = random_state(hamner, np.random.default_rng(0))
    t_id, t_m = dyn.time_per_call(inverse, state, 50), dyn.time_per_call(mass, state[:1], 50)
    print(f"inverse_dynamics: {inverse.n_instructions()} SX instructions, {t_id * 1e3:.3f} ms per call; "
          f"mass_matrix: {mass.n_instructions()} SX instructions, {t_m * 1e3:.3f} ms per call")
    assert inverse.n_instructions() < 30000 and mass.n_instructions() < 60000
