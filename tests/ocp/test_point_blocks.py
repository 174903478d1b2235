"""IPOPT's derivative functions assembled from per-point blocks (ocp.point_blocks) against CasADi's AD of
the whole expanded NLP, on every transcription and term and on noisy multi-cycle series, and compiled
against the virtual machine."""

from dataclasses import replace

import casadi as ca
import numpy as np
import pytest

from gaitstudy.model import Gait2D, ProsthesisParameters, default_parameters
from gaitstudy.model.codegen import compiler_available
from gaitstudy.ocp import multicycle
from gaitstudy.ocp import nlp as nlp_module
from gaitstudy.ocp.nlp import build, parameter_vector, variable_scale
from gaitstudy.ocp.problem import GaitProblem, SolverSettings
from gaitstudy.ocp.solve import make_guess
from gaitstudy.ocp.structure import structure_of
from gaitstudy.ocp.transcription import Periodicity

NODES = 8
VM = SolverSettings(compile=False)  # the blocks in CasADi's virtual machine (no compiler needed)
CASES = {
    "backward_euler, tracking + effort": (GaitProblem(nodes=NODES, solver=VM), "muscles"),
    "midpoint, half cycle, regularisation": (
        GaitProblem(nodes=NODES, scheme="midpoint", cycle="half", solver=VM,
                    weights={"tracking": 1.0, "effort": 10.0, "regularisation": 1e-3}), "muscles"),
    "trapezoid, fixed duration": (GaitProblem(nodes=NODES, scheme="trapezoid", duration_s=1.1, solver=VM), "muscles"),
    "asymmetry, prosthesis": (GaitProblem(nodes=NODES, weights={"tracking": 1.0, "asymmetry": 0.01}, solver=VM),
                              "prosthesis"),
    "metabolic weighted and constrained effort": (
        GaitProblem(nodes=NODES, weights={"tracking": 1.0, "metabolic": 0.1}, upper_bounds={"effort": 0.05},
                    metabolic_model="bhargava", solver=VM), "muscles"),
    "torque-driven": (GaitProblem(nodes=NODES, weights={"tracking": 1.0, "effort": 0.001}, solver=VM), "torques"),
}


def _model(kind: str) -> Gait2D:
    if kind == "prosthesis":
        return Gait2D(default_parameters(prosthesis=ProsthesisParameters(side="right")))
    return Gait2D(default_parameters(actuation=kind))


def _expanded_reference(built, model, problem):
    """grad f, jac g and the Lagrangian Hessian by CasADi's AD of the whole NLP expanded to SX."""
    s, n = built.structure, problem.nodes
    per = Periodicity.of(s.collocation, s.cycle == "half")
    x, P = ca.MX.sym("x", built.decision.size), ca.MX.sym("P", built.params.size)
    point = nlp_module._point_function(s, model)
    z = variable_scale(s) * x
    dummy = ca.MX.sym("F", point.size1_out(0), n), ca.MX.sym("Q", point.size1_out(1), n)
    inputs = nlp_module._transcribe(s, per, z, P, *dummy)[2]
    F, Q = point.map(n)(inputs, built.params.unpack(P)["model"])
    f, g = nlp_module._transcribe(s, per, z, P, F, Q)[:2]
    oracle = ca.Function("oracle", [x, P], [f, g]).expand()
    xs, ps = ca.SX.sym("x", x.shape[0]), ca.SX.sym("P", P.shape[0])
    fs, gs = oracle(xs, ps)
    lam_f, lam_g = ca.SX.sym("lam_f"), ca.SX.sym("lam_g", gs.shape[0])
    hess = ca.triu(ca.hessian(lam_f * fs + ca.dot(lam_g, gs), xs)[0])
    return ca.Function("reference", [xs, ps, lam_f, lam_g], [fs, ca.gradient(fs, xs), gs, ca.jacobian(gs, xs), hess])


def _point(built, model, problem, seed=0):
    """A perturbed Winter guess (scaled variables), P and random multipliers."""
    rng = np.random.default_rng(seed)
    guess = make_guess(model, problem, "winter")
    V = np.zeros_like(guess.X) if built.decision.has_derivatives else None
    x = built.decision.pack(guess.X, guess.U, V, guess.T) / variable_scale(built.structure)
    x = x * (1 + 0.02 * rng.standard_normal(x.size)) + 0.01 * rng.standard_normal(x.size)
    return x, parameter_vector(built, model, problem), 0.7, rng.standard_normal(built.n_constraints)


def _assert_close(a, b, what):
    a, b = ca.DM(a).full(), ca.DM(b).full()
    scale = max(1.0, np.abs(b).max())
    assert np.abs(a - b).max() <= 1e-10 * scale, f"{what}: max |diff| {np.abs(a - b).max():.3g} (scale {scale:.3g})"


@pytest.mark.parametrize("case", list(CASES))
def test_assembled_derivatives_equal_the_ad_of_the_expanded_nlp(case):
    problem, kind = CASES[case]
    model = _model(kind)
    built = build(structure_of(model, problem), model)
    x, P, lam_f, lam_g = _point(built, model, problem)
    f, grad, g, jac, hess = _expanded_reference(built, model, problem)(x, P, lam_f, lam_g)
    solver = built.solver
    got_f, got_grad = solver.get_function("nlp_grad_f")(x, P)
    got_g, got_jac = solver.get_function("nlp_jac_g")(x, P)
    got_hess = solver.get_function("nlp_hess_l")(x, P, lam_f, lam_g)
    _assert_close(solver.get_function("nlp_f")(x, P), f, "f")
    _assert_close(got_f, f, "f of grad_f")
    _assert_close(got_grad, grad, "grad f")
    _assert_close(solver.get_function("nlp_g")(x, P), g, "g")
    _assert_close(got_g, g, "g of jac_g")
    _assert_close(got_jac, jac, "jac g")
    _assert_close(got_hess, hess, "Lagrangian Hessian")
    assert np.abs(ca.DM(hess).full()).max() > 0 and np.abs(ca.DM(jac).full()).max() > 0


@pytest.mark.skipif(not compiler_available(), reason="no C compiler")
def test_compiled_blocks_give_the_virtual_machine_values(tmp_path, monkeypatch):
    monkeypatch.setenv("GAITSTUDY_CACHE", str(tmp_path))
    problem, kind = CASES["metabolic weighted and constrained effort"]
    model = _model(kind)
    plain = build(structure_of(model, problem), model)
    compiled_problem = replace(problem, solver=SolverSettings(compile=True))
    compiled = build(structure_of(model, compiled_problem), model)
    assert list((tmp_path / "codegen").glob("point_hessian_*.so"))
    _assert_same_functions(compiled, plain, *_point(plain, model, problem, seed=1))


@pytest.mark.skipif(not compiler_available(), reason="no C compiler")
def test_blocks_above_the_instruction_limit_are_compiled_in_column_blocks(tmp_path, monkeypatch):
    """With the limit between the planar value (4.7k) and Jacobian (13.9k) blocks, the Jacobian and
    the Hessian become several libraries of contiguous columns, each within the limit; the NLP's
    derivatives are the virtual machine's."""
    from gaitstudy.ocp import nlp, point_blocks
    monkeypatch.setenv("GAITSTUDY_CACHE", str(tmp_path))
    monkeypatch.setattr(point_blocks, "MAX_COMPILED_INSTRUCTIONS", 10_000)
    problem, kind = CASES["backward_euler, tracking + effort"]
    model = _model(kind)
    compiled_problem = replace(problem, solver=SolverSettings(compile=True))
    s = structure_of(model, compiled_problem)
    point = nlp._point_function(s, model)
    blocks = point_blocks.point_derivatives(point, compile=True)
    assert all(not block.is_a("SXFunction") for block in blocks.values())
    libraries = {path.name.rsplit("_", 1)[0] for path in (tmp_path / "codegen").glob("*.so")}
    assert {"point_value", "point_value_q", "point_vjp_q", "point_hessian_gradients"} <= libraries
    assert "point_jacobian" not in libraries and "point_hessian" not in libraries
    n_y = point.size1_in(0)
    for name in ("point_jacobian", "point_hessian"):
        ranges = sorted(tuple(int(k) for k in lib[len(name) + 1:].split("_")) for lib in libraries
                        if lib.startswith(name + "_") and lib[len(name) + 1].isdigit())
        assert len(ranges) > 1 and ranges[0][0] == 0 and ranges[-1][1] == n_y, name
        assert all(first[1] == second[0] for first, second in zip(ranges, ranges[1:])), name
    plain = build(structure_of(model, problem), model)
    _assert_same_functions(build(s, model), plain, *_point(plain, model, problem, seed=2))


def test_column_blocks_cover_the_columns_within_the_limit(monkeypatch):
    from gaitstudy.ocp import point_blocks
    monkeypatch.setattr(point_blocks, "MAX_COMPILED_INSTRUCTIONS", 40)
    y = ca.SX.sym("y", 7)
    expression = ca.vertcat(ca.sin(y[0] * y[1]) * ca.exp(ca.sum1(y)), ca.cos(ca.sum1(y ** 3)), y[6] ** 2)
    blocks = point_blocks.column_blocks("b", [y], lambda c: [ca.jacobian(expression, c)], y)
    ranges = [tuple(int(k) for k in b.name().split("_")[-2:]) for b in blocks]
    assert len(blocks) > 1 and ranges[0][0] == 0 and ranges[-1][1] == 7
    assert all(first[1] == second[0] for first, second in zip(ranges, ranges[1:]))
    assert all(b.n_instructions() <= 40 or stop - first == 1 for b, (first, stop) in zip(blocks, ranges))
    value = np.linspace(0.1, 0.7, 7)
    joined = np.hstack([ca.DM(b(value)).full() for b in blocks])
    whole = ca.Function("whole", [y], [ca.jacobian(expression, y)])
    np.testing.assert_allclose(joined, ca.DM(whole(value)).full(), rtol=1e-14)


def _assert_same_functions(built, reference, x, P, lam_f, lam_g):
    for name, args in (("nlp_grad_f", (x, P)), ("nlp_jac_g", (x, P)), ("nlp_hess_l", (x, P, lam_f, lam_g))):
        got = built.solver.get_function(name)(*args)
        want = reference.solver.get_function(name)(*args)
        for a, b in zip(got if isinstance(got, (list, tuple)) else [got], want if isinstance(want, (list, tuple)) else [want]):
            _assert_close(a, b, name)


def test_an_unwritable_cache_leaves_the_blocks_uncompiled_with_a_warning(tmp_path, monkeypatch):
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("")
    monkeypatch.setenv("GAITSTUDY_CACHE", str(blocker))
    problem, kind = CASES["backward_euler, tracking + effort"]
    model = _model(kind)
    compiled_problem = replace(problem, solver=SolverSettings(compile=True))
    with pytest.warns(UserWarning, match="virtual machine"):
        built = build(structure_of(model, compiled_problem), model)
    plain = build(structure_of(model, problem), model)
    _assert_same_functions(built, plain, *_point(plain, model, problem))


MULTICYCLE_CASES = {
    "torque-driven, 3 half cycles, shared feedback, noise on two joints": (
        GaitProblem(nodes=6, cycle="half", solver=VM,
                    weights={"tracking": 1.0, "effort": 0.001, "regularisation": 1e-4}),
        "torques", 3, ("hip_r", "knee_l"), "shared"),
    "muscle-driven, 2 full cycles, shared feedback": (
        GaitProblem(nodes=6, solver=VM, weights={"tracking": 1.0, "effort": 10.0}), "muscles", 2, ("ankle_r",),
        "shared"),
}


@pytest.mark.parametrize("case", list(MULTICYCLE_CASES))
def test_multicycle_derivatives_equal_the_ad_of_the_expanded_nlp(case):
    problem, kind, cycles, joints, feedback = MULTICYCLE_CASES[case]
    model = _model(kind)
    built = multicycle.build(multicycle.multicycle_structure(model, problem, cycles, joints, feedback), model)
    s, rng = built.structure, np.random.default_rng(4)
    guess = make_guess(model, replace(problem, nodes=s.nodes // cycles), "winter")
    scale = multicycle._scale(s)
    z = multicycle.tile(s, guess.X, guess.U, [guess.T] * 1, problem.speed_m_per_s, k=[2.0, 0.3])
    x = z / scale * (1 + 0.02 * rng.standard_normal(z.size))
    P = multicycle.parameter_vector(built, model, problem, rng.normal(size=(s.n_noise, s.nodes)))
    lam_f, lam_g = 0.7, rng.standard_normal(built.n_dynamics + built.n_path)
    xs, ps = ca.SX.sym("x", x.size), ca.SX.sym("P", P.size)
    fs, gs = built.nlp_function.expand()(scale * xs, ps)
    ls, lg = ca.SX.sym("lam_f"), ca.SX.sym("lam_g", gs.shape[0])
    reference = ca.Function("reference", [xs, ps, ls, lg], [
        ca.gradient(fs, xs), ca.jacobian(gs, xs), ca.triu(ca.hessian(ls * fs + ca.dot(lg, gs), xs)[0])])
    grad, jac, hess = reference(x, P, lam_f, lam_g)
    _assert_close(built.solver.get_function("nlp_grad_f")(x, P)[1], grad, "grad f")
    _assert_close(built.solver.get_function("nlp_jac_g")(x, P)[1], jac, "jac g")
    _assert_close(built.solver.get_function("nlp_hess_l")(x, P, lam_f, lam_g), hess, "Lagrangian Hessian")
