"""``gaitstudy bench model``: cost of the model's residual and of residual + Jacobians.

Figures (us): one Python call at a single state (includes ~50-100 us of Python-to-CasADi overhead);
per node of one call mapped over 60 nodes; and per evaluation inside CasADi (map over many copies, no
Python overhead, which is what an NLP solver pays).  Each for the CasADi virtual machine (SX) and the
compiled C library (codegen.compile_function).  The public MEX of this model reported 32 us for
residual + all Jacobians.

Rows of the 3D model (``model gait3d``, `gaitstudy.model.osim.gait3d.Gait3D`, able-bodied; x 250,
u 102, p 653), per point as the collocation core's point blocks (ocp.point_blocks.point_derivatives)
evaluate them: ``residual`` f(x, xdot, u, p) (250 rows); ``residual + Jacobians`` f, df/dx, df/dxdot,
df/du (Gait3D.jacobians); ``Hessian of mu'f`` d2(mu'f)/dy2 and its gradient, y = [x, xdot, u] (602).
Each with its SX instruction count, the cold compile time (empty codegen cache, gcc -O1, s) and the
single-call / in-CasADi times (us) of SX and compiled C.  A ``setup`` row: model build (Gait3D with
the path fits from their cache) and the path fits loaded from the cache vs fitted fresh (s).
"""

from __future__ import annotations

import time

import numpy as np

from ..model import Gait2D, default_parameters
from ..model.codegen import compile_function
from .timing import best_time_us, in_casadi_loop

NODES = 60
LOOP = 5000
LOOP_3D = 200


def _sample_state(model: Gait2D, n: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    x = np.zeros((model.nx, n))
    x[1] = rng.uniform(0.9, 0.97, n)
    x[2:9] = rng.uniform(-0.4, 0.4, (7, n))
    x[9:18] = rng.uniform(-1, 1, (9, n))
    x[18:34] = rng.uniform(0.8, 1.2, (16, n))
    x[34:50] = rng.uniform(0.05, 0.5, (16, n))
    xdot = rng.uniform(-1, 1, (model.nx, n))
    u = rng.uniform(0.05, 0.5, (model.nu, n))
    return x, xdot, u


def _sample_state_3d(model, n: int, seed: int = 0):
    """States near standing: q within +-0.2 rad of 0 (pelvis_ty 0.93 m), v, xdot in +-1, a, u in
    [0.05, 0.5], s = l_CE,opt x [0.8, 1.2]."""
    rng = np.random.default_rng(seed)
    P = model.param_layout.unpack(model.p0)
    x = np.zeros((model.nx, n))
    x[model.Q] = rng.uniform(-0.2, 0.2, (model.nq, n))
    x[model.coordinates.index("pelvis_ty")] = rng.uniform(0.92, 0.94, n)
    x[model.V] = rng.uniform(-1, 1, (model.nq, n))
    x[model.A] = rng.uniform(0.05, 0.5, (model.nm, n))
    x[model.S] = P["lceopt_m"][:, None] * rng.uniform(0.8, 1.2, (model.nm, n))
    xdot = rng.uniform(-1, 1, (model.nx, n))
    u = rng.uniform(0.05, 0.5, (model.nu, n))
    u[model.nm:] *= 10.0
    return x, xdot, u


def run_3d() -> list[dict]:
    """The 3D model's rows (module docstring)."""
    import tempfile
    from pathlib import Path

    import casadi as ca

    from ..model.osim import path_fits as pf
    from ..model.osim.gait3d import HAMNER_PATH, Gait3D
    from ..model.osim.modifications import fit_settings

    start = time.perf_counter()
    fits = pf.load_or_fit(HAMNER_PATH, fit_settings())  # creates the cache entry if missing
    start = time.perf_counter()
    fits = pf.load_or_fit(HAMNER_PATH, fit_settings())
    fits_cached_s = time.perf_counter() - start
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        pf.load_or_fit(HAMNER_PATH, fit_settings(), cache=tmp)
        fits_fresh_s = time.perf_counter() - start
    start = time.perf_counter()
    model = Gait3D(fits=fits)
    build_s = time.perf_counter() - start
    rows = [{"function": "gait3d setup", "backend": "", "model build s": build_s,
             "path fits cached s": fits_cached_s, "path fits fresh s": fits_fresh_s}]
    x, xdot, u = _sample_state_3d(model, NODES)
    p = model.p0
    mu = np.random.default_rng(1).uniform(-1, 1, model.nx)
    start = time.perf_counter()
    xs, xds, us = ca.SX.sym("x", model.nx), ca.SX.sym("xdot", model.nx), ca.SX.sym("u", model.nu)
    ps, mus = ca.SX.sym("p", model.np), ca.SX.sym("mu", model.nx)
    h, g = ca.hessian(ca.dot(mus, model.dynamics(xs, xds, us, ps)), ca.vertcat(xs, xds, us))
    hessian = ca.Function("gait3d_hessian", [xs, xds, us, ps, mus], [h, g], ["x", "xdot", "u", "p", "mu"],
                          ["hess", "grad"])
    hessian_build_s = time.perf_counter() - start
    cases = (("gait3d residual", model.dynamics, (), None), ("gait3d residual + Jacobians", model.jacobians, (), None),
             ("gait3d Hessian of mu'f", hessian, (mu,), hessian_build_s))
    for label, function, extra, symbolic_s in cases:
        with tempfile.TemporaryDirectory() as tmp:  # cold: an empty codegen cache
            start = time.perf_counter()
            compiled = compile_function(function, cache=Path(tmp))
            compile_s = time.perf_counter() - start
            for backend, f in (("SX virtual machine", function), ("compiled C", compiled)):
                loop = in_casadi_loop(f, LOOP_3D)
                row = {"function": label, "backend": backend,
                       "SX instructions": function.n_instructions() if backend != "compiled C" else None,
                       "single call us": best_time_us(lambda: f(x[:, 0], xdot[:, 0], u[:, 0], p, *extra),
                                                      repeats=3, number=20),
                       "per evaluation in CasADi us": best_time_us(
                           lambda: loop(x[:, 0], xdot[:, 0], u[:, 0], p, *extra), repeats=3, number=1) / LOOP_3D,
                       "compile s": compile_s if backend == "compiled C" else None}
                if symbolic_s is not None and backend != "compiled C":
                    row["symbolic build s"] = symbolic_s
                rows.append(row)
    return rows


def run() -> list[dict]:
    return run_planar() + run_3d()


def run_planar() -> list[dict]:
    model = Gait2D(default_parameters())
    x, xdot, u = _sample_state(model, NODES)
    p = model.p0
    rows = []
    for label, function in (("residual", model.dynamics), ("residual + Jacobians", model.jacobians)):
        start = time.perf_counter()
        compiled = compile_function(function)
        build_s = time.perf_counter() - start
        for backend, f in (("SX virtual machine", function), ("compiled C", compiled)):
            mapped = f.map(NODES)
            loop = in_casadi_loop(f, LOOP)
            rows.append({
                "function": label,
                "backend": backend,
                "single call us": best_time_us(lambda: f(x[:, 0], xdot[:, 0], u[:, 0], p), number=500),
                "per node, map 60 us": best_time_us(lambda: mapped(x, xdot, u, p), number=100) / NODES,
                "per evaluation in CasADi us": best_time_us(
                    lambda: loop(x[:, 0], xdot[:, 0], u[:, 0], p), repeats=3, number=2) / LOOP,
                "compile s": build_s if backend == "compiled C" else 0.0,
            })
    return rows
