"""Joint loads (gaitstudy.model.osim.joint_loads) and the Gait3D joint-load outputs, each against an
independent computation: statics of a hanging model (subtree weights and mass centres), the
generalized forces of inverse_dynamics as the projection on the joint's velocity Jacobian (from AD of
the poses), Newton-Euler of a subtree by finite differences of its momenta (from body_velocities),
the similarity law of uniform scaling, an added point force, the sign of the knee abduction moment,
and Gait3D's outputs against the numerically scaled OpenSim model (modifications.scale_model)."""

import dataclasses
import math

import casadi as ca
import numpy as np
import pytest

from gaitstudy.model.osim import dynamics as dyn
from gaitstudy.model.osim import joint_loads as jl
from gaitstudy.model.osim import kinematics as kin
from gaitstudy.model.osim import modifications as mod
from gaitstudy.model.osim.gait3d import HAMNER_PATH, Gait3D
from gaitstudy.model.osim.ground_contact import hamner_contact_points
from gaitstudy.model.osim.reader import read_osim

LEG_JOINTS = ("hip_r", "knee_r", "hip_l", "knee_l")
SOME_JOINTS = ("ground_pelvis",) + LEG_JOINTS + ("back", "acromial_l", "elbow_r", "ankle_r", "mtp_l")


@pytest.fixture(scope="module")
def base():
    return mod.chapter4_model(read_osim(HAMNER_PATH))


@pytest.fixture(scope="module")
def aligned(base):
    return mod.insert_knee_alignment(base, "r")


@pytest.fixture(scope="module")
def shifted(base):
    """Hamner's child frames all sit at the body origins; here the hip_r, knee_l and back child
    frames are offset and rotated (another valid model), so the joint centre J is not the origin."""
    offsets = {"hip_r": ((0.02, 0.17, -0.01), (0.1, -0.2, 0.3)), "knee_l": ((0.01, 0.02, 0.005), (0.0, 0.0, 0.0)),
               "back": ((-0.03, -0.05, 0.02), (0.0, 0.15, -0.1))}
    joints = tuple(dataclasses.replace(j, child=dataclasses.replace(j.child, translation_m=offsets[j.name][0],
                                                                    orientation_rad=offsets[j.name][1]))
                   if j.name in offsets else j for j in base.joints)
    return dataclasses.replace(base, joints=joints)


@pytest.fixture(scope="module")
def models(base, aligned, shifted):
    return {"base": base, "aligned": aligned, "shifted": shifted}


@pytest.fixture(scope="module")
def able():
    return Gait3D()


@pytest.fixture(scope="module")
def tta():
    return Gait3D("r")


# ----------------------------------------------------------------------------- independent helpers

def random_state(model, rng, speed=2.0, accel=10.0):
    """q in the middle half of each range (pelvis at ~1 m), speeds and accelerations uniform."""
    coords = model.coordinates()
    names = kin.coordinate_names(model)
    q = np.array([np.mean(c.range) + 0.25 * (c.range[1] - c.range[0]) * rng.uniform(-1, 1) for c in coords])
    q[names.index("pelvis_ty")] = 1.0 + rng.uniform(-0.1, 0.1)
    scale = np.array([0.25 if c.motion == "translational" else 1.0 for c in coords])
    return q, rng.uniform(-speed, speed, len(coords)) * scale, rng.uniform(-accel, accel, len(coords)) * scale


def subtree(model, joint_name):
    """The child body of the joint and every body distal to it."""
    tree = kin.joint_tree(model)
    bodies = {next(c for j, _, c in tree if j.name == joint_name)}
    for _, parent, child in tree:
        if parent in bodies:
            bodies.add(child)
    return bodies


def joint_of(model, name):
    return next(j for j in model.joints if j.name == name)


def centre_in_ground(model, q, joint_name):
    joint = joint_of(model, joint_name)
    return np.asarray(kin.station_position(model, q, joint.child.body, joint.child.translation_m)).ravel()


def numbers(load):
    return {k: np.asarray(getattr(load, k)).ravel() for k in
            ("force_ground", "moment_ground", "force_child", "moment_child", "force_parent", "moment_parent")}


def loads_of(model, q, qd, qdd, external=(), gravity=None, joints=None):
    return {name: numbers(load) for name, load in jl.joint_loads(model, q, qd, qdd, external, gravity, joints).items()}


def momentum_function(model, bodies):
    """(q, qd, P) -> (linear momentum, angular momentum about the ground point P, mass, sum m c) of
    the bodies, from body_poses and body_velocities (no RNEA)."""
    n = len(model.coordinates())
    q, qd, point = ca.SX.sym("q", n), ca.SX.sym("qd", n), ca.SX.sym("P", 3)
    poses, twists = kin.body_poses(model, q), kin.body_velocities(model, q, qd)
    lin, ang, mass, first = ca.SX.zeros(3), ca.SX.zeros(3), 0.0, ca.SX.zeros(3)
    for body in model.bodies:
        if body.name not in bodies:
            continue
        rot, origin = poses[body.name]
        omega, v_origin = twists[body.name]
        arm = ca.mtimes(rot, ca.DM(body.mass_center_m))
        c, v_c = origin + arm, v_origin + ca.cross(omega, arm)
        inertia = ca.mtimes(ca.mtimes(rot, ca.DM(dyn.inertia_matrix(body))), rot.T)
        lin += body.mass_kg * v_c
        ang += ca.cross(c - point, body.mass_kg * v_c) + ca.mtimes(inertia, omega)
        mass += body.mass_kg
        first += body.mass_kg * c
    return ca.Function("momentum", [q, qd, point], [lin, ang, mass, first])


def velocity_jacobians(model, joint_name):
    """q -> (Jw, Jv) (3 x n each): d(child angular velocity)/d qd and d(velocity of the joint
    centre)/d qd, in ground, from AD of the child's pose and of the centre's position."""
    n = len(model.coordinates())
    q, qd = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    joint = joint_of(model, joint_name)
    rot, _ = kin.body_poses(model, q)[joint.child.body]
    centre = kin.station_position(model, q, joint.child.body, joint.child.translation_m)
    omega = kin.vee(ca.mtimes(ca.jtimes(rot, q, qd), rot.T))
    return ca.Function("velocity_jacobians", [q], [ca.jacobian(omega, qd), ca.jacobian(centre, q)])


def foot_forces(rng, scale=300.0):
    return [("calcn_r", (0.12, -0.03, 0.02), rng.normal(0, scale, 3)),
            ("toes_l", (0.04, -0.01, -0.01), rng.normal(0, scale, 3)),
            ("hand_r", (0.0, -0.05, 0.0), rng.normal(0, 30, 3))]


# ----------------------------------------------------------------------------- 1. statics

@pytest.mark.parametrize("which", ["base", "shifted"])
def test_hanging_model_carries_the_subtree_weight(models, which):
    """Zero speed and acceleration, no contact: F = -m_S g (upward), M = -(c_S - J) x m_S g."""
    base = models[which]
    g = np.asarray(base.gravity_m_s2)
    rng = np.random.default_rng(1)
    n = len(base.coordinates())
    zero = np.zeros(n)
    for _ in range(3):
        q, _, _ = random_state(base, rng)
        loads = loads_of(base, q, zero, zero, joints=SOME_JOINTS[1:])
        poses = kin.body_poses(base, q)
        for name, load in loads.items():
            bodies = subtree(base, name)
            _, _, mass, first = momentum_function(base, bodies)(q, zero, np.zeros(3))
            mass, com = float(mass), np.asarray(first).ravel() / float(mass)
            centre = centre_in_ground(base, q, name)
            np.testing.assert_allclose(load["force_ground"], -mass * g, rtol=1e-12, atol=1e-11)
            np.testing.assert_allclose(load["moment_ground"], -np.cross(com - centre, mass * g), rtol=1e-10, atol=1e-11)
            # components in the child and parent frames are the same vectors
            joint = joint_of(base, name)
            r_child = np.asarray(poses[joint.child.body][0])
            r_parent = np.asarray(poses[joint.parent.body][0])
            np.testing.assert_allclose(r_child @ load["force_child"], load["force_ground"], atol=1e-10)
            np.testing.assert_allclose(r_child @ load["moment_child"], load["moment_ground"], atol=1e-10)
            np.testing.assert_allclose(r_parent @ load["force_parent"], load["force_ground"], atol=1e-10)
            np.testing.assert_allclose(r_parent @ load["moment_parent"], load["moment_ground"], atol=1e-10)
        # the leg below the hip: femur, tibia, (talus 0 kg), calcn, toes
        leg = sum(b.mass_kg for b in base.bodies if b.name in ("femur_r", "tibia_r", "talus_r", "calcn_r", "toes_r"))
        assert loads["hip_r"]["force_ground"][1] == pytest.approx(leg * 9.80665, rel=1e-12)


# ----------------------------------------------------------------------------- 2. generalized forces

@pytest.mark.parametrize("which", ["base", "aligned", "shifted"])
def test_projection_on_the_velocity_jacobian_is_the_generalized_force(models, which):
    """tau_k = M . d(omega_child)/d(qd_k) + F . d(v_J)/d(qd_k) for every coordinate k of the joint
    (the knee's flexion with its SimmSpline translations, the hips, the free pelvis with its
    translations), against inverse_dynamics with point forces; with the alignment joint at nonzero
    values for the prosthesis body model."""
    model = models[which]
    names = kin.coordinate_names(model)
    joints = SOME_JOINTS + (("alignment_r",) if which == "aligned" else ())
    slices = kin.coordinate_slices(model)
    jacobians = {name: velocity_jacobians(model, name) for name in joints}
    rng = np.random.default_rng(2)
    for _ in range(3):
        q, qd, qdd = random_state(model, rng)
        if which == "aligned":
            for cname, value in zip(mod.alignment_coordinate_names("r"), (0.1, -0.08, 0.12, 0.01, -0.015)):
                q[names.index(cname)] = value
        external = foot_forces(rng)
        tau = np.asarray(dyn.inverse_dynamics(model, q, qd, qdd, external)).ravel()
        loads = loads_of(model, q, qd, qdd, external, joints=joints)
        for name in joints:
            jw, jv = (np.asarray(m) for m in jacobians[name](q))
            projected = loads[name]["moment_ground"] @ jw + loads[name]["force_ground"] @ jv
            sl = slices[name]
            assert sl.stop > sl.start
            np.testing.assert_allclose(projected[sl], tau[sl], rtol=1e-10, atol=1e-9 * max(1.0, np.max(np.abs(tau[sl]))))


# ----------------------------------------------------------------------------- 3. Newton-Euler

def five_point_derivative(f, h):
    return (8.0 * (f(h) - f(-h)) - (f(2 * h) - f(-2 * h))) / (12.0 * h)


@pytest.mark.parametrize("which,joint_name", [("base", "hip_r"), ("base", "knee_l"), ("base", "back"),
                                              ("base", "ground_pelvis"), ("shifted", "hip_r"), ("shifted", "knee_l"),
                                              ("shifted", "back")])
def test_newton_euler_of_the_subtree_by_finite_differences(models, which, joint_name):
    """Along q(t) = q0 + v0 t + a0 t^2 / 2: F = dL/dt - m_S g - sum F_k and M = dH_P/dt - (c_S - P) x
    m_S g - sum (r_k - P) x F_k at t = 0, P = J(q0) fixed in ground, with L, H_P the subtree's
    momenta from body_velocities, differentiated by five-point central differences."""
    base = models[which]
    g = np.asarray(base.gravity_m_s2)
    bodies = subtree(base, joint_name)
    momentum = momentum_function(base, bodies)
    rng = np.random.default_rng(3)
    for _ in range(2):
        q0, v0, a0 = random_state(base, rng)
        external = foot_forces(rng)
        load = loads_of(base, q0, v0, a0, external, joints=[joint_name])[joint_name]
        point = centre_in_ground(base, q0, joint_name)

        def at(t, k):
            return np.asarray(momentum(q0 + v0 * t + 0.5 * a0 * t * t, v0 + a0 * t, point)[k]).ravel()

        d_lin = five_point_derivative(lambda t: at(t, 0), 1e-3)
        d_ang = five_point_derivative(lambda t: at(t, 1), 1e-3)
        _, _, mass, first = momentum(q0, v0, point)
        mass, com = float(mass), np.asarray(first).ravel() / float(mass)
        force = d_lin - mass * g
        moment = d_ang - np.cross(com - point, mass * g)
        poses = kin.body_poses(base, q0)
        for body, local, f in external:
            if body in bodies:
                r = np.asarray(poses[body][1]).ravel() + np.asarray(poses[body][0]) @ np.asarray(local)
                force = force - f
                moment = moment - np.cross(r - point, f)
        scale = max(1.0, np.max(np.abs(force)), np.max(np.abs(moment)))
        np.testing.assert_allclose(load["force_ground"], force, rtol=0, atol=1e-7 * scale)
        np.testing.assert_allclose(load["moment_ground"], moment, rtol=0, atol=1e-7 * scale)


# ----------------------------------------------------------------------------- 4. scaling

def test_similarity_law_of_uniform_scaling(base):
    """Scaled body (mod.scale_model: lengths x lambda, masses x mu) at (q, v, a) with gravity g and
    point forces F = mu lambda times the reference body's loads at (q~, v~, a~) (translations /
    lambda) with g / lambda and F / (mu lambda), moments mu lambda^2 times."""
    lam, mu = 1.13, 0.87
    scaled = mod.scale_model(base, lam, mu)
    trans = np.array([c.motion == "translational" for c in base.coordinates()])
    g = np.asarray(base.gravity_m_s2)
    rng = np.random.default_rng(4)
    q, v, a = random_state(scaled, rng)
    external = foot_forces(rng)
    s = np.where(trans, lam, 1.0)
    ref = loads_of(base, q / s, v / s, a / s, [(b, p, f / (mu * lam)) for b, p, f in external], gravity=g / lam,
                   joints=SOME_JOINTS)
    big = loads_of(scaled, q, v, a, [(b, tuple(lam * np.asarray(p)), f) for b, p, f in external], joints=SOME_JOINTS)
    for name in SOME_JOINTS:
        for frame in ("ground", "child", "parent"):
            f_ref, m_ref = ref[name][f"force_{frame}"], ref[name][f"moment_{frame}"]
            np.testing.assert_allclose(big[name][f"force_{frame}"], mu * lam * f_ref, rtol=1e-11,
                                       atol=1e-10 * max(1.0, np.max(np.abs(f_ref))))
            np.testing.assert_allclose(big[name][f"moment_{frame}"], mu * lam ** 2 * m_ref, rtol=1e-11,
                                       atol=1e-10 * max(1.0, np.max(np.abs(m_ref))))


def gait3d_state(model, rng, p):
    """A state with the pelvis low enough for contact (grf checked by the caller)."""
    lam = float(model.param_layout.unpack(p)["length_scale"][0])
    x = np.zeros(model.nx)
    for i, c in enumerate(model.base.coordinates()):
        lo, hi = c.range
        if c.motion == "translational":
            x[i] = rng.uniform(-0.2, 0.2) * lam
        else:
            lo, hi = max(lo, -1.0), min(hi, 1.0)
            x[i] = (lo + hi) / 2 + 0.3 * (hi - lo) / 2 * rng.uniform(-1, 1)
    x[model.coordinates.index("pelvis_ty")] = 0.88 * lam
    x[model.V] = rng.normal(0, 0.5, model.nq)
    x[model.A] = rng.uniform(0.05, 0.9, model.nm)
    P = model.param_layout.unpack(p)
    x[model.S] = np.maximum(model.muscle_lengths(x[model.Q], p) - P["see_slack_m"], 0.5 * P["lceopt_m"])
    return x


@pytest.mark.parametrize("variant", ["able", "tta"])
def test_gait3d_outputs_equal_the_numerically_scaled_model(able, tta, variant):
    """Gait3D's joint-load outputs of a virtual subject (85 kg, BMI 26; the prosthesis variant with
    a nonzero alignment) against joint_loads of mod.scale_model(body model) with the contact forces
    of `outputs` applied at the scaled contact points; frames, resultants and the normalisation by
    the subject's mass (kg) and height sqrt(mass / BMI) (m) by hand; and the projection of the knee
    load on the knee's velocity Jacobian equal to eq 4.1's inverse-dynamics row (f + joint_moments)."""
    model = able if variant == "able" else tta
    mass_kg, bmi = 85.0, 26.0
    alignment = {"alignment_abduction": 0.1, "alignment_rotation": -0.07, "alignment_ml": 0.012,
                 "alignment_flexion": 0.05, "alignment_ap": -0.008} if variant == "tta" else None
    p = model.subject_parameters(mass_kg, bmi, alignment=alignment)
    P = model.param_layout.unpack(p)
    lam, mu = float(P["length_scale"][0]), float(P["mass_scale"][0])
    height = math.sqrt(mass_kg / bmi)
    rng = np.random.default_rng(5 if variant == "able" else 6)
    x = gait3d_state(model, rng, p)
    xdot = rng.normal(0, 1, model.nx)
    u = rng.uniform(0, 1, model.nu)
    out = model.evaluate(x, xdot, u, p)
    assert np.max(np.abs(out["grf"])) > 50.0  # contact is active

    body = model.body_model
    scaled = mod.scale_model(body, lam, mu)
    names = kin.coordinate_names(body)
    q, v, vdot = (np.zeros(len(names)) for _ in range(3))
    for i, c in enumerate(model.coordinates):
        j = names.index(c)
        q[j], v[j], vdot[j] = x[model.Q][i], x[model.V][i], xdot[model.V][i]
    for key, value in (alignment or {}).items():
        q[names.index(key + "_r")] = value
    forces = out["contact_forces"].reshape(3, -1, order="F")
    external = [(pt.body, tuple(lam * np.asarray(pt.location_m)), forces[:, i])
                for i, pt in enumerate(hamner_contact_points())]
    loads = loads_of(scaled, q, v, vdot, external, joints=LEG_JOINTS)
    poses = kin.body_poses(scaled, q)
    for side in ("r", "l"):
        femur = np.asarray(poses[f"femur_{side}"][0])
        knee_child = joint_of(scaled, f"knee_{side}").child.body
        tibia = np.asarray(poses[knee_child][0])
        assert knee_child == (f"knee_alignment_{side}" if variant == "tta" and side == "r" else f"tibia_{side}")
        for j in ("hip", "knee"):
            load = loads[f"{j}_{side}"]
            ground = np.concatenate([load["force_ground"], load["moment_ground"]])
            scale = max(1.0, np.max(np.abs(ground)))
            tol = dict(rtol=1e-9, atol=1e-9 * scale)
            np.testing.assert_allclose(out[f"{j}_load_ground_{side}"], ground, **tol)
            in_femur = np.concatenate([femur.T @ load["force_ground"], femur.T @ load["moment_ground"]])
            np.testing.assert_allclose(out[f"{j}_load_femur_{side}"], in_femur, **tol)
            resultant = np.linalg.norm(load["force_ground"])
            assert out[f"{j}_force_{side}"][0] == pytest.approx(resultant, rel=1e-9)
            assert out[f"{j}_force_per_kg_{side}"][0] == pytest.approx(resultant / mass_kg, rel=1e-9)
        in_tibia = np.concatenate([tibia.T @ loads[f"knee_{side}"]["force_ground"],
                                   tibia.T @ loads[f"knee_{side}"]["moment_ground"]])
        np.testing.assert_allclose(out[f"knee_load_tibia_{side}"], in_tibia, rtol=1e-9,
                                   atol=1e-9 * max(1.0, np.max(np.abs(in_tibia))))
        m_femur_x = (femur.T @ loads[f"knee_{side}"]["moment_ground"])[0]
        abduction = -m_femur_x if side == "r" else m_femur_x
        assert out[f"knee_abduction_moment_{side}"][0] == pytest.approx(abduction, rel=1e-9, abs=1e-9)
        assert out[f"knee_abduction_moment_per_kg_m_{side}"][0] == pytest.approx(
            abduction / (mass_kg * height), rel=1e-9, abs=1e-12)

    # projection of the scaled knee and hip loads = the ID rows of eq 4.1 (f + joint_moments)
    tau_id = model.residual(x, xdot, u, p)[model.V] + out["joint_moments"]
    for side in ("r", "l"):
        for j, coords in (("knee", ("knee_angle",)), ("hip", ("hip_flexion", "hip_adduction", "hip_rotation"))):
            jw, jv = (np.asarray(m) for m in velocity_jacobians(scaled, f"{j}_{side}")(q))
            load = out[f"{j}_load_ground_{side}"]
            for c in coords:
                k = names.index(f"{c}_{side}")
                row = model.coordinates.index(f"{c}_{side}")
                assert load[3:] @ jw[:, k] + load[:3] @ jv[:, k] == pytest.approx(
                    tau_id[row], rel=1e-8, abs=1e-8 * max(1.0, np.max(np.abs(load))))


# ----------------------------------------------------------------------------- 5. point forces

def test_a_foot_force_changes_the_loads_above_it_only(base):
    """Adding F at a calcn_r point r changes the right knee and hip loads by -F and -(r - J) x F
    (the parent side no longer has to supply it) and leaves the left leg and the back unchanged."""
    rng = np.random.default_rng(7)
    q, qd, qdd = random_state(base, rng)
    external = foot_forces(rng)
    extra = ("calcn_r", (0.15, -0.04, -0.03), np.array([120.0, 800.0, -60.0]))
    before = loads_of(base, q, qd, qdd, external, joints=SOME_JOINTS)
    after = loads_of(base, q, qd, qdd, external + [extra], joints=SOME_JOINTS)
    rot, origin = kin.body_poses(base, q)["calcn_r"]
    r = np.asarray(origin).ravel() + np.asarray(rot) @ np.asarray(extra[1])
    f = extra[2]
    for name in ("knee_r", "hip_r", "ankle_r", "ground_pelvis"):
        centre = centre_in_ground(base, q, name)
        np.testing.assert_allclose(after[name]["force_ground"] - before[name]["force_ground"], -f, atol=1e-9)
        np.testing.assert_allclose(after[name]["moment_ground"] - before[name]["moment_ground"],
                                   -np.cross(r - centre, f), atol=1e-9)
    for name in ("knee_l", "hip_l", "back", "acromial_l", "elbow_r", "mtp_l"):
        for key in before[name]:
            np.testing.assert_array_equal(after[name][key], before[name][key])


@pytest.mark.parametrize("side", ["r", "l"])
def test_knee_abduction_sign(base, side):
    """Standing pose, no gravity, an upward 1000 N force at a point d = 4 cm medial of the knee
    centre (right leg: -z, left: +z) and 40 cm below it: the femur must hold an abduction (valgus)
    moment on the tibia of 1000 N x 0.04 m (positive); a lateral point gives the negative."""
    n = len(base.coordinates())
    q, zero = np.zeros(n), np.zeros(n)
    q[kin.coordinate_names(base).index("pelvis_ty")] = 1.0
    assert np.allclose(np.asarray(kin.body_poses(base, q)[f"tibia_{side}"][0]), np.eye(3))
    medial = -1.0 if side == "r" else 1.0
    for sense, expected in ((medial, 40.0), (-medial, -40.0)):
        # tibia frame = ground axes at this pose; the point in tibia coordinates (knee centre = origin)
        point = (0.0, -0.4, 0.04 * sense)
        load = jl.joint_loads(base, q, zero, zero, [(f"tibia_{side}", point, np.array([0.0, 1000.0, 0.0]))],
                              gravity=(0.0, 0.0, 0.0), joints=[f"knee_{side}"])[f"knee_{side}"]
        for frame in ("parent", "child"):
            moment_x = float(getattr(load, f"moment_{frame}")[0])
            assert float(jl.abduction_moment(moment_x, side)) == pytest.approx(expected, rel=1e-12)


def test_symbolic_equals_numeric(base):
    """An SX Function of joint_loads gives the numeric (DM) values."""
    n = len(base.coordinates())
    q, qd, qdd = (ca.SX.sym(s, n) for s in ("q", "qd", "qdd"))
    force = ca.SX.sym("F", 3)
    sym = jl.joint_loads(base, q, qd, qdd, [("calcn_l", (0.1, 0.0, 0.0), force)], joints=["knee_l", "hip_r"])
    f = ca.Function("loads", [q, qd, qdd, force], [sym["knee_l"].in_frame("ground"), sym["hip_r"].in_frame("parent")])
    rng = np.random.default_rng(9)
    state = random_state(base, rng)
    value = rng.normal(0, 100, 3)
    num = jl.joint_loads(base, *state, [("calcn_l", (0.1, 0.0, 0.0), value)], joints=["knee_l", "hip_r"])
    got = f(*state, value)
    np.testing.assert_allclose(np.asarray(got[0]).ravel(), np.asarray(num["knee_l"].in_frame("ground")).ravel(),
                               rtol=1e-13, atol=1e-10)
    np.testing.assert_allclose(np.asarray(got[1]).ravel(), np.asarray(num["hip_r"].in_frame("parent")).ravel(),
                               rtol=1e-13, atol=1e-10)
    with pytest.raises(ValueError):
        jl.joint_loads(base, *state, joints=["no_such_joint"])
