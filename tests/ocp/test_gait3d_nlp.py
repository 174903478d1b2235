"""The 3D model (Gait3D) enters the gait NLP through the same core as the planar one: a 5-point,
effort-only, full-cycle, backward-Euler NLP, built without compiling (compiling the 3D Hessian takes
~14 min), evaluated at the standing posture of `osim.standing.initial_guess` repeated over the points
(no solve): its residual rows are the model's own residual (times the row scale), its Jacobian has
one row per constraint."""

import dataclasses

import casadi as ca
import numpy as np
import pytest

from gaitstudy.model.interface import GaitModel
from gaitstudy.model.osim import kinematics as kin
from gaitstudy.model.osim.gait3d import Gait3D
from gaitstudy.model.osim.reference_gait3d import TRACKED_ANGLES, load_gait3d_reference
from gaitstudy.model.osim.standing import initial_guess
from gaitstudy.ocp.nlp import (NOMINAL_CYCLE_S, build, parameter_vector, residual_row_scale, variable_bounds,
                               variable_scale)
from gaitstudy.ocp.problem import GaitProblem, ProblemError, SolverSettings
from gaitstudy.ocp.structure import structure_of

NODES = 5
SPEED = 1.2
DURATION = 1.1


@pytest.fixture(scope="module")
def model():
    return Gait3D()


@pytest.fixture(scope="module")
def problem():
    solver = dataclasses.replace(SolverSettings(), compile=False)
    return GaitProblem(nodes=NODES, weights={"effort": 1.0}, speed_m_per_s=SPEED, solver=solver)


@pytest.fixture(scope="module")
def built(model, problem):
    return build(structure_of(model, problem), model)


def _guess(model):
    """Standing posture at every point, pelvis_tx moving forward at SPEED over one cycle."""
    x0, u0 = initial_guess(model, model.p0)
    X, U = np.tile(x0[:, None], NODES), np.tile(u0[:, None], NODES)
    k = model.coordinates.index("pelvis_tx")
    X[k] = SPEED * DURATION * np.arange(NODES) / NODES
    X[model.nq + k] = SPEED
    return X, U


def test_gait3d_is_a_gait_model(model):
    assert isinstance(model, GaitModel)
    spec = model.collocation_spec()
    assert spec.forward_index == model.coordinates.index("pelvis_tx")
    assert len(spec.state_scale) == len(spec.residual_divisors) == model.nx
    perm, sign = np.array(spec.mirror_x), np.array(spec.mirror_x_sign)
    assert np.array_equal(perm[perm], np.arange(model.nx))  # an involution
    assert np.array_equal(sign[perm] * sign, np.ones(model.nx))
    assert model.state_names[perm[model.state_names.index("q_hip_flexion_r")]] == "q_hip_flexion_l"
    assert sign[model.state_names.index("q_pelvis_tz")] == -1.0
    assert model.control_names[spec.mirror_u[model.control_names.index("tau_elbow_flex_r")]] == "tau_elbow_flex_l"


def test_residual_rows_are_the_models_residual(model, problem, built):
    X, U = _guess(model)
    z = built.decision.pack(X, U, None, DURATION)
    P = parameter_vector(built, model, problem)
    x = z / variable_scale(built.structure)
    g = np.asarray(built.solver.get_function("nlp_g")(x, P)).ravel()
    assert g.shape == (model.nx * NODES,)
    h = DURATION / NODES
    X_prev = np.roll(X, 1, axis=1)
    X_prev[model.coordinates.index("pelvis_tx"), 0] -= SPEED * DURATION  # periodicity: one cycle back
    scale = residual_row_scale(built.structure.collocation, NOMINAL_CYCLE_S / NODES)
    for i in range(NODES):
        f = model.residual(X[:, i], (X[:, i] - X_prev[:, i]) / h, U[:, i])
        np.testing.assert_allclose(g[i * model.nx:(i + 1) * model.nx], f * scale, rtol=1e-9, atol=1e-9)
    f_val = float(built.solver.get_function("nlp_f")(x, P))
    volume = model.muscle_file.fiso_n * model.muscle_file.lceopt_m
    weights = np.concatenate([volume / volume.sum() / model.nm, np.full(10, 1.5)])  # eq 4.14c
    assert f_val == pytest.approx(np.sum(weights * np.mean(U ** 2, axis=1)), rel=1e-12)
    g_jac, jac = built.solver.get_function("nlp_jac_g")(x, P)
    assert jac.shape == (g.size, x.size) and np.allclose(np.asarray(g_jac).ravel(), g)
    assert np.all(np.isfinite(jac.nonzeros()))
    # the Jacobian of the residual rows at point 0 w.r.t. its state equals the model's (chain rule)
    _, df_dx, df_dxdot, _ = model.jacobians(X[:, 0], (X[:, 0] - X_prev[:, 0]) / h, U[:, 0], model.p0)
    expected = (np.asarray(df_dx) + np.asarray(df_dxdot) / h) * scale[:, None] * variable_scale(built.structure)[:model.nx]
    np.testing.assert_allclose(np.asarray(ca.densify(jac[:model.nx, :model.nx])), expected, rtol=1e-8, atol=1e-8)


def test_bounds_pin_pelvis_tx_and_signals(model, problem, built):
    lo, hi = variable_bounds(built, model, problem)
    k = model.coordinates.index("pelvis_tx")
    assert lo[k] == hi[k] == 0.0
    X, U = _guess(model)
    z = built.decision.pack(X, U, None, DURATION)
    signals = built.signal_function(z=z, P=parameter_vector(built, model, problem))
    np.testing.assert_array_equal(np.asarray(signals["joint_angles"]), X[6:model.nq])
    assert signals["grf_bw"].shape == (6, NODES)


def test_tracking_is_eq_4_14b_against_the_3d_reference(model):
    """The tracking term at the guess equals eq 4.14b computed here from the reference: the 17 angles
    of TRACKED_ANGLES and the 6 GRF rows, each over its SD, mean over the points, plus the duration
    term, over N_track + 1 = 24."""
    solver = dataclasses.replace(SolverSettings(), compile=False)
    problem = GaitProblem(nodes=NODES, weights={"tracking": 1.0}, speed_m_per_s=SPEED, solver=solver)
    built = build(structure_of(model, problem), model)
    X, U = _guess(model)
    z = built.decision.pack(X, U, None, DURATION)
    P = parameter_vector(built, model, problem)
    term = float(built.term_function(z=z, P=P)["tracking"])
    ref = load_gait3d_reference().at(np.arange(NODES) / NODES)
    h = DURATION / NODES
    X_prev = np.roll(X, 1, axis=1)
    X_prev[model.coordinates.index("pelvis_tx"), 0] -= SPEED * DURATION
    grf = np.column_stack([model.evaluate(X[:, i], (X[:, i] - X_prev[:, i]) / h, U[:, i])["grf_bw"]
                           for i in range(NODES)])
    angles = X[[model.coordinates.index(c) for c in TRACKED_ANGLES]]
    z2 = np.vstack([(angles - ref.angles_mean_rad) / ref.angles_sd_rad, (grf - ref.grf_mean_bw) / ref.grf_sd_bw]) ** 2
    expected = (z2.sum() / NODES + ((DURATION - ref.duration_s) / 0.05) ** 2) / 24
    assert term == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("weights", [{"asymmetry": 1.0}, {"metabolic": 1.0}])
def test_terms_the_3d_model_cannot_provide_are_refused(model, weights):
    with pytest.raises(ProblemError, match="not available"):
        structure_of(model, GaitProblem(nodes=2 * NODES, weights=weights))


def _mirrored(v, perm, sign):
    """sign * v[perm] (a spec's sign of None: all +1)."""
    swapped = np.asarray(v)[np.asarray(perm)]
    return swapped if sign is None else np.asarray(sign) * swapped


def test_the_mirror_map_reflects_every_body_about_the_sagittal_plane(model):
    """Under the signed mirror of the spec, body b of the mirrored posture is body b' (left <-> right)
    of the posture reflected z -> -z: position Z p, rotation Z R Z (exactly: the file is symmetric)."""
    spec = model.collocation_spec()
    rng = np.random.default_rng(3)
    lo, hi = model.state_bounds()
    q = np.clip(rng.uniform(-0.4, 0.4, model.nq), lo[:model.nq], hi[:model.nq])
    nq = model.nq
    qm = _mirrored(q, spec.mirror_x[:nq], spec.mirror_x_sign[:nq])
    poses, mirrored = kin.body_poses(model.base, q), kin.body_poses(model.base, qm)
    Z = np.diag([1.0, 1.0, -1.0])

    def other(body):
        return body[:-2] + {"_r": "_l", "_l": "_r"}[body[-2:]] if body[-2:] in ("_r", "_l") else body

    for body, (R, p) in poses.items():
        Rm, pm = (np.asarray(a, dtype=float) for a in mirrored[other(body)])
        assert np.allclose(Z @ np.asarray(p, dtype=float), pm, atol=1e-12), body
        assert np.allclose(Z @ np.asarray(R, dtype=float) @ Z, Rm, atol=1e-12), body


def test_the_residual_of_a_mirrored_state_is_the_mirrored_residual(model):
    """f(Mx, Mxdot, Mu) = M f(x, xdot, u) at a random state, within the left/right difference of the
    separately fitted muscle paths (a wrong sign in the mirror gives errors of the rows' own size)."""
    spec = model.collocation_spec()
    rng = np.random.default_rng(4)
    lo, hi = model.state_bounds()
    lo, hi = np.where(np.isfinite(lo), lo, -1.0), np.where(np.isfinite(hi), hi, 1.0)
    x = lo + (hi - lo) * rng.random(model.nx)
    x[model.coordinates.index("pelvis_ty")] = 0.95
    xdot = 0.5 * rng.normal(size=model.nx)
    u = 0.5 * rng.random(model.nu)
    f = model.residual(x, xdot, u)
    mx = lambda v: _mirrored(v, spec.mirror_x, spec.mirror_x_sign)  # noqa: E731
    f_mirrored = model.residual(mx(x), mx(xdot), _mirrored(u, spec.mirror_u, spec.mirror_u_sign))
    for block in (model.Q, model.V, model.A, model.S):
        scale = np.abs(f[block]).max()
        assert np.abs(f_mirrored[block] - mx(f)[block]).max() <= 0.01 * scale


def test_trunk_shoulder_and_weighted_effort_are_eq_4_14c_to_e(model):
    """The 3D terms at the guess against eq 4.14c-e computed here: effort sum_j w_j mean u_j^2 with
    w = (V_j / sum V) / 92 for the stimulations (V = F_iso l_CE,opt) and 150 / 100 for the arm
    torques; trunk h sum ((v_tilt + v_lumbar_ext)^2 + (v_list + v_lumbar_bend)^2); shoulder h sum
    (q_arm_add_r^2 + q_arm_add_l^2)."""
    solver = dataclasses.replace(SolverSettings(), compile=False)
    problem = GaitProblem(nodes=NODES, weights={"effort": 1.0, "trunk": 1.0, "shoulder": 1.0},
                          speed_m_per_s=SPEED, solver=solver)
    built = build(structure_of(model, problem), model)
    X, U = _guess(model)
    rng = np.random.default_rng(5)
    U = U + rng.uniform(0, 0.3, U.shape)
    nq = model.nq
    for name in ("pelvis_tilt", "pelvis_list", "lumbar_extension", "lumbar_bending"):
        X[nq + model.coordinates.index(name)] = rng.uniform(-1, 1, NODES)
    for name in ("arm_add_r", "arm_add_l"):
        X[model.coordinates.index(name)] = rng.uniform(-0.3, 0.3, NODES)
    z = built.decision.pack(X, U, None, DURATION)
    terms = built.term_function(z=z, P=parameter_vector(built, model, problem))
    volume = model.muscle_file.fiso_n * model.muscle_file.lceopt_m
    w = np.concatenate([volume / volume.sum() / 92, np.full(10, 1.5)])
    assert float(terms["effort"]) == pytest.approx(np.sum(w * np.mean(U ** 2, axis=1)), rel=1e-12)
    h = DURATION / NODES

    def v(c):
        return X[nq + model.coordinates.index(c)]

    trunk = h * np.sum((v("pelvis_tilt") + v("lumbar_extension")) ** 2 + (v("pelvis_list") + v("lumbar_bending")) ** 2)
    assert float(terms["trunk"]) == pytest.approx(trunk, rel=1e-12)
    shoulder = h * np.sum(X[model.coordinates.index("arm_add_r")] ** 2 + X[model.coordinates.index("arm_add_l")] ** 2)
    assert float(terms["shoulder"]) == pytest.approx(shoulder, rel=1e-12)


@pytest.mark.parametrize("term", ["trunk", "shoulder"])
def test_the_planar_model_refuses_the_3d_terms(term):
    from gaitstudy.model import Gait2D, default_parameters
    with pytest.raises(ProblemError, match="not available"):
        structure_of(Gait2D(default_parameters()), GaitProblem(nodes=NODES, weights={term: 1.0}))
