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

import subprocess
import warnings
from concurrent.futures import ThreadPoolExecutor

import casadi as ca

from ..model.codegen import compile_function

# Blocks larger than this (SX instructions) stay in the virtual machine: gcc's memory grows faster
# than the source.  Measured: the planar blocks have 2.5k-39k instructions (compiled in seconds); the
# 3D model's point Jacobian, 560k instructions (14.9 MB of C), took more than 23 GB in gcc -O1 and
# -O0 alike before it was stopped; its Hessian has 1.04M.  Its value blocks (18k-52k) compile.
MAX_COMPILED_INSTRUCTIONS = 100_000


def point_derivatives(point: ca.Function, compile: bool) -> dict[str, ca.Function]:
    """From ``point(y, p) -> (F, Q)``: ``value(y, p) -> (F, Q)``, ``value_q(y, p) -> Q``,
    ``jacobian(y, p) -> (dF/dy, dQ/dy)``, ``vjp_q(y, p, mu_Q) -> (dQ/dy)' mu_Q`` and
    ``hessian(y, p, mu_F, mu_Q) -> (d2 w/dy2, dw/dy, dQ/dy)`` with w = mu_F' F + mu_Q' Q (SX; C with
    ``compile`` for blocks of at most MAX_COMPILED_INSTRUCTIONS, unless the cache cannot be written
    or the compiler fails: then SX, with a warning)."""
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
    small = [k for k, f in functions.items() if f.n_instructions() <= MAX_COMPILED_INSTRUCTIONS]
    if not compile or not small:
        return functions
    try:  # gcc runs in parallel: the Hessian's 4-5 s beside the other four (measured: 6.2 -> 4.7 s)
        with ThreadPoolExecutor(max_workers=len(small)) as pool:
            return {**functions, **dict(zip(small, pool.map(compile_function, [functions[k] for k in small])))}
    except (OSError, subprocess.CalledProcessError) as exc:  # no writable cache, or the compiler failed
        warnings.warn(f"point blocks not compiled ({exc}); they run in CasADi's virtual machine")
        return functions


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
