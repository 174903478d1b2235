"""Gait over N_s consecutive cycles in a noisy environment (dissertation sections 6.5-6.6).

One trajectory of C = N_s simulated intervals (half cycles with left/right symmetry, or full cycles),
n collocation points each (backward Euler), driven by one open-loop control profile that every
interval repeats (mirrored left/right in the odd half cycles, so the legs alternate) plus shared
feedback, under one realisation of joint-torque noise.  Because the open loop is shared, it cannot
cancel the noise of every interval: only the feedback can react to it (the text's stochastic method:
a long walk is the sample of the noise).  C = 1 without noise is the periodic gait of
:mod:`gaitstudy.ocp.nlp` (same objective and residuals, tests/stochastic/test_multicycle_gait.py).

Decision vector z = [ vec(X) (n_x, C n) | vec(U0) (n_u, n) | T (C) | k (n_k) ]
  X: node i of interval c in column c n + i; T_c the full-cycle duration of interval c (the interval
  is T_c or T_c / 2, step h_c = interval_c / n); k = [Kp, Kd] (n_k = 2) or empty (feedback 'none').
Controls (eq 6.29), at node i of interval c:
  u = u0_c(i) + Kp A theta + Kd A omega,  u0_c = mirror^c(u0) (half cycles) or u0 (full cycles)
  theta, omega the six joint angles and velocities (q[3:9], qdot[3:9]); A (n_u, 6) is the identity for
  the torque-driven model (each joint torque fed back from its own joint), and for muscles
  A_mj = -d_mj / Lceopt_m (d the moment arms, m): A theta is the muscle-tendon length change in
  optimal fibre lengths, so one Kp > 0 is a stretch reflex for every muscle (the text: "feedback from
  the joint angles and velocities", "the position and derivative gain were the same for each muscle");
  A rows of muscles a prosthesis removes are zero.
Noise (eq 6.28 + noise): e (n_w, C n), N m, added to the joint moments of ``noise_joints`` at every
  node: the equation-of-motion rows of those joints read M qdd + ... - Q - e = 0.
Dynamics at every node: f(x_i, (x_i - x_prev) / h, u_i, p) - B e_i = 0 (rows scaled as in nlp.py),
  x_prev from ``stochastic.multi_cycle_previous``: the preceding node, across interval boundaries
  the last node of the previous interval, and before node 0 the last node mapped back through S^C,
  S(x) = mirror(x) + [d, 0 ...] for half cycles (mirror^C: the mirror only when C is odd), x + [d, 0 ...]
  for full cycles, d = speed * sum_c interval_c (eq 6.32).
Objective (eq 6.30, 6.33; the terms of objectives.py over the whole series, time-weighted):
  tracking   [ sum_c h_c sum_i sum_k z_kci^2 / sum_c interval_c + ((mean_c T_c - T_m) / sd_T)^2 ] / (K + 1)
             (Winter's data at each node's cycle phase c f + i f / n, f = interval fraction)
  effort     sum_c h_c sum_i |u_ci|^2 / n_u / sum_c interval_c   (u without the noise)
  regularisation  n / (n_x + n_u) / C * sum over the series of |x_next - x|^2 + |u_next - u|^2
             (without hip x; the last node's successor is S^C of the first)
  Eq 6.30's duration term reads (T_tot - N_s T_m)^2 / sd_T^2; its weight would grow as N_s^2 while the
  tracking is averaged, so that the convergence analysis over N_s compared different problems.  The
  mean cycle duration is used instead (equal for N_s = 1).
Muscle excitations: the total u of the muscles present is held in [0, 1] by path constraints, and
their open loop u0 only within [-1, 2] (removed muscles: u0 = u = 0).  Bounding u0 to [0, 1] as well
duplicates the path constraint wherever the feedback is zero (without noise, gains 0): IPOPT then
left the repeated optimum of a C = 2 series (0.1486) for worse points (0.159-0.168).

NLP parameters P = [ model p | speed | weights | track_mean, track_sd (10 C n) | duration mean, sd |
noise (n_w C n) ], so one built solver serves every amplitude, seed and subject of a structure.
"""

from __future__ import annotations

import hashlib
import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .. import interrupt
from ..model import layout
from ..model.gait2d import Gait2D
from ..model.parameter_vector import ParameterLayout
from . import objectives, point_blocks
from .built_cache import BuiltCache
from .nlp import NOMINAL_CYCLE_S, point_bounds, residual_row_scale, variable_scale
from .problem import GaitProblem
from .stochastic import multi_cycle_previous
from .structure import NLPStructure, canonical_json, model_part, structure_of
from .tracking import TRACKED, winter_data
from .transcription import cycle_fraction, point_phases

FEEDBACK = ("shared", "none")
MULTICYCLE_TERMS = ("tracking", "effort", "regularisation")
HIP_X = layout.COORDINATES.index("hip_x")  # the planar model's forward coordinate
NOISE_ROW0 = layout.NQ + 3  # equation-of-motion row of the first joint (hip_r)
OPEN_LOOP_RANGE = (-1.0, 2.0)  # bounds of a muscle's open-loop u0 (the total u has the path constraints)


@dataclass(frozen=True)
class MultiCycleStructure:
    """What fixes the built NLP: the single-interval gait structure (model part, nodes, cycle,
    terms, solver), the number of intervals, the joints noise enters, the feedback."""

    gait: NLPStructure
    cycles: int
    noise_joints: tuple
    feedback: str

    @property
    def digest(self) -> str:
        return hashlib.sha256(canonical_json(self).encode()).hexdigest()

    @property
    def nodes(self) -> int:
        """Points of the whole series (C n)."""
        return self.cycles * self.gait.nodes

    @property
    def n_gains(self) -> int:
        return 2 if self.feedback == "shared" else 0

    @property
    def half(self) -> bool:
        return self.gait.cycle == "half"

    @property
    def n_noise(self) -> int:
        return len(self.noise_joints)


def multicycle_structure(model: Gait2D, problem: GaitProblem, cycles: int, noise_joints, feedback: str
                         ) -> MultiCycleStructure:
    """The structure of a noisy multi-cycle gait (ValueError for what the transcription lacks)."""
    if problem.scheme != "backward_euler":
        raise ValueError("the multi-cycle gait is transcribed by backward Euler only (section 6.5)")
    if problem.upper_bounds or not set(problem.terms) <= set(MULTICYCLE_TERMS):
        raise ValueError(f"the multi-cycle gait takes the weighted terms {MULTICYCLE_TERMS} only")
    if problem.effort_of != "excitations":
        raise ValueError("the multi-cycle gait squares the controls u (effort_of: excitations)")
    if feedback not in FEEDBACK or cycles < 1:
        raise ValueError(f"feedback must be one of {FEEDBACK} and cycles >= 1")
    unknown = [j for j in noise_joints if j not in layout.JOINTS]
    if unknown:
        raise ValueError(f"noise joints {unknown} are not among {layout.JOINTS}")
    return MultiCycleStructure(structure_of(model, problem), int(cycles), tuple(noise_joints), feedback)


# ------------------------------------------------------------------------------ layouts
def parameter_layout(s: MultiCycleStructure) -> ParameterLayout:
    k = len(TRACKED) * s.nodes
    return ParameterLayout((("model", s.gait.np), ("speed", 1), ("weights", len(s.gait.weighted)),
                            ("track_mean", k), ("track_sd", k), ("duration_mean", 1), ("duration_sd", 1),
                            ("noise", s.n_noise * s.nodes)))


@dataclass(frozen=True)
class MultiCycleLayout:
    """Slices of z (module docstring)."""

    nx: int
    nu: int
    nodes: int
    cycles: int
    n_gains: int

    @property
    def slices(self) -> dict[str, slice]:
        sx, su = self.nx * self.cycles * self.nodes, self.nu * self.nodes
        return {"X": slice(0, sx), "U0": slice(sx, sx + su), "T": slice(sx + su, sx + su + self.cycles),
                "k": slice(sx + su + self.cycles, sx + su + self.cycles + self.n_gains)}

    @property
    def size(self) -> int:
        return self.slices["k"].stop

    def unpack(self, z):
        """(X (n_x, C n), U0 (n_u, n), T (C), k) from z (numpy or CasADi)."""
        s = self.slices
        if isinstance(z, np.ndarray):
            return (z[s["X"]].reshape((self.nx, -1), order="F"), z[s["U0"]].reshape((self.nu, -1), order="F"),
                    z[s["T"]], z[s["k"]])
        return (ca.reshape(z[s["X"]], self.nx, self.cycles * self.nodes), ca.reshape(z[s["U0"]], self.nu, self.nodes),
                z[s["T"]], z[s["k"]])

    def pack(self, X, U0, T, k) -> np.ndarray:
        return np.concatenate([np.asarray(X, float).ravel(order="F"), np.asarray(U0, float).ravel(order="F"),
                               np.asarray(T, float).ravel(), np.asarray(k, float).ravel()])


def decision_layout(s: MultiCycleStructure) -> MultiCycleLayout:
    return MultiCycleLayout(s.gait.nx, s.gait.nu, s.gait.nodes, s.cycles, s.n_gains)


# ------------------------------------------------------------------------------ the symbolic series
def _feedback_matrix(s: MultiCycleStructure, model: Gait2D, p):
    """A (n_u, 6) of the module docstring (symbolic in p for muscles)."""
    if not s.gait.muscle_driven:
        return ca.DM.eye(layout.NJ)
    blocks = model.param_layout.unpack(p)
    present = ca.DM(model.control_bounds()[1])
    columns = []
    for side in layout.SIDES:
        leg = np.zeros(layout.NM)
        leg[layout.side_slice(side)] = 1.0
        for joint in ("hip", "knee", "ankle"):
            columns.append(-blocks[f"arm_{joint}_m"] * ca.DM(leg) * present / blocks["lceopt_m"])
    return ca.horzcat(*columns)


def open_loop_series(s: MultiCycleStructure, U0):
    """u0 at every point of the series (n_u, C n): mirrored in the odd half cycles."""
    perm = layout.mirror_permutation(s.gait.muscle_driven)["u"].tolist()
    blocks = [U0[perm, :] if s.half and c % 2 else U0 for c in range(s.cycles)]
    return ca.horzcat(*blocks)


def total_controls(s: MultiCycleStructure, model: Gait2D, X, U0, k, p):
    """u = u0_c + Kp A theta + Kd A omega at every point (n_u, C n)."""
    u = open_loop_series(s, U0)
    if s.n_gains:
        A = _feedback_matrix(s, model, p)
        u = u + k[0] * ca.mtimes(A, X[3:layout.NQ, :]) + k[1] * ca.mtimes(A, X[layout.NQ + 3:2 * layout.NQ, :])
    return u


def _present_muscles(model: Gait2D) -> list[int]:
    """Indices of the muscles a prosthesis has not removed (excitation upper bound 1)."""
    return np.flatnonzero(model.control_bounds()[1] > 0).tolist()


def _closure_permutation(s: MultiCycleStructure, part: str = "x"):
    """The permutation of S^C on the states ('x') or controls ('u'): the mirror when C is an odd
    number of half cycles, else None."""
    return layout.mirror_permutation(s.gait.muscle_driven)[part] if s.half and s.cycles % 2 else None


def _closure(s: MultiCycleStructure, x, distance):
    """S^C(x): the state one series later (permuted, moved forward by ``distance`` m)."""
    perm = _closure_permutation(s)
    x = x if perm is None else x[perm.tolist()]
    shift = np.zeros((x.shape[0], 1))
    shift[HIP_X] = 1.0
    return x + distance * shift


def tracking_phases(s: MultiCycleStructure) -> np.ndarray:
    """Gait-cycle phase of every point of the series (C n)."""
    frac = cycle_fraction(s.gait.cycle)
    base = point_phases(s.gait.nodes, "backward_euler", s.gait.cycle)
    return np.concatenate([c * frac + base for c in range(s.cycles)])


@dataclass(frozen=True)
class BuiltMultiCycle:
    """IPOPT on z / scale, and Functions nlp(z, P) -> (f, g), terms(z, P), signals(z, P); holds no
    model and no problem."""

    structure: MultiCycleStructure
    solver: ca.Function
    nlp_function: ca.Function
    term_function: ca.Function
    signal_function: ca.Function
    n_dynamics: int
    n_path: int
    setup_s: float

    @property
    def decision(self) -> MultiCycleLayout:
        return decision_layout(self.structure)

    @property
    def params(self) -> ParameterLayout:
        return parameter_layout(self.structure)


def _scale(s: MultiCycleStructure) -> np.ndarray:
    """IPOPT's variable scale: nlp.variable_scale's state scale at every point, 1 elsewhere."""
    single = variable_scale(s.gait)[:s.gait.nx]
    d = decision_layout(s)
    return d.pack(np.tile(single[:, None], s.nodes), np.ones((s.gait.nu, s.gait.nodes)), np.ones(s.cycles),
                  np.ones(s.n_gains))


def build(s: MultiCycleStructure, model: Gait2D) -> BuiltMultiCycle:
    """Build the NLP of ``s`` (``model`` lends its Functions; checked against the structure).  IPOPT's
    derivatives come from per-point blocks (``point_blocks``; C with ``solver.compile``)."""
    if model_part(model) != s.gait.model_part:
        raise ValueError("build: the model does not have the structure's model part")
    start = time.perf_counter()
    decision, params = decision_layout(s), parameter_layout(s)
    point = _point_function(s, model)
    x, P = ca.MX.sym("x", decision.size), ca.MX.sym("P", params.size)
    F, Q = ca.MX.sym("F", point.size1_out(0), s.nodes), ca.MX.sym("Q", point.size1_out(1), s.nodes)
    objective, g, inputs, _ = _transcribe(s, model, _scale(s) * x, P, F, Q)  # IPOPT works on z / scale
    ell = ca.Function("ell", [x, P, F, Q], [objective, g, inputs])
    solver = point_blocks.ipopt_solver("multicycle", ell, point, s.nodes, params.slices()["model"], s.gait.solver)

    z = ca.MX.sym("z", decision.size)
    par = params.unpack(P)
    objective, g, inputs, terms = _transcribe(s, model, z, P, F, Q)
    names = list(terms)
    on_points = ca.Function("on_points", [z, P, F, Q], [objective, g] + [terms[t] for t in names])
    objective, g, *term_values = point_blocks.at_points(on_points, point, z, P, inputs, par["model"])
    term_function = ca.Function("terms", [z, P], term_values, ["z", "P"], names)
    nx, nu = s.gait.nx, s.gait.nu
    X, Xdot, U = inputs[:nx, :], inputs[nx:2 * nx, :], inputs[2 * nx:2 * nx + nu, :]
    outputs = model.outputs.map(s.nodes)(X, Xdot, U, par["model"])
    wanted = ("joint_moments", "grf_bw", "contact_positions") + (("activations",) if s.gait.muscle_driven else ())
    signal_function = ca.Function(
        "signals", [z, P],
        [X[3:layout.NQ, :], X[layout.NQ + 3:2 * layout.NQ, :], U] +
        [outputs[model.output_names.index(w)] for w in wanted],
        ["z", "P"], ["joint_angles", "joint_velocities", "controls", *wanted])
    nlp_function = ca.Function("nlp", [z, P], [objective, g], ["z", "P"], ["f", "g"])
    n_path = len(_present_muscles(model)) * s.nodes if s.gait.muscle_driven else 0
    return BuiltMultiCycle(s, solver, nlp_function, term_function, signal_function, s.gait.nx * s.nodes, n_path,
                           time.perf_counter() - start)


def _point_function(s: MultiCycleStructure, model: Gait2D) -> ca.Function:
    """(y, p) -> (F, Q) at one point, y = [x; xdot; u; e]: the residual f(x, xdot, u, p) - B e with the
    noise e (N m) on the equation-of-motion rows of ``noise_joints`` (unscaled), and Q = GRF (BW)."""
    g_s = s.gait
    y, p = ca.SX.sym("y", 2 * g_s.nx + g_s.nu + s.n_noise), ca.SX.sym("p", g_s.np)
    x, xd, u, e = y[:g_s.nx], y[g_s.nx:2 * g_s.nx], y[2 * g_s.nx:2 * g_s.nx + g_s.nu], y[2 * g_s.nx + g_s.nu:]
    rows = np.zeros((g_s.nx, s.n_noise))
    for j, joint in enumerate(s.noise_joints):
        rows[NOISE_ROW0 + layout.JOINTS.index(joint), j] = 1.0
    residual = model.dynamics(x, xd, u, p) - ca.mtimes(ca.DM(rows), e)
    return ca.Function("point", [y, p], [residual, model.outputs(x=x, xdot=xd, u=u, p=p)["grf_bw"]])


def _transcribe(s: MultiCycleStructure, model: Gait2D, z, P, F, Q):
    """(objective, g, point inputs, terms) of the series at ``z``, given the point outputs F (residuals,
    unscaled) and Q (GRF) at every point (``_point_function``); the point inputs are [x; xdot; u; e]
    per point (one column each)."""
    g_s, n, C = s.gait, s.gait.nodes, s.cycles
    par = parameter_layout(s).unpack(P)
    X, U0, T, k = decision_layout(s).unpack(z)
    intervals = [T[c] * cycle_fraction(g_s.cycle) for c in range(C)]
    X_prev, H = multi_cycle_previous(X, C, intervals, par["speed"], _closure_permutation(s), HIP_X)
    U = total_controls(s, model, X, U0, k, par["model"])
    E = ca.reshape(par["noise"], s.n_noise, s.nodes) if s.n_noise else ca.DM.zeros(0, s.nodes)
    Xdot = (X - X_prev) / ca.repmat(H, g_s.nx, 1)
    total = sum(intervals)
    weights_t = H / total  # time weight of every point, summing to 1
    terms = {}
    for term in g_s.terms:
        if term == "tracking":
            mean = ca.reshape(par["track_mean"], len(TRACKED), s.nodes)
            sd = ca.reshape(par["track_sd"], len(TRACKED), s.nodes)
            z2 = ca.sum1(((ca.vertcat(X[3:layout.NQ, :], Q) - mean) / sd) ** 2)
            duration = ((sum(T[c] for c in range(C)) / C - par["duration_mean"]) / par["duration_sd"]) ** 2
            terms[term] = (ca.dot(weights_t, z2) + duration) / (len(TRACKED) + 1)
        elif term == "effort":
            terms[term] = ca.dot(weights_t, ca.sum1(U * U)) / g_s.nu
        elif term == "regularisation":
            x_next = ca.horzcat(X[:, 1:], _closure(s, X[:, 0], par["speed"] * total))
            perm = _closure_permutation(s, "u")
            u_next = ca.horzcat(U[:, 1:], U[:, 0] if perm is None else U[perm.tolist(), 0])
            terms[term] = objectives.regularisation(X[1:, :], x_next[1:, :], U, u_next) / C ** 2
    objective = sum(par["weights"][i] * terms[t] for i, t in enumerate(g_s.weighted))
    present = _present_muscles(model) if g_s.muscle_driven else []
    row_scale = residual_row_scale(g_s.collocation, NOMINAL_CYCLE_S * cycle_fraction(g_s.cycle) / n)
    g = ca.vertcat(ca.vec(F * row_scale), *([ca.vec(U[present, :])] if present else []))
    return objective, g, ca.vertcat(X, Xdot, U, E), terms


_BUILT: BuiltCache[BuiltMultiCycle] = BuiltCache()


def built_multicycle(model: Gait2D, problem: GaitProblem, cycles: int, noise_joints, feedback: str
                     ) -> BuiltMultiCycle:
    """The built NLP of the structure (kept per process, gaitstudy.ocp.built_cache)."""
    s = multicycle_structure(model, problem, cycles, noise_joints, feedback)
    return _BUILT.get(s.digest, lambda: build(s, model))


# ------------------------------------------------------------------------------ one job's numbers
def parameter_vector(nlp: BuiltMultiCycle, model: Gait2D, problem: GaitProblem, noise: np.ndarray) -> np.ndarray:
    """P: model.p0, problem's speed and weights, Winter's data at every point's phase, ``noise``
    (n_w, C n) in N m."""
    s = nlp.structure
    data = winter_data(tracking_phases(s))
    noise = np.asarray(noise, float)
    if noise.shape != (s.n_noise, s.nodes):
        raise ValueError(f"noise must have shape {(s.n_noise, s.nodes)}, got {noise.shape}")
    values = {"model": model.p0, "speed": problem.speed_m_per_s,
              "weights": [problem.weights[t] for t in s.gait.weighted],
              "track_mean": data.mean.T.ravel(order="F"), "track_sd": data.sd.T.ravel(order="F"),
              "duration_mean": data.duration_s, "duration_sd": data.duration_sd_s,
              "noise": noise.ravel(order="F")}
    P = np.zeros(nlp.params.size)
    for name, sl in nlp.params.slices().items():
        P[sl] = values[name]
    return P


def variable_bounds(nlp: BuiltMultiCycle, model: Gait2D, problem: GaitProblem, gain_limits) -> tuple:
    """Bounds on z: nlp.point_bounds at every point (hip x of the first point pinned to 0), u0 within
    the control bounds (muscles present: OPEN_LOOP_RANGE, module docstring), each T_c fixed or within
    duration_bounds_s, |k_i| <= gain_limits[i]."""
    s = nlp.structure
    xlo, xhi, ulo, uhi = point_bounds(model, problem)
    if nlp.n_path:
        ulo, uhi = np.where(uhi > 0, OPEN_LOOP_RANGE[0], 0.0), np.where(uhi > 0, OPEN_LOOP_RANGE[1], 0.0)
    Xlo, Xhi = np.tile(xlo[:, None], s.nodes), np.tile(xhi[:, None], s.nodes)
    Xlo[HIP_X, 0] = Xhi[HIP_X, 0] = 0.0
    tlo, thi = ((problem.duration_s, problem.duration_s) if problem.duration_s is not None
                else problem.duration_bounds_s)
    limits = np.broadcast_to(np.asarray(gain_limits, float), (s.n_gains,))
    d = nlp.decision
    lo = d.pack(Xlo, np.tile(ulo[:, None], s.gait.nodes), np.full(s.cycles, tlo), -limits)
    hi = d.pack(Xhi, np.tile(uhi[:, None], s.gait.nodes), np.full(s.cycles, thi), limits)
    return lo, hi


def constraint_bounds(nlp: BuiltMultiCycle) -> tuple[np.ndarray, np.ndarray]:
    """Dynamics rows = 0; the excitations of the muscles present within [0, 1] at every point."""
    lo, hi = np.zeros(nlp.n_dynamics), np.zeros(nlp.n_dynamics)
    if nlp.n_path:
        lo, hi = np.concatenate([lo, np.zeros(nlp.n_path)]), np.concatenate([hi, np.ones(nlp.n_path)])
    return lo, hi


@dataclass
class MultiCycleResult:
    """One IPOPT run: z, the objective and its terms, IPOPT's figures and statistics, the signals
    (name -> array)."""

    z: np.ndarray
    objective: float
    terms: dict
    status: str
    success: bool
    iterations: int
    wall_time_s: float
    signals: dict
    stats: dict


def solve(nlp: BuiltMultiCycle, model: Gait2D, problem: GaitProblem, z0: np.ndarray, noise: np.ndarray,
          gain_limits) -> MultiCycleResult:
    """Run IPOPT from z0 (clipped to the bounds) under ``noise`` (n_w, C n)."""
    lbz, ubz = variable_bounds(nlp, model, problem, gain_limits)
    lbg, ubg = constraint_bounds(nlp)
    d = _scale(nlp.structure)
    P = parameter_vector(nlp, model, problem, noise)
    start = time.perf_counter()
    interrupt.check()
    res = nlp.solver(x0=np.clip(z0, lbz, ubz) / d, p=P, lbx=lbz / d, ubx=ubz / d, lbg=lbg, ubg=ubg)
    interrupt.check()
    wall = time.perf_counter() - start
    stats = nlp.solver.stats()
    z = np.asarray(res["x"]).ravel() * d
    terms = {k: float(v) for k, v in nlp.term_function(z=z, P=P).items()}
    signals = {k: np.asarray(v) for k, v in nlp.signal_function(z=z, P=P).items()}
    return MultiCycleResult(z=z, objective=float(res["f"]), terms=terms, status=stats["return_status"],
                            success=bool(stats["success"]), iterations=int(stats["iter_count"]),
                            wall_time_s=wall, signals=signals, stats=stats)


def tile(s: MultiCycleStructure, X, U0, T, speed: float, k=None) -> np.ndarray:
    """z for ``s`` from a trajectory of C' intervals (X (n_x, C' n), T (C')), repeated: interval c
    is interval c mod C' of the trajectory, mapped through S^(c - c mod C') (mirrored when that is
    an odd number of half cycles, moved forward by the distance walked meanwhile)."""
    X, T = np.asarray(X, float), np.atleast_1d(np.asarray(T, float))
    n = s.gait.nodes
    given = X.shape[1] // n
    if X.shape[1] != given * n or T.size != given:
        raise ValueError(f"a guess of {X.shape[1]} points and {T.size} durations does not have {n} points per interval")
    frac = cycle_fraction(s.gait.cycle)
    perm = layout.mirror_permutation(s.gait.muscle_driven)["x"]
    blocks, durations, distance = [], [], 0.0
    for c in range(s.cycles):
        j = c % given
        if c and j == 0:
            distance += speed * frac * T.sum()
        block = X[:, j * n:(j + 1) * n].copy()
        if s.half and (c - j) % 2:
            block = block[perm]
        block[HIP_X] += distance
        blocks.append(block)
        durations.append(T[j])
    gains = np.zeros(s.n_gains) if k is None or np.size(k) != s.n_gains else np.asarray(k, float)
    return decision_layout(s).pack(np.hstack(blocks), U0, durations, gains)
