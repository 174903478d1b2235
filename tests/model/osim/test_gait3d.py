"""The 3D model residual (gaitstudy.model.osim.gait3d) against independent computations: inverse
dynamics of the (numerically scaled) OpenSim model, ground_contact, pennated_muscle, the path fits,
passive_moments; Jacobians against central differences; energy conservation in free flight; the
uniform scaling law; the knee-alignment sign conventions; the prosthesis variant."""

import math

import casadi as ca
import numpy as np
import pytest

from gaitstudy.model.osim import dynamics as dyn
from gaitstudy.model.osim import kinematics as kin
from gaitstudy.model.osim import modifications as mod
from gaitstudy.model.osim import path_fits as pf
from gaitstudy.model.osim import pennated_muscle as pm
from gaitstudy.model.osim.gait3d import Gait3D
from gaitstudy.model.osim.ground_contact import ContactParameters, contact_forces, hamner_contact_points
from gaitstudy.model.osim.passive_moments import PassiveParameters, passive_moments, prosthesis_passive


@pytest.fixture(scope="module")
def able():
    return Gait3D()


@pytest.fixture(scope="module")
def tta():
    return Gait3D("r")


def random_q(model, rng, ty=1.0, spread=0.5):
    """Angles within `spread` of each range around its middle, pelvis at height ty."""
    q = np.zeros(model.nq)
    for i, c in enumerate(model.base.coordinates()):
        lo, hi = c.range
        if c.motion == "translational":
            q[i] = rng.uniform(-0.2, 0.2)
        else:
            lo, hi = max(lo, -1.0), min(hi, 1.0)
            mid, half = (lo + hi) / 2, (hi - lo) / 2
            q[i] = mid + spread * half * rng.uniform(-1, 1)
    q[model.coordinates.index("pelvis_ty")] = ty
    return q


def state(model, rng, p=None, ty=1.0, tendon=None):
    """A state with fibres near equilibrium; `tendon` (m) sets s = l_m - slack - tendon."""
    p = model.p0 if p is None else p
    P = model.param_layout.unpack(p)
    q = random_q(model, rng, ty)
    v = rng.normal(0, 0.5, model.nq)
    a = rng.uniform(0.05, 0.9, model.nm)
    lm = model.muscle_lengths(q, p)
    stretch = rng.uniform(0.0, 0.01, model.nm) if tendon is None else tendon
    s = np.maximum(lm - P["see_slack_m"] - stretch, 0.5 * P["lceopt_m"])
    return np.concatenate([q, v, a, s])


def test_dimensions_and_names(able, tta):
    assert (able.nx, able.nu, able.np) == (250, 102, 3 + 7 * 92 + 7)
    assert len(able.coordinates) == 33 and len(able.muscles) == 92
    assert able.state_names[0] == "q_pelvis_tilt" and able.state_names[able.S.start] == "s_glut_med1_r"
    assert able.control_names[-1] == "tau_pro_sup_l"
    assert not any(c.startswith("wrist") for c in able.coordinates)
    assert all(b.mass_kg == 0.0 for b in able.base.bodies if b.name.startswith("talus"))
    assert abs(able.reference_height_m - 1.779) < 0.01
    assert len(tta.removed) == 12 and all(name in tta.muscles for name in tta.removed)
    assert len(able.param_layout.names()) == able.np


def eq41_reference(osim, model, x, xdot, out, length=1.0):
    """ID of an OpenSim model with the contact forces of `out` applied at the (scaled) points."""
    q, v, vdot = x[model.Q], x[model.V], xdot[model.V]
    forces = out["contact_forces"].reshape(3, -1, order="F")
    external = [(pt.body, tuple(length * c for c in pt.location_m), forces[:, i])
                for i, pt in enumerate(hamner_contact_points())]
    return np.asarray(dyn.inverse_dynamics(osim, q, v, vdot, external)).ravel()


@pytest.mark.parametrize("scaled", [False, True])
def test_eq41_rows_equal_inverse_dynamics(able, scaled):
    """Muscles at zero force (SEE at slack) and arm torques 0: rows = ID - T_pas, with ID of the
    reduced OpenSim model (scaled numerically by modifications.scale_model for a virtual subject)."""
    rng = np.random.default_rng(1)
    p = able.subject_parameters(85.0, 26.0) if scaled else able.p0
    P = able.param_layout.unpack(p)
    lam, mass = float(P["length_scale"][0]), float(P["mass_scale"][0])
    x = state(able, rng, p, ty=0.85 * lam, tendon=0.0)
    x[able.S] = able.muscle_lengths(x[able.Q], p) - P["see_slack_m"]  # F_SEE = 0 exactly
    xdot = rng.normal(0, 1, able.nx)
    out = able.evaluate(x, xdot, np.zeros(able.nu), p)
    assert np.max(np.abs(out["muscle_forces"])) < 1e-9
    assert np.max(np.abs(out["grf"])) > 10.0  # contact is active
    osim = mod.scale_model(able.base, lam, mass) if scaled else able.base
    expected = eq41_reference(osim, able, x, xdot, out, lam)
    expected -= np.asarray(passive_moments(x[able.Q], x[able.V], PassiveParameters.for_model(able.base))).ravel()
    rows = able.residual(x, xdot, np.zeros(able.nu), p)[able.V]
    np.testing.assert_allclose(rows, expected, rtol=1e-9, atol=1e-8 * max(1.0, np.max(np.abs(expected))))


def test_kinematic_rows_and_arm_torques(able):
    rng = np.random.default_rng(2)
    x, xdot, u = state(able, rng), rng.normal(0, 1, able.nx), rng.uniform(0, 1, able.nu)
    f = able.residual(x, xdot, u)
    np.testing.assert_allclose(f[able.Q], xdot[able.Q] - x[able.V], atol=1e-15)
    u2 = u.copy()
    u2[able.nm:] += np.arange(1, 11)
    df = able.residual(x, xdot, u2)[able.V] - f[able.V]
    expected = np.zeros(able.nq)
    for k, name in enumerate(able.arm_coordinates):
        expected[able.coordinates.index(name)] = -(k + 1)
    np.testing.assert_allclose(df, expected, atol=1e-9)


def test_contact_forces_match_ground_contact(able):
    rng = np.random.default_rng(3)
    x = state(able, rng, ty=0.94)
    out = able.evaluate(x, np.zeros(able.nx), np.zeros(able.nu))
    pos, force = contact_forces(able.base, x[able.Q], x[able.V], ContactParameters.for_model(able.base))
    np.testing.assert_allclose(out["contact_positions"], np.asarray(pos).ravel(order="F"), atol=1e-12)
    np.testing.assert_allclose(out["contact_forces"], np.asarray(force).ravel(order="F"), rtol=1e-10, atol=1e-9)
    f = np.asarray(force)
    np.testing.assert_allclose(out["grf"], np.concatenate([f[:, :8].sum(1), f[:, 8:].sum(1)]), rtol=1e-10, atol=1e-9)
    np.testing.assert_allclose(out["grf_bw"] * able.body_weight(), out["grf"], rtol=1e-12)


@pytest.mark.parametrize("v0", [1e-4, 0.1])
def test_friction_velocity_comes_from_p(able, v0):
    """Standing feet sliding forward at 0.01 m/s (pelvis_tx velocity): F_x = -mu F_y xdot /
    sqrt(xdot^2 + v0^2) per foot (eq 4.4) with the v0 of p (p0: 1e-4 m/s)."""
    from gaitstudy.model.osim.standing import initial_guess
    p = able.p0.copy()
    assert p[able.param_layout.slices()["friction_velocity_m_per_s"]] == 1e-4
    p[able.param_layout.slices()["friction_velocity_m_per_s"]] = v0
    x, u = initial_guess(able, p)
    x[able.nq + able.coordinates.index("pelvis_tx")] = 0.01
    grf = able.evaluate(x, np.zeros(able.nx), u, p)["grf"]
    for fx, fy in ((grf[0], grf[1]), (grf[3], grf[4])):
        assert fy > 100.0
        assert fx == pytest.approx(-fy * 0.01 / np.hypot(0.01, v0), rel=1e-12)


def test_muscle_rows_and_moments(able):
    """Eq 4.6 / 4.7 rows against pennated_muscle with the file's parameters, tau_mus = R^T F_SEE; the
    contractile force output is F_CE without its damping term (what the metabolic models take)."""
    rng = np.random.default_rng(4)
    x, xdot, u = state(able, rng), rng.normal(0, 0.1, able.nx), rng.uniform(0, 1, able.nu)
    f = able.residual(x, xdot, u)
    mp = pm.PennatedMuscleParameters.from_osim(able.base.muscles)
    q = x[able.Q]
    lengths, arms = pf.length_and_moment_arms(able.fits, q, coordinate_names=able.coordinates)
    lm = np.asarray(lengths).ravel()
    a, s, sdot = x[able.A], x[able.S], xdot[able.S]
    np.testing.assert_allclose(f[able.S], np.asarray(pm.contraction_residual(a, s, sdot, lm, mp)).ravel(),
                               rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(f[able.A], np.asarray(pm.activation_residual(xdot[able.A], a, u[:able.nm], mp)).ravel(),
                               rtol=1e-10, atol=1e-9)
    out = able.evaluate(x, xdot, u)
    st = pm.muscle_state(a, s, sdot, lm, mp)
    fsee = np.asarray(st.f_see_n).ravel()
    np.testing.assert_allclose(out["muscle_forces"], fsee, rtol=1e-10)
    damping = mp.damping_fiso_s_per_lceopt * mp.fiso_n * np.asarray(st.v_ce_m_per_s).ravel() / mp.lceopt_m
    np.testing.assert_allclose(out["ce_forces"], np.asarray(st.f_ce_n).ravel() - damping, rtol=1e-10, atol=1e-9)
    assert np.all(out["ce_forces"] >= 0) and np.any(damping != 0)
    np.testing.assert_allclose(out["muscle_moments"], np.asarray(arms).T @ fsee, rtol=1e-9, atol=1e-9)
    pelvis = [able.coordinates.index(c) for c in mod.PELVIS_COORDINATES]
    assert np.all(out["muscle_moments"][pelvis] == 0.0)


def test_prosthesis_variant(tta):
    rng = np.random.default_rng(5)
    x = state(tta, rng, tendon=0.02)
    out = tta.evaluate(x, np.zeros(tta.nx), np.zeros(tta.nu))
    idx = [tta.muscles.index(m) for m in tta.removed]
    assert np.max(np.abs(out["muscle_forces"][idx])) < 1e-2  # N, at 2 cm tendon stretch
    # the removed muscles' moments (F_iso 1e-4 N) are ~0
    _, arms = pf.length_and_moment_arms(tta.fits, x[tta.Q], coordinate_names=tta.coordinates)
    removed_moment = np.asarray(arms)[idx, :].T @ out["muscle_forces"][idx]
    assert np.max(np.abs(removed_moment)) < 2e-3
    lo, hi = tta.control_bounds()
    assert np.all(hi[idx] == 0.0) and np.all(lo[idx] == 0.0)
    xlo, xhi = tta.state_bounds()
    assert np.all(xhi[tta.A][idx] == 0.0)
    # passive: prosthesis_passive with p's 600 N m/rad, 15 N m s/rad
    expected = passive_moments(x[tta.Q], x[tta.V], prosthesis_passive(PassiveParameters.for_model(tta.base), "r"))
    np.testing.assert_allclose(out["passive_moments"], np.asarray(expected).ravel(), rtol=1e-12, atol=1e-12)


def test_jacobians_match_central_differences(tta):
    rng = np.random.default_rng(6)
    p = tta.subject_parameters(70.0, 22.0, alignment={"alignment_abduction": 0.05, "alignment_ml": 0.005})
    x = state(tta, rng, p, ty=0.93)
    xdot, u = rng.normal(0, 0.5, tta.nx), rng.uniform(0, 1, tta.nu)
    f, jx, jxd, ju = (np.asarray(m) for m in tta.jacobians(x, xdot, u, p))
    fn = tta.dynamics
    for arg, jac in ((0, jx), (1, jxd), (2, ju)):
        base = [x, xdot, u]
        cols = rng.choice(base[arg].size, size=min(40, base[arg].size), replace=False)
        for j in cols:
            h = 1e-6 * max(1.0, abs(base[arg][j]))
            plus, minus = [b.copy() for b in base], [b.copy() for b in base]
            plus[arg][j] += h
            minus[arg][j] -= h
            fd = (np.asarray(fn(*plus, p)).ravel() - np.asarray(fn(*minus, p)).ravel()) / (2 * h)
            np.testing.assert_allclose(jac[:, j], fd, rtol=1e-5, atol=1e-5 * max(1.0, np.max(np.abs(fd))))


def test_free_flight_conserves_energy(able):
    """No muscles, no contact: v' = -M^-1 ID(q, v, 0) conserves kinetic + potential energy (RK4)."""
    p = able.subject_parameters(90.0, 25.0)
    q, v, vd, ps = ca.SX.sym("q", able.nq), ca.SX.sym("v", able.nq), ca.SX.sym("vd", able.nq), ca.SX.sym("p", able.np)
    tau = able.inertial(q, v, vd, ps)
    mass = ca.Function("m", [q, ps], [ca.jacobian(tau, vd)])
    bias = ca.Function("b", [q, v, ps], [ca.substitute(tau, vd, ca.DM.zeros(able.nq))])

    def rhs(y):
        qq, vv = y[:able.nq], y[able.nq:]
        acc = -np.linalg.solve(np.asarray(mass(qq, p)), np.asarray(bias(qq, vv, p)).ravel())
        return np.concatenate([vv, acc])

    rng = np.random.default_rng(7)
    y = np.concatenate([random_q(able, rng, 1.0, 0.3), rng.normal(0, 1.0, able.nq)])
    energy = lambda y: float(able.energy(y[:able.nq], y[able.nq:], p))
    e0, dt = energy(y), 1e-3
    for _ in range(150):
        k1 = rhs(y); k2 = rhs(y + dt / 2 * k1); k3 = rhs(y + dt / 2 * k2); k4 = rhs(y + dt * k3)
        y = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    ke = float(dyn.kinetic_energy(able.base, y[:able.nq] * 0 + y[:able.nq], y[able.nq:]))
    assert ke > 0
    assert abs(energy(y) - e0) < 1e-6 * max(1.0, abs(e0))


def test_uniform_scaling_law(able):
    """With q, v, vdot translations x lambda: inertial torques (without gravity) x mu lambda^2 on
    rotational rows and x mu lambda on translational rows; gravity torques x mu lambda and x mu."""
    rng = np.random.default_rng(8)
    ps = able.p0.copy()
    P = able.param_layout.slices()
    lam, mu = 1.13, 0.87
    ps[P["length_scale"]], ps[P["mass_scale"]] = lam, mu
    trans = np.array([c.motion == "translational" for c in able.base.coordinates()])
    q, v, vd = random_q(able, rng), rng.normal(0, 1, able.nq), rng.normal(0, 1, able.nq)
    sc = np.where(trans, lam, 1.0)
    zero = np.zeros(able.nq)
    t0 = lambda q, v, vd, p: np.asarray(able.inertial(q, v, vd, p)).ravel()
    grav0, grav_s = t0(q, zero, zero, able.p0), t0(sc * q, zero, zero, ps)
    dyn0 = t0(q, v, vd, able.p0) - grav0
    dyn_s = t0(sc * q, sc * v, sc * vd, ps) - grav_s
    np.testing.assert_allclose(dyn_s, np.where(trans, mu * lam, mu * lam ** 2) * dyn0, rtol=1e-10, atol=1e-9)
    np.testing.assert_allclose(grav_s, np.where(trans, mu, mu * lam) * grav0, rtol=1e-10, atol=1e-9)


def _tibia_and_foot(tta, p, q):
    P = tta.param_layout.unpack(p)
    align = [float(P[b][0]) for b in ("alignment_flexion", "alignment_abduction", "alignment_rotation",
                                      "alignment_ap", "alignment_ml")]
    q_ref = np.asarray(tta._reference_vector(ca.DM(q), 1.0, ca.DM(align))).ravel()
    poses = kin.body_poses(tta.body_model, q_ref)
    return {b: (np.asarray(poses[b][0]), np.asarray(poses[b][1]).ravel()) for b in ("femur_r", "tibia_r", "talus_r", "toes_r")}


@pytest.mark.parametrize("name,value", [("alignment_abduction", math.radians(5)),
                                        ("alignment_flexion", math.radians(5)),
                                        ("alignment_rotation", math.radians(5)),
                                        ("alignment_ap", 0.01), ("alignment_ml", 0.01)])
def test_alignment_sign_conventions(tta, name, value):
    q = np.zeros(tta.nq)
    p = tta.subject_parameters(tta.model_mass_kg, (tta.model_mass_kg / tta.reference_height_m ** 2),
                               alignment={name: value})
    ref, aligned = _tibia_and_foot(tta, tta.p0, q), _tibia_and_foot(tta, p, q)
    rel = aligned["tibia_r"][0] @ ref["tibia_r"][0].T  # rotation of the tibia in ground
    ankle_shift = aligned["talus_r"][1] - ref["talus_r"][1]
    toe_dir = lambda poses: poses["toes_r"][1] - poses["talus_r"][1]
    c, s = math.cos(value), math.sin(value)
    if name == "alignment_abduction":
        np.testing.assert_allclose(rel, [[1, 0, 0], [0, c, s], [0, -s, c]], atol=1e-12)  # about -x
        assert ankle_shift[2] > 0.03  # distal tibia away from the midline (right: +z)
        # the right foot is rotated 5 deg about the anterior axis
        foot_rel = aligned["toes_r"][0] @ ref["toes_r"][0].T
        assert abs(math.degrees(math.acos(foot_rel[1, 1])) - 5.0) < 1e-9
    elif name == "alignment_flexion":
        np.testing.assert_allclose(rel, [[c, s, 0], [-s, c, 0], [0, 0, 1]], atol=1e-12)  # about -z
        assert ankle_shift[0] < -0.03  # distal tibia posterior
    elif name == "alignment_rotation":
        np.testing.assert_allclose(rel, [[c, 0, s], [0, 1, 0], [-s, 0, c]], atol=1e-12)  # about +y
        before, after = toe_dir(ref), toe_dir(aligned)
        assert after[2] < before[2] - 0.005  # internal: toes turn medially (right: -z)
    else:
        np.testing.assert_allclose(rel, np.eye(3), atol=1e-12)
        axis = 0 if name == "alignment_ap" else 2
        expected = np.zeros(3)
        expected[axis] = 0.01
        np.testing.assert_allclose(ankle_shift, expected, atol=1e-12)
    # femur untouched
    np.testing.assert_allclose(aligned["femur_r"][0], ref["femur_r"][0], atol=1e-14)


def test_subject_parameters(able):
    p = able.subject_parameters(80.0, 24.0, factors={"fiso_n": np.full(92, 1.05)})
    P = able.param_layout.unpack(p)
    P0 = able.param_layout.unpack(able.p0)
    lam = math.sqrt(80.0 / 24.0) / able.reference_height_m
    assert abs(P["length_scale"][0] - lam) < 1e-14
    assert abs(P["mass_scale"][0] * able.model_mass_kg - 80.0) < 1e-12
    np.testing.assert_allclose(P["lceopt_m"], lam * P0["lceopt_m"])
    np.testing.assert_allclose(P["fiso_n"], 1.05 * P0["fiso_n"])
    assert abs(able.body_weight(p) - 80.0 * 9.80665) < 1e-9
