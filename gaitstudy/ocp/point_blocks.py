"""The NLP's derivatives assembled from per-point derivative blocks (chain rule), instead of the AD of
the whole expanded NLP.

The gait NLP is cheap except at its collocation points.  On IPOPT's variables x and parameters P:

  y_i = Y_i(x, P)            the inputs of point i (state, state derivative, control), cheap
  (F_i, Q_i) = point(y_i, p) the model at point i (p: the model block of P), the expensive part
  f = ell_f(x, P, Q),  g = ell_g(x, P, F, Q)     the objective and the constraints, cheap

so with B = blockdiag(dQ_i/dy_i) dY/dx and the Lagrangian ell = lam_f f + lam_g' g:

  grad f   = df/dx + (dY/dx)' [ (dQ_i/dy_i)' df/dQ_i ]_i
  jac g    = dg/dx + dg/dF blockdiag(dF_i/dy_i) dY/dx + dg/dQ blockdiag(dQ_i/dy_i) dY/dx
  hess ell = ell_xx + ell_xQ B + (ell_xQ B)' + B' ell_QQ B
             + (dY/dx)' blockdiag(d2(mu_i' (F_i, Q_i))/dy_i2) dY/dx + sum_j nu_j d2Y_j/dx2

with mu_i = d ell/d(F_i, Q_i) and nu_i = (d(F_i, Q_i)/dy_i)' mu_i.  ell is linear in F (the residual
rows only scale it), so ell_xF, ell_FF and ell_FQ vanish.  The point Functions
(:func:`point_derivatives`) are built once for one point and mapped over the points; with ``compile``
they are C, compiled once per machine (``model.codegen``: cached by source).  Measured at 60 points
(exact Hessian, one core): the NLP's build 3.5-3.8 s -> 0.4 s; a Hessian call 7.3 ms before, 8.4 ms
from the blocks in the virtual machine, 2.7 ms compiled; a Jacobian call 3.3, 3.4 and 1.3 ms.
"""

from __future__ import annotations

import os
import subprocess
import warnings
from concurrent.futures import ThreadPoolExecutor

import casadi as ca

from ..model.codegen import compile_function

# Blocks larger than this (SX instructions) are compiled in column blocks of at most this size: gcc's
# time and memory grow faster than the source.  Measured (gcc -O1, one core): 92k instructions 8 s and
# 0.43 GB; 195k 23 s and 0.75 GB; 284k 73 s and 4.3 GB; the 3D model's whole point Jacobian (560k,
# 14.9 MB of C) more than 23 GB, stopped.  The planar blocks have 2.5k-39k and compile whole.
MAX_COMPILED_INSTRUCTIONS = 200_000


def point_derivatives(point: ca.Function, compile: bool) -> dict[str, ca.Function]:
    """From ``point(y, p) -> (F, Q)``: ``value(y, p) -> (F, Q)``, ``value_q(y, p) -> Q``,
    ``jacobian(y, p) -> (dF/dy, dQ/dy)``, ``vjp_q(y, p, mu_Q) -> (dQ/dy)' mu_Q`` and
    ``hessian(y, p, mu_F, mu_Q) -> (d2 w/dy2, dw/dy, dQ/dy)`` with w = mu_F' F + mu_Q' Q (SX; with
    ``compile``, C: a block of more than MAX_COMPILED_INSTRUCTIONS as the horzcat of column blocks
    (:func:`column_blocks`); SX, with a warning, when the cache cannot be written or the compiler
    fails)."""
    y, p = ca.SX.sym("y", point.size1_in(0)), ca.SX.sym("p", point.size1_in(1))
    F, Q = point(y, p)
    mu_f, mu_q = ca.SX.sym("mu_F", F.shape[0]), ca.SX.sym("mu_Q", Q.shape[0])
    weighted_h, weighted_g = ca.hessian(ca.dot(mu_f, F) + ca.dot(mu_q, Q), y)
    functions = {
        "value": ca.Function("point_value", [y, p], [F, Q]),
        "value_q": ca.Function("point_value_q", [y, p], [Q]),
        "jacobian": ca.Function("point_jacobian", [y, p], [ca.jacobian(F, y), ca.jacobian(Q, y)]),
        "vjp_q": ca.Function("point_vjp_q", [y, p, mu_q], [ca.gradient(ca.dot(mu_q, Q), y)]),
        "hessian": ca.Function("point_hessian", [y, p, mu_f, mu_q],
                               [weighted_h, weighted_g, ca.jacobian(Q, y)]),
    }
    if not compile:
        return functions
    pieces = {k: [f] for k, f in functions.items()}
    if functions["jacobian"].n_instructions() > MAX_COMPILED_INSTRUCTIONS:
        pieces["jacobian"] = column_blocks("point_jacobian", [y, p],
                                           lambda c: [ca.jacobian(F, c), ca.jacobian(Q, c)], y)
    if functions["hessian"].n_instructions() > MAX_COMPILED_INSTRUCTIONS:
        inputs = [y, p, mu_f, mu_q]
        pieces["hessian"] = [ca.Function("point_hessian_gradients", inputs, [weighted_g, ca.jacobian(Q, y)]),
                             *column_blocks("point_hessian", inputs, lambda c: [ca.jacobian(weighted_g, c)], y)]
    try:
        compiled = _compile_all([f for fs in pieces.values() for f in fs])
    except (OSError, subprocess.CalledProcessError) as exc:  # no writable cache, or the compiler failed
        warnings.warn(f"point blocks not compiled ({exc}); they run in CasADi's virtual machine")
        return functions
    out = {k: compiled[fs[0].name()] for k, fs in pieces.items() if len(fs) == 1}
    if "jacobian" not in out:
        out["jacobian"] = _horzcat("point_jacobian", [compiled[f.name()] for f in pieces["jacobian"]], 2)
    if "hessian" not in out:  # (d2 w/dy2 from its columns, then dw/dy and dQ/dy)
        gradients, *columns = (compiled[f.name()] for f in pieces["hessian"])
        hessian = _horzcat("point_hessian_columns", columns, 1)
        mx = [ca.MX.sym(n, gradients.sparsity_in(i)) for i, n in enumerate(gradients.name_in())]
        out["hessian"] = ca.Function("point_hessian", mx, [hessian(*mx), *gradients(*mx)])
    return out


def column_blocks(name: str, inputs: list, outputs_of, y: ca.SX,
                  columns: range | None = None) -> list[ca.Function]:
    """Functions ``<name>_<first>_<stop>(inputs) -> outputs_of(y[first:stop])`` for contiguous column
    ranges covering ``columns`` (all of y by default), each of at most MAX_COMPILED_INSTRUCTIONS
    instructions (or a single column), found by halving a range that is larger."""
    columns = columns if columns is not None else range(y.shape[0])
    function = ca.Function(f"{name}_{columns.start}_{columns.stop}", inputs,
                           outputs_of(y[columns.start:columns.stop]))
    if function.n_instructions() <= MAX_COMPILED_INSTRUCTIONS or len(columns) == 1:
        return [function]
    middle = columns.start + len(columns) // 2
    return (column_blocks(name, inputs, outputs_of, y, range(columns.start, middle))
            + column_blocks(name, inputs, outputs_of, y, range(middle, columns.stop)))


def _compile_all(functions: list[ca.Function]) -> dict[str, ca.Function]:
    """Compiled equivalents by name; gcc runs on as many threads as there are cores (measured on the
    planar blocks, 2 cores: 6.2 -> 4.7 s beside one at a time)."""
    with ThreadPoolExecutor(max_workers=min(len(functions), os.cpu_count() or 1)) as pool:
        return {f.name(): compiled for f, compiled in zip(functions, pool.map(compile_function, functions))}


def _horzcat(name: str, blocks: list[ca.Function], n_out: int) -> ca.Function:
    """One Function whose outputs are the horzcat of the blocks' outputs (same inputs)."""
    mx = [ca.MX.sym(n, blocks[0].sparsity_in(i)) for i, n in enumerate(blocks[0].name_in())]
    calls = [block(*mx) for block in blocks]
    calls = [c if isinstance(c, (list, tuple)) else [c] for c in calls]
    return ca.Function(name, mx, [ca.horzcat(*[c[k] for c in calls]) for k in range(n_out)])


def ipopt_solver(name: str, ell: ca.Function, point: ca.Function, nodes: int, model_slice: slice,
                 settings) -> ca.Function:
    """IPOPT (``nlpsol`` on x and p = P) with the derivatives of :func:`nlp_functions`; ``settings``: the
    problem's SolverSettings (its ``compile`` compiles the point blocks)."""
    functions = nlp_functions(ell, point, nodes, model_slice, settings.compile)
    x, P = ca.MX.sym("x", ell.size1_in(0)), ca.MX.sym("p", ell.size1_in(1))
    # No multipliers of P: their gradient would need derivatives of the compiled point blocks.
    options = {**settings.ipopt_options(), "calc_lam_p": False, "no_nlp_grad": True,
               **{k: functions[k] for k in ("grad_f", "jac_g", "hess_lag")}}
    return ca.nlpsol(name, "ipopt", {"x": x, "p": P, "f": functions["f"](x, P), "g": functions["g"](x, P)}, options)


def at_points(function: ca.Function, point: ca.Function, z, P, inputs, p_model) -> list:
    """The outputs of ``function(z, P, F, Q)`` with F and Q the point values at ``inputs`` (n_y x nodes,
    symbolic in z and P): the transcription evaluated on the model (its terms, say)."""
    return function.call([z, P, *point.map(inputs.shape[1])(inputs, p_model)])


def _block_diagonal(mapped, block_columns: int):
    """blockdiag of the blocks of a mapped Function's output (its horzcat over the points)."""
    return ca.diagcat(*ca.horzsplit(mapped, block_columns))


def nlp_functions(ell: ca.Function, point: ca.Function, nodes: int, model_slice: slice,
                  compile: bool = False) -> dict[str, ca.Function]:
    """The NLP functions IPOPT calls, from ``ell(x, P, F, Q) -> (f, g, Y)`` (F: n_F x nodes, Q: n_Q x
    nodes, Y: n_y x nodes, the point inputs) and ``point(y, p) -> (F, Q)`` (module docstring):
    ``f(x, p)``, ``g(x, p)``, ``grad_f(x, p) -> (f, grad_f_x)``, ``jac_g(x, p) -> (g, jac_g_x)`` and
    ``hess_lag(x, p, lam_f, lam_g) -> triu_hess_gamma_x_x``, with p = P."""
    n = nodes
    blocks = point_derivatives(point, compile)
    n_f, n_q = point.size1_out(0), point.size1_out(1)
    ell = ell.expand()
    xs, ps = ca.SX.sym("x", ell.size1_in(0)), ca.SX.sym("P", ell.size1_in(1))
    fs, qs = ca.SX.sym("F", n_f * n), ca.SX.sym("Q", n_q * n)
    f, g, Y = ell(xs, ps, ca.reshape(fs, n_f, n), ca.reshape(qs, n_q, n))
    Y = ca.vec(Y)
    if ca.depends_on(ca.jacobian(g, fs), fs) or ca.depends_on(f, fs):
        raise ValueError("nlp_functions: the constraints must be linear in F and the objective free of F")
    lam_f, lam_g, nu = ca.SX.sym("lam_f"), ca.SX.sym("lam_g", g.shape[0]), ca.SX.sym("nu", Y.shape[0])
    lagrangian = lam_f * f + ca.dot(lam_g, g)
    hess_xq, grad_xq = ca.hessian(lagrangian, ca.vertcat(xs, qs))
    n_vars = xs.shape[0]
    parts = {
        "f": ca.Function("f_parts", [xs, ps, qs], [f, ca.jacobian(f, xs), ca.jacobian(f, qs)]),
        "g": ca.Function("g_parts", [xs, ps, fs, qs],
                         [g, ca.jacobian(g, xs), ca.jacobian(g, fs), ca.jacobian(g, qs)]),
        "lagrangian": ca.Function("lagrangian_parts", [xs, ps, qs, lam_f, lam_g],
                                  [hess_xq[:n_vars, :n_vars], hess_xq[:n_vars, n_vars:], hess_xq[n_vars:, n_vars:],
                                   ca.gradient(lagrangian, fs), grad_xq[n_vars:]]),
        "inputs": ca.Function("point_inputs", [xs, ps], [Y, ca.jacobian(Y, xs)]),
        "inputs_hessian": ca.Function("point_inputs_hessian", [xs, ps, nu], [ca.hessian(ca.dot(nu, Y), xs)[0]]),
    }

    x, P = ca.MX.sym("x", n_vars), ca.MX.sym("p", ps.shape[0])
    lf, lg = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", g.shape[0])
    p_model = P[model_slice]
    y_vec, dY = parts["inputs"](x, P)
    y = ca.reshape(y_vec, -1, n)
    F, Q = (ca.vec(v) for v in blocks["value"].map(n)(y, p_model))
    Q_only = ca.vec(blocks["value_q"].map(n)(y, p_model))

    def chained(jacobian):
        return ca.mtimes(_block_diagonal(jacobian, y.shape[0]), dY)

    f_val, df_dx, df_dq = parts["f"](x, P, Q_only)
    gradient = df_dx.T + ca.mtimes(dY.T, ca.vec(blocks["vjp_q"].map(n)(y, p_model, ca.reshape(df_dq.T, n_q, n))))
    g_val, dg_dx, dg_df, dg_dq = parts["g"](x, P, F, Q)
    jac_f, jac_q = blocks["jacobian"].map(n)(y, p_model)
    jacobian = dg_dx + ca.mtimes(dg_df, chained(jac_f)) + ca.mtimes(dg_dq, chained(jac_q))
    h_xx, h_xq, h_qq, mu_f, mu_q = parts["lagrangian"](x, P, Q_only, lf, lg)
    point_hessians, nu_val, point_jac_q = blocks["hessian"].map(n)(
        y, p_model, ca.reshape(mu_f, n_f, n), ca.reshape(mu_q, n_q, n))
    B = chained(point_jac_q)
    cross = ca.mtimes(h_xq, B)
    hessian = (h_xx + cross + cross.T + ca.mtimes(B.T, ca.mtimes(h_qq, B))
               + ca.mtimes(dY.T, ca.mtimes(_block_diagonal(point_hessians, y.shape[0]), dY))
               + parts["inputs_hessian"](x, P, ca.vec(nu_val)))
    return {
        "f": ca.Function("nlp_f", [x, P], [f_val], ["x", "p"], ["f"]),
        "g": ca.Function("nlp_g", [x, P], [g_val], ["x", "p"], ["g"]),
        "grad_f": ca.Function("nlp_grad_f", [x, P], [f_val, gradient], ["x", "p"], ["f", "grad_f_x"]),
        "jac_g": ca.Function("nlp_jac_g", [x, P], [g_val, jacobian], ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function("nlp_hess_l", [x, P, lf, lg], [ca.triu(hessian)],
                                ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"]),
    }
