"""Trajectory optimisation in a stochastic environment by episodes (dissertation section 6.2).

Dimension symbols
  n_x states, n_u actuators (controls), n_w noise inputs, n_c cost parameters,
  N nodes per episode at t_n = n h (n = 0..N-1, h = T / (N - 1)), N - 1 intervals,
  N_s episodes, N_u open-loop columns (N for ``open_loop='per_node'``, 1 for ``'constant'``),
  n_k feedback gains (0 for 'none', 2 for 'shared', 2 n_u for 'per_actuator').

Decision vector z (the order of the text, below eq 6.19, with the shared variables copied), column-major:
  z = [ x_1(0) .. x_1(N-1) .. x_Ns(0) .. x_Ns(N-1) (n_x N N_s) | b_1 | .. | b_Ns ],
  b_j = [ u0_j(0) .. u0_j(N_u-1) (n_u N_u) | k_j (n_k) | s_j (n_m) ]
u0_j and k_j are episode j's copies of the shared open-loop controls and gains; the linear consensus
constraints u0_j = u0_1, k_j = k_1 (j = 2..N_s) make them one u0 and one k.  s_j = sum_{i<=j} y(x_i(N-1))
are partial sums over the episodes of the n_m entries y whose episode mean is constrained: the entries m
of the final mean state, then the outputs of the final mean function phi (task constraints below).  Then
no variable couples all episodes and no constraint row spans them: at N_s = 100, N = 60 the NLP builds in
3 s instead of 12 s and an IPOPT iteration costs about the same (MUMPS with METIS ordering).
IPOPT sees z / d with d = (x_scale per state, u_scale per actuator, gain_scale per gain, j x_scale for
the state entries of s_j, j for its phi entries), so that the variables it works on are O(1).

NLP parameters P = [ vec(E) (n_w (N-1) N_s) | c (n_c) ]: E holds the noise of every interval, column
j (N-1) + n for interval n of episode j (the noise realisation, already multiplied by its amplitude), c
the cost parameters (e.g. a weight).  One built solver therefore serves every seed and amplitude.

Feedback law (eq 6.6, 6.18, 6.27), for actuator i:
  u_ji(n) = u0_i(n) + s_i (Kp_i (x_j(n)[p_i] - r[p_i]) + Kd_i (x_j(n)[v_i] - r[v_i]))
with p_i, v_i the position and velocity state fed back to actuator i, s_i = +-1 its sign and r a reference
state (r = 0 is the text's u0 + K x, where u0 absorbs -K x_des).  'shared': one Kp and one Kd for all
actuators; 'per_actuator': Kp_i, Kd_i; 'none': u = u0.  k = [Kp | Kd].

Dynamics (eq 6.4) on interval n of episode j, with noise e = E[:, j (N-1) + n]:
  explicit xdot = f(x, u, e):
    midpoint (eq 6.20):  x_b - x_a - h f((x_a + x_b)/2, (u_a + u_b)/2, e) = 0, divided by x_scale
    backward_euler:      x_b - x_a - h f(x_b, u_b, e) = 0, divided by x_scale
  implicit F(x, xdot, u, e) = 0:
    midpoint:  F((x_a + x_b)/2, (x_b - x_a)/h, (u_a + u_b)/2, e), times residual_scale
    backward_euler:  F(x_b, (x_b - x_a)/h, u_b, e), times residual_scale
where a = n, b = n + 1.  Where the noise enters (acceleration, joint torques) is the model's business:
it is the last input of f or F.

Objective (eq 6.3): J = (1/N_s) sum_j sum_n q_n L(x_j(n), u_j(n), c), with q_n = 1 ('sum', eq 6.14)
or q_0 = 0, q_n = h otherwise ('integral', the rectangle rule of backward Euler, eq 6.24).
Task constraints (eq 6.5): initial_state fixes x_j(0) of every episode (variable bounds, eq 6.16);
final_mean_state constrains the episode mean s_Ns / N_s = (1/N_s) sum_j x_j(N-1) (eq 6.17) with
s_j - s_j-1 - x_j(N-1) = 0 (s_0 = 0; rows divided by x_scale); NaN entries are left free.
final_mean_function phi (a Function x -> (n_phi,), O(1) values) bounds the episode mean of phi:
  lower <= (1/N_s) sum_j phi(x_j(N-1)) <= upper  (final_mean_bounds, an equality where lower = upper),
with the same partial sums s_j - s_j-1 - phi(x_j(N-1)) = 0.  A mean of raw states can be met by
episodes that miss the target on both sides; a phi with a unique maximiser (e.g. the unit vector
[cos theta, sin theta], whose mean has length 1 only if all episodes are equal) cannot.
periodic requires x_j(N-1) = x_j(0) in every episode (eq 6.26).

``multi_cycle_previous`` links consecutive cycles for a gait over several cycles (eq 6.32).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .. import interrupt

SCHEMES = ("midpoint", "backward_euler")
FEEDBACK_STRUCTURES = ("none", "shared", "per_actuator")
OPEN_LOOP = ("per_node", "constant")
QUADRATURES = ("sum", "integral")
DISTRIBUTIONS = ("gaussian", "uniform")


def sample_noise(seed: int, episodes: int, intervals: int, nw: int, distribution: str) -> np.ndarray:
    """Standard noise xi of shape (N_s, N-1, n_w): N(0, 1) ('gaussian') or U(-1, 1) ('uniform'), so
    the noise is sigma xi (SD sigma, or amplitude sigma).  Drawn episode by episode from
    ``numpy.random.default_rng(seed)``: the first k episodes are the same for every N_s >= k."""
    if distribution not in DISTRIBUTIONS:
        raise ValueError(f"noise distribution must be one of {DISTRIBUTIONS}, got {distribution!r}")
    rng = np.random.default_rng(seed)
    shape = (episodes, intervals, nw)
    return rng.standard_normal(shape) if distribution == "gaussian" else rng.uniform(-1.0, 1.0, shape)


def noise_parameter(noise: np.ndarray) -> np.ndarray:
    """vec(E) from noise of shape (N_s, N-1, n_w) (column j (N-1) + n of E is interval n, episode j)."""
    return np.asarray(noise, dtype=float).ravel(order="C")


@dataclass(frozen=True)
class Feedback:
    """Feedback structure (module docstring): ``position[i]``, ``velocity[i]`` are the state indices
    fed back to actuator i, ``sign[i]`` = +-1 (default +1), ``reference`` the state r (default 0)."""

    structure: str
    position: tuple
    velocity: tuple
    sign: tuple | None = None
    reference: tuple | None = None

    def __post_init__(self) -> None:
        if self.structure not in FEEDBACK_STRUCTURES:
            raise ValueError(f"feedback structure must be one of {FEEDBACK_STRUCTURES}, got {self.structure!r}")
        if len(self.velocity) != len(self.position) or (self.sign and len(self.sign) != len(self.position)):
            raise ValueError("feedback: position, velocity and sign need one entry per actuator")

    def n_gains(self, nu: int) -> int:
        return {"none": 0, "shared": 2, "per_actuator": 2 * nu}[self.structure]

    def control(self, x, u0, k):
        """u = u0 + s (Kp (x[p] - r[p]) + Kd (x[v] - r[v])) for one node (CasADi or numpy column)."""
        nu = len(self.position)
        if self.structure == "none":
            return u0
        ref = np.zeros(x.shape[0]) if self.reference is None else np.asarray(self.reference, dtype=float)
        sign = np.ones(nu) if self.sign is None else np.asarray(self.sign, dtype=float)
        p, v = list(self.position), list(self.velocity)
        kp, kd = (k[0], k[1]) if self.structure == "shared" else (k[:nu], k[nu:])
        return u0 + sign * (kp * (x[p] - ref[p]) + kd * (x[v] - ref[v]))


@dataclass(frozen=True)
class EpisodeProblem:
    """A stochastic optimal-control problem over N_s episodes (module docstring for all symbols).

    dynamics: CasADi Function (x, u, e) -> xdot (explicit) or (x, xdot, u, e) -> residual (implicit);
    cost: Function (x, u, c) -> L; bounds are (lower, upper) pairs, each a scalar, one value per state,
    actuator or gain, or the full array (n_x, N, N_s), (n_u, N_u), (n_k,); final_mean_bounds: (lower,
    upper) of the episode mean of final_mean_function, each a scalar or one value per output;
    residual_scale: n_x row multipliers of an implicit residual (default 1).
    """

    dynamics: ca.Function
    cost: ca.Function
    feedback: Feedback
    nodes: int
    episodes: int
    duration_s: float
    scheme: str = "midpoint"
    quadrature: str = "sum"
    open_loop: str = "per_node"
    initial_state: tuple | None = None
    final_mean_state: tuple | None = None
    final_mean_function: ca.Function | None = None
    final_mean_bounds: tuple = (0.0, 0.0)
    periodic: bool = False
    state_bounds: tuple = (-np.inf, np.inf)
    open_loop_bounds: tuple = (-np.inf, np.inf)
    gain_bounds: tuple = (-np.inf, np.inf)
    x_scale: tuple | float = 1.0
    u_scale: tuple | float = 1.0
    gain_scale: tuple | float = 1.0
    residual_scale: tuple | float = 1.0
    tol: float = 1e-6
    max_iter: int = 3000

    def __post_init__(self) -> None:
        checks = {"scheme": (self.scheme, SCHEMES), "quadrature": (self.quadrature, QUADRATURES),
                  "open_loop": (self.open_loop, OPEN_LOOP)}
        for name, (value, allowed) in checks.items():
            if value not in allowed:
                raise ValueError(f"EpisodeProblem.{name} must be one of {allowed}, got {value!r}")
        if self.nodes < 2 or self.episodes < 1 or self.duration_s <= 0:
            raise ValueError("EpisodeProblem needs nodes >= 2, episodes >= 1 and duration_s > 0")
        phi = self.final_mean_function
        if phi is not None and (phi.n_in() != 1 or phi.size_in(0) != (self.dynamics.size1_in(0), 1)
                                or phi.n_out() != 1 or phi.size2_out(0) != 1):
            raise ValueError("EpisodeProblem.final_mean_function must map the state (n_x, 1) to a column")

    @property
    def implicit(self) -> bool:
        return self.dynamics.n_in() == 4

    @property
    def step_s(self) -> float:
        return self.duration_s / (self.nodes - 1)

    @property
    def sizes(self) -> dict:
        """n_x, n_u, n_w, n_c, N_u, n_k."""
        d, nx = self.dynamics, self.dynamics.size1_in(0)
        nu = d.size1_in(2 if self.implicit else 1)
        return {"nx": nx, "nu": nu, "nw": d.size1_in(d.n_in() - 1), "nc": self.cost.size1_in(2),
                "Nu": self.nodes if self.open_loop == "per_node" else 1, "nk": self.feedback.n_gains(nu)}


@dataclass
class EpisodeSolution:
    """X (n_x, N, N_s) states, U0 (n_u, N_u) open-loop controls, gains (n_k), U (n_u, N, N_s) the
    total controls of eq 6.6, objective J (eq 6.3) and IPOPT's figures."""

    X: np.ndarray
    U0: np.ndarray
    gains: np.ndarray
    U: np.ndarray
    objective: float
    status: str
    success: bool
    iterations: int
    wall_time_s: float


class EpisodeNLP:
    """The NLP of an EpisodeProblem and its IPOPT solver (exact Hessian, MUMPS, METIS ordering),
    built once.  ``function(z, P) -> (f, g)`` is the NLP in unscaled z, ``controls_function(z)`` the
    total controls u_j(n) (n_u, N N_s; column j N + n)."""

    def __init__(self, problem: EpisodeProblem):
        self.problem = problem
        s = problem.sizes
        self.nx, self.nu, self.nw, self.nc, self.Nu, self.nk = (s[k] for k in ("nx", "nu", "nw", "nc", "Nu", "nk"))
        self.N, self.Ns = problem.nodes, problem.episodes
        self.n_x_vars = self.nx * self.N * self.Ns
        target = problem.final_mean_state
        self.mean_rows = [] if target is None else np.flatnonzero(~np.isnan(np.asarray(target, float))).tolist()
        phi = problem.final_mean_function
        self.n_phi = 0 if phi is None else phi.size1_out(0)
        self.n_block = self.nu * self.Nu + self.nk + len(self.mean_rows) + self.n_phi
        self.size = self.n_x_vars + self.n_block * self.Ns
        self.n_parameters = self.nw * (self.N - 1) * self.Ns + self.nc
        x_scale = _per_row(problem.x_scale, (self.nx, self.N, self.Ns))
        sum_scale = np.cumsum(np.vstack([x_scale[self.mean_rows, -1], np.ones((self.n_phi, self.Ns))]), axis=1)
        self.scale = self.pack(x_scale, _per_row(problem.u_scale, (self.nu, self.Nu)),
                               _per_row(problem.gain_scale, (self.nk,)), sum_scale)
        start = time.perf_counter()
        self._build()
        self.build_time_s = time.perf_counter() - start

    # ------------------------------------------------------------------ layout
    def pack(self, X, U0, gains, sums=None) -> np.ndarray:
        """z from X (n_x, N, N_s), U0 (n_u, N_u), gains (n_k): U0 and gains copied to every episode,
        the partial sums s_j (n_m, N_s) given or from X (:meth:`partial_sums`)."""
        X = np.asarray(X, dtype=float)
        shared = np.concatenate([np.asarray(U0, float).ravel(order="F"), np.asarray(gains, float).ravel()])
        sums = self.partial_sums(X) if sums is None else sums
        blocks = np.vstack([np.repeat(shared[:, None], self.Ns, 1), sums])
        return np.concatenate([np.transpose(X, (2, 1, 0)).ravel(), blocks.ravel(order="F")])

    def partial_sums(self, X) -> np.ndarray:
        """s_j = sum_{i<=j} [x_i(N-1)[m]; phi(x_i(N-1))] (n_m, N_s) of a numeric X (n_x, N, N_s)."""
        ends = np.asarray(X, dtype=float)[:, -1, :]
        values = [ends[self.mean_rows]]
        if self.n_phi:
            values.append(np.asarray(self.problem.final_mean_function.map(self.Ns)(ends)))
        return np.cumsum(np.vstack(values), axis=1)

    def unpack(self, z: np.ndarray):
        """(X (n_x, N, N_s), U0 (n_u, N_u), gains (n_k)) from a numeric z (the copies of episode 1)."""
        z = np.asarray(z, dtype=float).ravel()
        X = np.transpose(z[:self.n_x_vars].reshape(self.Ns, self.N, self.nx), (2, 1, 0))
        n_u = self.nu * self.Nu
        U0 = z[self.n_x_vars:self.n_x_vars + n_u].reshape(self.Nu, self.nu).T
        return X, U0, z[self.n_x_vars + n_u:self.n_x_vars + n_u + self.nk]

    def _symbolic(self, z):
        """(X, U0, K) with one column per node (column j N + n), the copies (n_u N_u + n_k, N_s) and
        the partial sums (n_m, N_s) from a symbolic z."""
        N, Ns, n_u, n_s = self.N, self.Ns, self.nu * self.Nu, self.nu * self.Nu + self.nk
        X = ca.reshape(z[:self.n_x_vars], self.nx, N * Ns)
        blocks = ca.reshape(z[self.n_x_vars:], self.n_block, Ns)
        episode = [j for j in range(Ns) for _ in range(N)]
        U0 = ca.reshape(blocks[:n_u, :], self.nu, N * Ns) if self.Nu == N else blocks[:n_u, episode]
        return X, U0, blocks[n_u:n_s, episode], blocks[:n_s, :], blocks[n_s:, :]

    # ------------------------------------------------------------------ symbolic NLP
    def _node_functions(self) -> tuple[ca.Function, ca.Function, ca.Function]:
        """SX Functions: control(x, u0, k) -> u; interval(x_a, x_b, u0_a, u0_b, e, k) -> defect;
        cost(x, u0, k, c) -> L."""
        prob, nx, nu = self.problem, self.nx, self.nu
        xa, xb = ca.SX.sym("xa", nx), ca.SX.sym("xb", nx)
        ua, ub = ca.SX.sym("u0a", nu), ca.SX.sym("u0b", nu)
        e, k, c = ca.SX.sym("e", self.nw), ca.SX.sym("k", self.nk), ca.SX.sym("c", self.nc)
        control = ca.Function("control", [xa, ua, k], [prob.feedback.control(xa, ua, k)])
        h = prob.step_s
        if prob.scheme == "midpoint":
            x_c, u_c = (xa + xb) / 2, control((xa + xb) / 2, (ua + ub) / 2, k)
        else:
            x_c, u_c = xb, control(xb, ub, k)
        if prob.implicit:
            defect = prob.dynamics(x_c, (xb - xa) / h, u_c, e) * np.asarray(prob.residual_scale, float)
        else:
            defect = (xb - xa - h * prob.dynamics(x_c, u_c, e)) / np.asarray(prob.x_scale, float)
        interval = ca.Function("interval", [xa, xb, ua, ub, e, k], [defect])
        cost = ca.Function("cost", [xa, ua, k, c], [prob.cost(xa, control(xa, ua, k), c)])
        return control, interval, cost

    def _build(self) -> None:
        prob, N, Ns = self.problem, self.N, self.Ns
        control, interval, cost = self._node_functions()
        z = ca.SX.sym("z", self.size)
        P = ca.SX.sym("P", self.n_parameters)
        X, U0, K, copies, sums = self._symbolic(z)
        E = ca.reshape(P[:self.n_parameters - self.nc], self.nw, (N - 1) * Ns)
        c = P[self.n_parameters - self.nc:]
        a = [j * N + n for j in range(Ns) for n in range(N - 1)]
        b = [i + 1 for i in a]
        defects = interval.map(len(a))(X[:, a], X[:, b], U0[:, a], U0[:, b], E, K[:, a])
        weights = np.ones(N) if prob.quadrature == "sum" else np.r_[0.0, np.full(N - 1, prob.step_s)]
        L = cost.map(N * Ns)(X, U0, K, c)
        objective = ca.mtimes(L, ca.DM(np.tile(weights, Ns))) / Ns

        xs = _per_row(prob.x_scale, (self.nx,))
        copy_scale = self.scale[self.n_x_vars:].reshape(Ns, -1).T[:copies.shape[0], 1:]
        ends = X[:, [j * N + N - 1 for j in range(Ns)]]
        g = [ca.vec(defects), ca.vec((copies[:, 1:] - ca.repmat(copies[:, 0], 1, Ns - 1)) / copy_scale)]
        pick = self.mean_rows
        if pick:
            state_sums = sums[:len(pick), :]
            previous = ca.horzcat(ca.DM.zeros(len(pick), 1), state_sums[:, :-1])
            target = np.asarray(prob.final_mean_state, float)[pick]
            g.append(ca.vec((state_sums - previous - ends[pick, :]) / xs[pick, None]))
            g.append((state_sums[:, Ns - 1] / Ns - target) / xs[pick])
        n_equal = sum(e.shape[0] for e in g)
        lower, upper = [np.zeros(n_equal)], [np.zeros(n_equal)]
        if self.n_phi:
            phi_sums = sums[len(pick):, :]
            previous = ca.horzcat(ca.DM.zeros(self.n_phi, 1), phi_sums[:, :-1])
            g.append(ca.vec(phi_sums - previous - prob.final_mean_function.map(Ns)(ends)))
            g.append(phi_sums[:, Ns - 1] / Ns)
            low, high = (_per_row(b, (self.n_phi,)) for b in prob.final_mean_bounds)
            lower += [np.zeros(self.n_phi * Ns), low]
            upper += [np.zeros(self.n_phi * Ns), high]
        if prob.periodic:
            starts = X[:, [j * N for j in range(Ns)]]
            g.append(ca.vec((ends - starts) / xs[:, None]))
            lower.append(np.zeros(self.nx * Ns))
            upper.append(np.zeros(self.nx * Ns))
        g = ca.vertcat(*g)
        self.n_constraints = g.shape[0]
        self.constraint_bounds = (np.concatenate(lower), np.concatenate(upper))
        self.function = ca.Function("episodes_nlp", [z, P], [objective, g], ["z", "P"], ["f", "g"])
        self.controls_function = ca.Function("controls", [z], [control.map(N * Ns)(X, U0, K)])
        self.control_function = control
        zs = ca.SX.sym("zs", self.size)  # IPOPT's variables z / scale
        f_s, g_s = self.function(zs * self.scale, P)
        opts = {"ipopt.tol": prob.tol, "ipopt.max_iter": prob.max_iter, "ipopt.print_level": 0,
                "ipopt.sb": "yes", "ipopt.linear_solver": "mumps", "ipopt.mumps_pivot_order": 5,
                "ipopt.hessian_approximation": "exact", "print_time": False}
        self.solver = ca.nlpsol("episodes", "ipopt", {"x": zs, "p": P, "f": f_s, "g": g_s}, opts)

    # ------------------------------------------------------------------ numeric values
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Bounds on z: state bounds at every node, initial_state fixed at node 0 of every episode,
        open-loop and gain bounds; partial sums of states bounded by the sums of their bounds, of phi free."""
        prob = self.problem
        Xlo, Xhi = (_per_row(b, (self.nx, self.N, self.Ns)).copy() for b in prob.state_bounds)
        if prob.initial_state is not None:
            x0 = np.asarray(prob.initial_state, float)
            fixed = ~np.isnan(x0)
            Xlo[fixed, 0, :] = x0[fixed, None]
            Xhi[fixed, 0, :] = x0[fixed, None]
        ulo, uhi = (_per_row(b, (self.nu, self.Nu)) for b in prob.open_loop_bounds)
        klo, khi = (_per_row(b, (self.nk,)) for b in prob.gain_bounds)
        free = np.full((self.n_phi, self.Ns), np.inf)
        slo, shi = (np.vstack([np.cumsum(Xb[self.mean_rows, -1], axis=1), sign * free])
                    for Xb, sign in ((Xlo, -1.0), (Xhi, 1.0)))
        return self.pack(Xlo, ulo, klo, slo), self.pack(Xhi, uhi, khi, shi)

    def parameters(self, noise: np.ndarray, cost_parameters=()) -> np.ndarray:
        """P from noise (N_s, N-1, n_w) and the cost parameters c."""
        noise = np.asarray(noise, dtype=float)
        if noise.shape != (self.Ns, self.N - 1, self.nw):
            raise ValueError(f"noise must have shape {(self.Ns, self.N - 1, self.nw)}, got {noise.shape}")
        return np.concatenate([noise_parameter(noise), np.asarray(cost_parameters, float).ravel()])

    def solve(self, z0: np.ndarray, noise: np.ndarray, cost_parameters=()) -> EpisodeSolution:
        """Run IPOPT from z0 with the given noise realisation (N_s, N-1, n_w) and cost parameters."""
        lbz, ubz = self.bounds()
        d = self.scale
        start = time.perf_counter()
        interrupt.check()
        res = self.solver(x0=np.clip(z0, lbz, ubz) / d, p=self.parameters(noise, cost_parameters),
                          lbx=lbz / d, ubx=ubz / d, lbg=self.constraint_bounds[0], ubg=self.constraint_bounds[1])
        interrupt.check()  # a signal aborts IPOPT, which then returns NonIpopt_Exception_Thrown
        wall = time.perf_counter() - start
        stats = self.solver.stats()
        z = np.asarray(res["x"]).ravel() * d
        X, U0, gains = self.unpack(z)
        U = np.asarray(self.controls_function(z)).reshape(self.nu, self.Ns, self.N).transpose(0, 2, 1)
        return EpisodeSolution(X=X, U0=U0, gains=gains, U=U, objective=float(res["f"]),
                               status=stats["return_status"], success=bool(stats["success"]),
                               iterations=int(stats["iter_count"]), wall_time_s=wall)

    def _steady_residual(self, u0, gains) -> tuple[ca.SX, ca.SX]:
        """(x, r(x)): the noise-free closed loop at rest, r = f(x, u(x), 0) or F(x, 0, u(x), 0)."""
        prob = self.problem
        x = ca.SX.sym("x", self.nx)
        u = self.control_function(x, np.asarray(u0, float), np.asarray(gains, float))
        w = np.zeros(self.nw)
        r = prob.dynamics(x, np.zeros(self.nx), u, w) if prob.implicit else prob.dynamics(x, u, w)
        return x, r

    def equilibrium(self, x_guess: np.ndarray, u0: np.ndarray, gains: np.ndarray) -> np.ndarray:
        """The state where the noise-free closed loop rests (r(x) = 0, Newton from x_guess)."""
        x, r = self._steady_residual(u0, gains)
        newton = ca.rootfinder("closed_loop_rest", "newton", ca.Function("rest", [x], [r]))
        return np.asarray(newton(np.asarray(x_guess, float))).ravel()

    def closed_loop_matrix(self, x: np.ndarray, u0: np.ndarray, gains: np.ndarray) -> np.ndarray:
        """A = d xdot / d x of the noise-free closed loop u = u0 + K (x - r) (module docstring) at x:
        explicit f_x + f_u du/dx; implicit -F_xdot^-1 (F_x + F_u du/dx) at xdot = 0 (an equilibrium)."""
        prob = self.problem
        xs, r = self._steady_residual(u0, gains)
        if not prob.implicit:
            return np.asarray(ca.Function("closed_loop_jacobian", [xs], [ca.jacobian(r, xs)])(x))
        xd = ca.SX.sym("xd", self.nx)
        u = self.control_function(xs, np.asarray(u0, float), np.asarray(gains, float))
        F = prob.dynamics(xs, xd, u, np.zeros(self.nw))
        jac = ca.Function("closed_loop_jacobian", [xs, xd], [ca.jacobian(F, xs), ca.jacobian(F, xd)])
        Fx, Fxd = (np.asarray(m) for m in jac(x, np.zeros(self.nx)))
        return -np.linalg.solve(Fxd, Fx)


def _per_row(value, shape: tuple) -> np.ndarray:
    """A scalar, one value per row (first axis) or an array of ``shape``, broadcast to ``shape``."""
    value = np.asarray(value, dtype=float)
    if value.ndim and value.shape != shape:
        value = value.reshape((-1,) + (1,) * (len(shape) - 1))
    return np.broadcast_to(value, shape)


def multi_cycle_previous(X, cycles: int, interval_s, speed, mirror=None, translate: int | None = None):
    """The state before each node when ``cycles`` simulated intervals are concatenated (eq 6.31-6.32).

    X (n_x, C N): nodes of cycle c in columns c N .. c N + N - 1, node c N + n at time
    sum_{i<c} T_i + n h_c with h_c = T_c / N (T_c = interval_s[c], a half cycle for a symmetric gait).
    Returns (X_prev, H): X_prev[:, i] is the state one step before node i and H[i] that step.  Inside a
    cycle it is the preceding node; node 0 of cycle c > 0 follows the last node of cycle c - 1 (the end
    of one cycle continues into the next); node 0 of cycle 0 follows S^-1 of the last node of the last
    cycle, where S(x) = mirror(x) + d e_translate and d = speed sum_c T_c, so that the last cycle closes
    on the first (the series is periodic through S).  ``mirror`` is a state permutation (an involution)
    or None; ``translate`` the index of the forward position (or None).  Then backward Euler reads
    F(X, (X - X_prev) / H, U) = 0 at every node.
    """
    X = ca.DM(X) if isinstance(X, np.ndarray) else X
    n = X.shape[1] // cycles
    if n * cycles != X.shape[1]:
        raise ValueError(f"X has {X.shape[1]} columns, not a multiple of {cycles} cycles")
    T = ca.vertcat(*[interval_s[c] for c in range(cycles)])
    last = X[:, cycles * n - 1]
    if translate is not None:
        shift = np.zeros((X.shape[0], 1))
        shift[translate] = 1.0
        last = last - speed * ca.sum1(T) * shift
    if mirror is not None:
        last = last[list(mirror)]
    X_prev = ca.horzcat(last, X[:, :cycles * n - 1])
    H = ca.horzcat(*[ca.repmat(T[c] / n, 1, n) for c in range(cycles)])
    return X_prev, H
