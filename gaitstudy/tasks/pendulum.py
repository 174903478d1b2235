"""Pendulum problems of chapter VI in a stochastic environment, solved by episodes
(:mod:`gaitstudy.ocp.stochastic`): the swing-up (section 6.3) and the muscle-driven pendulum held
upright (section 6.4).

Swing-up (eq 6.8-6.19): x = [theta (rad, from the horizontal), omega (rad/s)], u = torque (N m),
  theta' = omega,  omega' = -(g/l) cos theta + u/(m l^2) + eps,  eps ~ N(0, sigma^2) rad/s^2 per interval
  minimise (1/(2 N_s)) sum_j sum_n u_j(n)^2 (N m)^2 (eq 6.14), u_j = u0 + Kp theta_j + Kd omega_j (6.18)
  x_j(0) = [-pi/2, 0] for every episode (6.16), mean_j x_j(T) = [pi/2, 0] (6.17, task_constraint
  'mean'; 'circular_mean' below); midpoint, 60 nodes.
  sigma = 0 is the deterministic problem of eq 6.10-6.13: one episode, u = u0.
Muscle pendulum (eq 6.21-6.27): the same pendulum (l = 0.6 m, m = 2 kg) with the two Table VII
  muscles (:class:`gaitstudy.tasks.arm.ArmParameters`) acting with moment arm D,
  x = [theta, omega, a1, a2, lce1, lce2] (lce in lceopt), u = stimulations, muscle 1 raises theta,
  l_m,k = l0 - s_k D (theta - pi/2), s = (+1, -1), tau = D Fmax (F_SEE,1 - F_SEE,2) (N m),
  implicit rows (times h, h, h, h, 1, 1 for O(1) increments):
    theta' - omega;  omega' + (g/l) cos theta - tau/(m l^2) - eps;
    a_k' - (u_k - a_k)((u_k + 1)/T_act - 1/T_deact)  (eq 6.21 as printed);
    F_SEE,k - F_CE,k - beta v_k - F_PEE,k (Fmax)
  minimise integral_0^T (W (theta - pi/2)^2 + u1^2 + u2^2) dt (eq 6.24), periodic x(T) = x(0) (6.26),
  u_k = u0_k + s'_k (Kp_k (theta - pi/2) + Kd_k omega), s' = (-1, +1), Kp_k, Kd_k >= 0 (6.27: the
  gains have opposite signs in the two muscles, their values may differ), 0 <= u0_k <= 0.4 constant in
  time (one open-loop input per muscle), a in [0, 1]; backward Euler, 600 nodes, T = 10 s; N_s = 1
  ("each collocation point was regarded as an episode").
  Noise: eps_n = sigma xi_n / sqrt(h / 1 s) (rad/s^2), xi_n ~ N(0, 1): discretised white noise of
  intensity sigma^2, so that a result does not depend on the number of nodes.

Choices where the text is silent or inconsistent:
  * Task constraint 'circular_mean' (option; the default 'mean' is eq 6.17): a mean of raw angles is
    met by episodes hanging at -pi/2 and 3 pi/2 around one at pi/2, and at sigma = 1 (30 episodes,
    5 noise seeds) 57-70 % of the episodes end more than 1 rad from upright.  'circular_mean' bounds
    the episode means of the unit vector instead:
      mean_j cos theta_j(T) = 0,  mean_j sin theta_j(T) >= cos s  (s = circular_spread_rad),  mean_j omega_j(T) = 0,
    i.e. mean_j (1 - cos(theta_j(T) - pi/2)) <= 1 - cos s, about an RMS deviation <= s that full turns
    do not trip; it cannot be met by averaging since |mean of unit vectors| = 1 only if all are equal.
    s = 0 (mean sin = 1, every episode exactly upright) is degenerate: sin has zero slope at its
    maximum (LICQ fails); over 3 seeds and the levels 0.001..1 IPOPT failed at 12 of 18 levels
    (infeasible, restoration failed, iteration limit), at sigma = 1 always, and where it converged
    at sigma = 0.1 both gains sat on their bounds.  Measured with s > 0 (5 seeds, continuation to
    sigma = 1): s = 0.05 (the default) converged at every level with every episode within 0.2 rad at
    sigma = 1 (objective 39-42 against 29-32 (N m)^2 for 'mean'); s = 0.1 left 3-10 % of the episodes
    outside (38-41 (N m)^2); s = 0.02 failed once (infeasible at sigma = 0.05; 44-47 (N m)^2).  A
    spread bound beside the raw mean, mean_j (theta_j(T) - pi/2)^2 <= s^2, gave the same as s = 0.1
    but counts a full turn as a miss.
  * Success (outcome ``task_success_fraction``): an episode within SUCCESS_TOLERANCE_RAD = 0.2 rad of
    upright, the angle taken mod 2 pi (5 pi/2 after one more turn is upright); for the swing-up at
    t = T, for the muscle pendulum at every node (held, not only ending, upright).
  * Swing-up time (outcome ``swingup_time_s``): the first time the episode-mean angle reaches
    SWINGUP_THRESHOLD_RAD = pi/4 (45 deg short of upright), linear between nodes; earlier swings of
    the pumping motion stay below it in the solutions of this task.
  * Swing-up guess 'swing': theta = -pi/2 + pi (t/T) sin(sqrt(g/l) t), an oscillation at the natural
    frequency growing towards the top; from it IPOPT reaches 29.10 (N m)^2, the lowest of 40 seeded
    random starts (others end in local minima up to 75 (N m)^2 with earlier swing-ups).
  * Muscle noise scaling: the text divides the noise "by the square of the time step length to have
    a dimensionless standard deviation".  Read literally (eps = sigma / h^2) a unit sigma kicks the
    angle by 1 rad per node, far beyond the 22 N m the muscles can give; sigma / sqrt(h) (white
    noise) gives figure 43's magnitudes at sigma = 1, W = 50000 (text / here: angle within
    +-0.2 / +-0.19 deg, inputs from -0.5 to 1 / -0.57 to 1.28, activations about 0.4 / 0.3, SEE
    forces about 400 / 316 N, fibres at 98 / 98 % of lceopt).
  * Muscle activation: eq 6.21 as printed, although its rates (146 1/s at u = 1, 62 1/s at u = 0)
    contradict Table VII's time constants, which He's eq 2.23 (the reaching task's choice) keeps.
    The inputs u = u0 + K x are unbounded (as the text), and any rate of this form changes sign
    at some negative u, below which a negative input raises the activation.  With eq 2.23 that
    happens at u = -0.34, and at W = 10 the solutions drove muscle 2 below it at 40 % of the nodes
    (activation from negative inputs, an artefact); eq 6.21 changes sign at u = -0.75, below the
    inputs the text reports (down to -0.5).  The outcome ``rate_sign_fraction`` reports the
    fraction of node inputs below that point.
  * Muscle constants: :class:`ArmParameters` (width 0.56, vmax 10 lceopt/s, damping
    0.001 Fmax s/lceopt resisting lengthening, K_SEE and K_PEE of Table VII); l_m = l0 upright, so
    both muscles are at lceopt with a slack SEE there.
  * Swing-up gains are bounded, |Kp| <= 100 N m/rad and |Kd| <= 30 N m s/rad (options; the text
    gives none).  Near sigma = 0 the objective hardly depends on the gains, and from the sigma =
    0.001 solution IPOPT's steps at sigma = 0.01 ran the gains away (Kp -10, Kd +5) into a point it
    declared infeasible; with the bounds the same step converges in 12 iterations to the optimum
    found from K = 0 (29.108 (N m)^2).  |Kp| / (m l^2) <= 139 1/s^2 and |Kd| / (m l^2) <= 42 1/s are
    already faster than the 0.17 s grid resolves.  The outcome ``gain_at_bound`` flags a solution
    that leans on a bound.
  * Muscle gains are bounded, Kp <= 100 per rad and Kd <= 10 s per rad (options; the text gives
    none).  Without them the W = 50000 continuation failed at sigma = 0.3 (restoration failed), and
    a start from arbitrary gains drifted to gains of 1e6 (a worse local minimum); the bounds keep
    the loop's natural frequency (about 50 rad/s at Kp = 100) below the activation and grid
    bandwidth.  At 600 nodes the solutions stay inside them (W = 50000, sigma = 1: Kp = 75 and 68);
    on coarser grids (200 nodes) high-W solutions lean on Kp = 100 (outcome ``gain_at_bound``).

Options: the fields of :class:`gaitstudy.tasks.options.pendulum.SwingupOptions` and
:class:`~gaitstudy.tasks.options.pendulum.MuscleOptions` (their descriptions are the reference, with
defaults and size limits).  Outcomes: see :func:`swingup_outcomes` and
:func:`muscle_outcomes`.

Trajectory file (.npz, docs/results-format.md "Other tasks"): ``t`` (N,) s; ``X`` (n_x, N) and ``U``
(n_u, N) the episode means of states and total controls; ``X_sd``, ``U_sd`` their SD across episodes
(ddof 1, zero for one episode); per episode ``X_episodes`` (n_x, N, N_s), ``U_episodes``
(n_u, N, N_s); ``U0`` (n_u, N_u) open-loop controls, ``gains`` (n_k, [Kp | Kd]), ``noise``
(N_s, N-1, 1) the realisation in rad/s^2; JSON ``header``: task, options, seed, status, success,
objective, outcomes, states, controls, gains (names).  Written to a temporary name, then renamed.
A guess file warm-starts a job of the same task and nodes (noise continuation): its episodes are
repeated cyclically to the job's N_s, missing gains start at 0.
"""

from __future__ import annotations

import json
import math
import tempfile
from collections.abc import Callable, Iterable
from functools import lru_cache
from pathlib import Path

import casadi as ca
import numpy as np

from ..model import muscles
from ..npz import write_npz
from ..ocp.stochastic import EpisodeNLP, EpisodeProblem, EpisodeSolution, Feedback, sample_noise
from .arm import ArmParameters
from .base import JobResult, TaskError
from .options import parse
from .options.pendulum import MuscleOptions, SwingupOptions

GRAVITY_M_PER_S2 = 9.81
SWINGUP_THRESHOLD_RAD = math.pi / 4
UPRIGHT = math.pi / 2
SUCCESS_TOLERANCE_RAD = 0.2  # task_success_fraction: an episode within this of upright (mod 2 pi)
SWINGUP_STATES, SWINGUP_CONTROLS = ("theta", "omega"), ("torque_nm",)
MUSCLE_STATES, MUSCLE_CONTROLS = ("theta", "omega", "a1", "a2", "lce1", "lce2"), ("u1", "u2")
SIDES = np.array([1.0, -1.0])  # s_k: muscle 1 raises theta, muscle 2 lowers it
ARM = ArmParameters()


def _no_subject(subject) -> None:
    if subject is not None:
        raise TaskError("subject: the pendulum tasks take no virtual subject")


# ------------------------------------------------------------------------------ models
@lru_cache(maxsize=8)
def swingup_dynamics(length_m: float = 0.6, mass_kg: float = 2.0) -> ca.Function:
    """xdot = f(x, u, eps) of eq 6.8 (eps in rad/s^2 on the angular acceleration)."""
    x, u, e = ca.SX.sym("x", 2), ca.SX.sym("u", 1), ca.SX.sym("eps", 1)
    acc = -GRAVITY_M_PER_S2 / length_m * ca.cos(x[0]) + u / (mass_kg * length_m ** 2) + e
    return ca.Function("swingup", [x, u, e], [ca.vertcat(x[1], acc)], ["x", "u", "eps"], ["xdot"])


def _muscle_terms(x, xdot):
    """SEE, PEE, CE forces (Fmax), fibre velocity (lceopt/s) and moment tau (N m)."""
    p = ARM
    lm = p.l0_m - SIDES * p.moment_arm_m * (x[0] - UPRIGHT)
    f_see = muscles.elastic_force(lm - x[4:6] * p.lceopt_m - p.see_slack_m, p.k_linear_fmax_per_m,
                                  p.ksee_n_per_m2 / p.fmax_n)
    f_pee = muscles.elastic_force(x[4:6] * p.lceopt_m - p.pee_slack_m, p.k_linear_fmax_per_m,
                                  p.kpee_n_per_m2 / p.fmax_n)
    v = xdot[4:6]
    f_ce = muscles.contractile_force(x[2:4], x[4:6], v, p.width, p.vmax_lceopt_per_s, p.hill_a, p.gmax)
    return f_see, f_pee, f_ce, v, p.moment_arm_m * p.fmax_n * (f_see[0] - f_see[1])


def activation_rate(u):
    """Rate (1/s) of eq 6.21 as printed: a' = (u - a) rate(u), rate = (u + 1)/T_act - 1/T_deact,
    positive for u > ACTIVATION_RATE_ZERO."""
    return (u + 1.0) / ARM.t_act_s - 1.0 / ARM.t_deact_s


ACTIVATION_RATE_ZERO = ARM.t_act_s / ARM.t_deact_s - 1.0  # -0.748


@lru_cache(maxsize=1)
def muscle_dynamics() -> ca.Function:
    """Implicit residual F(x, xdot, u, eps) of eq 6.21 (module docstring; rows unscaled)."""
    p = ARM
    x, xd, u, e = ca.SX.sym("x", 6), ca.SX.sym("xdot", 6), ca.SX.sym("u", 2), ca.SX.sym("eps", 1)
    f_see, f_pee, f_ce, v, tau = _muscle_terms(x, xd)
    g_over_l = GRAVITY_M_PER_S2 * p.mass_kg / math.sqrt(p.mass_kg * p.inertia_kg_m2)  # g / l, J = m l^2
    r = ca.vertcat(xd[0] - x[1],
                   xd[1] + g_over_l * ca.cos(x[0]) - tau / p.inertia_kg_m2 - e,
                   xd[2:4] - (u - x[2:4]) * activation_rate(u),
                   muscles.contraction_residual(f_see, f_ce, f_pee, v, p.damping_fmax_s_per_lceopt))
    return ca.Function("muscle_pendulum", [x, xd, u, e], [r], ["x", "xdot", "u", "eps"], ["r"])


@lru_cache(maxsize=1)
def muscle_signals() -> ca.Function:
    """x -> (F_SEE (2, N), tau (N m)); both depend on the state only."""
    x = ca.SX.sym("x", 6)
    f_see, _, _, _, tau = _muscle_terms(x, ca.DM.zeros(6))
    return ca.Function("muscle_signals", [x], [f_see * ARM.fmax_n, tau], ["x"], ["f_see_n", "tau_nm"])


# ------------------------------------------------------------------------------ NLPs (cached per structure)
def swingup_task_constraint(opts: SwingupOptions) -> dict:
    """The EpisodeProblem fields of ``opts.task_constraint``: 'mean' the episode mean [pi/2, 0] of
    x_j(T) (eq 6.17); 'circular_mean' mean_j omega_j(T) = 0, mean_j cos theta_j(T) = 0 and
    mean_j sin theta_j(T) >= cos s (s = circular_spread_rad), see the module docstring."""
    if opts.task_constraint == "mean":
        return {"final_mean_state": (UPRIGHT, 0.0)}
    x = ca.SX.sym("x", 2)
    unit = ca.Function("unit_vector", [x], [ca.vertcat(ca.cos(x[0]), ca.sin(x[0]))])
    return {"final_mean_state": (math.nan, 0.0), "final_mean_function": unit,
            "final_mean_bounds": ((0.0, math.cos(opts.circular_spread_rad)), (0.0, math.inf))}


@lru_cache(maxsize=16)
def swingup_nlp(opts: SwingupOptions) -> EpisodeNLP:
    """The NLP of ``opts`` (sigma, noise and guess do not change it; sigma = 0 is 1 episode, no feedback)."""
    deterministic = opts.sigma == 0
    x, u, c = ca.SX.sym("x", 2), ca.SX.sym("u", 1), ca.SX.sym("c", 0)
    cost = ca.Function("effort", [x, u, c], [0.5 * ca.sumsqr(u)])
    feedback = Feedback("none" if deterministic else opts.feedback, (0,), (1,))
    limits = np.array([opts.max_gain_p_nm_per_rad, opts.max_gain_d_nms_per_rad])[:feedback.n_gains(1)]
    problem = EpisodeProblem(
        dynamics=swingup_dynamics(opts.length_m, opts.mass_kg), cost=cost, feedback=feedback,
        nodes=opts.nodes, episodes=1 if deterministic else opts.episodes, duration_s=opts.duration_s,
        scheme=opts.scheme, quadrature="sum", initial_state=(-UPRIGHT, 0.0), **swingup_task_constraint(opts),
        state_bounds=((-3 * math.pi, -20.0), (3 * math.pi, 20.0)),
        gain_bounds=(-limits, limits),
        x_scale=(1.0, 3.0), u_scale=3.0, gain_scale=10.0, tol=opts.tol, max_iter=opts.max_iter)
    return EpisodeNLP(problem)


def _swingup_key(opts: SwingupOptions) -> SwingupOptions:
    """The options that fix the NLP (so jobs differing in sigma > 0, noise or guess share one)."""
    det = opts.sigma == 0
    return opts.model_copy(update={"sigma": 0.0 if det else 1.0, "noise": "gaussian", "initial_guess": "swing",
                                   "episodes": 1 if det else opts.episodes,
                                   "feedback": "none" if det else opts.feedback})


@lru_cache(maxsize=16)
def muscle_nlp(opts: MuscleOptions) -> EpisodeNLP:
    """The NLP of ``opts`` (sigma, weight, noise and guess are parameters or start values)."""
    deterministic = opts.sigma == 0
    x, u, c = ca.SX.sym("x", 6), ca.SX.sym("u", 2), ca.SX.sym("c", 1)
    cost = ca.Function("cost", [x, u, c], [c[0] * (x[0] - UPRIGHT) ** 2 + ca.sumsqr(u)])
    feedback = "none" if deterministic else opts.feedback
    n_gain = {"none": 0, "shared": 1, "per_actuator": 2}[feedback]
    h = opts.duration_s / (opts.nodes - 1)
    problem = EpisodeProblem(
        dynamics=muscle_dynamics(), cost=cost,
        feedback=Feedback(feedback, (0, 0), (1, 1), sign=(-1.0, 1.0), reference=(UPRIGHT, 0, 0, 0, 1, 1)),
        nodes=opts.nodes, episodes=1 if deterministic else opts.episodes, duration_s=opts.duration_s,
        scheme=opts.scheme, quadrature="integral", open_loop="constant", periodic=True,
        state_bounds=((0.0, -20.0, 0.0, 0.0, 0.5, 0.5), (math.pi, 20.0, 1.0, 1.0, 1.5, 1.5)),
        open_loop_bounds=(0.0, opts.max_open_loop_input),
        gain_bounds=(0.0, np.r_[np.full(n_gain, opts.max_gain_p_per_rad),
                                np.full(n_gain, opts.max_gain_d_s_per_rad)]),
        x_scale=1.0, u_scale=0.1, gain_scale=10.0, residual_scale=(h, h, h, h, 1.0, 1.0),
        tol=opts.tol, max_iter=opts.max_iter)
    return EpisodeNLP(problem)


def _muscle_key(opts: MuscleOptions) -> MuscleOptions:
    det = opts.sigma == 0
    return opts.model_copy(update={"sigma": 0.0 if det else 1.0, "weight": 0.0, "noise": "gaussian",
                                   "initial_guess": "upright", "episodes": 1 if det else opts.episodes,
                                   "feedback": "none" if det else opts.feedback})


# ------------------------------------------------------------------------------ guesses and files
def swingup_guess(opts: SwingupOptions, nlp: EpisodeNLP, kind: str, seed: int):
    """(X, U0, gains) of ``kind``: 'swing' (module docstring) or 'random' (theta, omega, u0 uniform in
    [-3, 3], numpy generator seeded by ``seed``)."""
    t = np.linspace(0.0, opts.duration_s, opts.nodes)
    if kind == "random":
        rng = np.random.default_rng(seed)
        X = rng.uniform(-3.0, 3.0, (2, opts.nodes, nlp.Ns))
        return X, rng.uniform(-3.0, 3.0, (1, opts.nodes)), np.zeros(nlp.nk)
    w = math.sqrt(GRAVITY_M_PER_S2 / opts.length_m)
    amp = math.pi * t / opts.duration_s
    theta = -UPRIGHT + amp * np.sin(w * t)
    omega = math.pi / opts.duration_s * np.sin(w * t) + amp * w * np.cos(w * t)
    X = np.repeat(np.vstack([theta, omega])[:, :, None], nlp.Ns, axis=2)
    return X, np.zeros((1, opts.nodes)), np.zeros(nlp.nk)


def muscle_guess(opts: MuscleOptions, nlp: EpisodeNLP, kind: str, seed: int):
    """(X, U0, gains) of ``kind``: 'upright' (at rest upright, a = 0, lce = 1, u0 = 0, K = 0) or
    'random' (theta within 0.05 rad of upright, a and u0 in [0, 0.2], lce in [0.95, 1.05], gains in
    [0, 10], seeded by ``seed``)."""
    X = np.zeros((6, opts.nodes, nlp.Ns))
    X[0], X[4:6] = UPRIGHT, 1.0
    if kind == "upright":
        return X, np.zeros((2, 1)), np.zeros(nlp.nk)
    rng = np.random.default_rng(seed)
    X[0] += rng.uniform(-0.05, 0.05, X[0].shape)
    X[2:4] = rng.uniform(0.0, 0.2, X[2:4].shape)
    X[4:6] = rng.uniform(0.95, 1.05, X[4:6].shape)
    return X, rng.uniform(0.0, 0.2, (2, 1)), rng.uniform(0.0, 10.0, nlp.nk)


def load_trajectory(path) -> dict:
    """All arrays of a pendulum trajectory file plus its parsed ``header``."""
    with np.load(Path(path), allow_pickle=False) as data:
        out = {k: np.asarray(data[k]) for k in data.files if k != "header"}
        out["header"] = json.loads(str(data["header"]))
    return out


def guess_from_file(path, task: str, nlp: EpisodeNLP):
    """(X, U0, gains) for ``nlp`` from a saved trajectory of ``task``: episodes repeated cyclically to
    N_s, gains the file's where the structure matches, else 0.  TaskError if it does not fit."""
    try:
        data = load_trajectory(path)
        header, X = data["header"], data["X_episodes"]
        if header.get("task") != task:
            raise ValueError(f"it is a {header.get('task')!r} trajectory")
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise TaskError(f"task guess '{path}' is not a readable {task} trajectory: {err}") from err
    if X.shape[:2] != (nlp.nx, nlp.N):
        raise TaskError(f"task guess '{path}': {X.shape[1]} nodes, but option 'nodes' is {nlp.N}")
    X = X[:, :, np.arange(nlp.Ns) % X.shape[2]]
    gains = data["gains"] if data["gains"].size == nlp.nk else np.zeros(nlp.nk)
    return X, data["U0"], gains


def _writer(arrays: dict, header: dict) -> Callable[[Path], Path]:
    def save(path) -> Path:
        return write_npz(path, json.dumps(header), **arrays)
    return save


def _arrays(sol: EpisodeSolution, nlp: EpisodeNLP, noise: np.ndarray) -> dict:
    ddof = 1 if nlp.Ns > 1 else 0
    return {"t": np.linspace(0.0, nlp.problem.duration_s, nlp.N), "X": sol.X.mean(axis=2),
            "U": sol.U.mean(axis=2), "X_sd": sol.X.std(axis=2, ddof=ddof), "U_sd": sol.U.std(axis=2, ddof=ddof),
            "X_episodes": sol.X, "U_episodes": sol.U, "U0": sol.U0, "gains": sol.gains, "noise": noise}


# ------------------------------------------------------------------------------ outcomes
def crossing_time(t: np.ndarray, y: np.ndarray, level: float) -> float:
    """First time y reaches ``level`` from below, linear between samples (NaN if never)."""
    above = np.flatnonzero(y >= level)
    if above.size == 0:
        return math.nan
    i = above[0]
    if i == 0:
        return float(t[0])
    return float(t[i - 1] + (level - y[i - 1]) / (y[i] - y[i - 1]) * (t[i] - t[i - 1]))


def upright_deviation(theta) -> np.ndarray:
    """theta - pi/2 wrapped to [-pi, pi) (rad): an episode at 5 pi/2, one turn further, is upright."""
    return np.mod(np.asarray(theta, dtype=float) - UPRIGHT + math.pi, 2 * math.pi) - math.pi


def _gains(sol: EpisodeSolution, n_act: int) -> tuple[np.ndarray, np.ndarray]:
    """(Kp, Kd) per actuator (zeros without feedback)."""
    k = sol.gains
    if k.size == 0:
        return np.zeros(n_act), np.zeros(n_act)
    half = k.size // 2
    return np.broadcast_to(k[:half], (n_act,)), np.broadcast_to(k[half:], (n_act,))


def _at_bound(nlp: EpisodeNLP, gains) -> float:
    """1.0 if a gain lies within 0.1 % of the bound range of one of its finite bounds, else 0.0."""
    lo, hi = (np.broadcast_to(np.asarray(b, float), (nlp.nk,)) for b in nlp.problem.gain_bounds)
    span = np.where(np.isfinite(hi - lo), hi - lo, 1.0)
    near = (np.abs(gains - lo) < 1e-3 * span) | (np.abs(hi - gains) < 1e-3 * span)
    return float(near.any())


def _max_real_eig(nlp: EpisodeNLP, x, u0, gains) -> float:
    return float(np.max(np.linalg.eigvals(nlp.closed_loop_matrix(x, u0, gains)).real))


def _eig_at_rest(nlp: EpisodeNLP, x_guess, u0, gains) -> float:
    """_max_real_eig at the closed loop's rest state near x_guess (NaN if Newton finds none)."""
    try:
        rest = nlp.equilibrium(x_guess, u0, gains)
    except RuntimeError:
        return math.nan
    return _max_real_eig(nlp, rest, u0, gains)


def swingup_outcomes(sol: EpisodeSolution, nlp: EpisodeNLP) -> dict:
    """Scalars of a swing-up (SD across episodes with ddof 1; 0 for one episode):

    swingup_time_s                 first time the mean angle reaches pi/4 rad (module docstring)
    final_angle_mean_rad, final_angle_sd_rad, final_velocity_sd_rad_per_s   at t = T
    angle_sd_mean_rad              SD of theta across episodes, mean over the nodes
    control_sd_mean_nm, control_sd_max_nm   SD of the torque across episodes, mean and max over nodes
    control_peak_nm                max |u| over nodes and episodes
    effort_nm2                     the objective of eq 6.14
    gain_p_nm_per_rad, gain_d_nms_per_rad   Kp, Kd (0 without feedback)
    gain_at_bound                  1 if a gain sits on one of its bounds, else 0
    closed_loop_max_real_eig_per_s max real part of the eigenvalues of the closed loop linearised at
                                   the upright position [pi/2, 0] (< 0: the feedback stabilises it)
    task_success_fraction          fraction of episodes with |theta_j(T) - pi/2| <= SUCCESS_TOLERANCE_RAD
                                   (0.2 rad), the difference wrapped to [-pi, pi) (upright_deviation)
    """
    t = np.linspace(0.0, nlp.problem.duration_s, nlp.N)
    ddof = 1 if nlp.Ns > 1 else 0
    theta, omega, u = sol.X[0], sol.X[1], sol.U[0]
    kp, kd = _gains(sol, 1)
    return {
        "swingup_time_s": crossing_time(t, theta.mean(axis=1), SWINGUP_THRESHOLD_RAD),
        "final_angle_mean_rad": float(theta[-1].mean()),
        "final_angle_sd_rad": float(theta[-1].std(ddof=ddof)),
        "final_velocity_sd_rad_per_s": float(omega[-1].std(ddof=ddof)),
        "angle_sd_mean_rad": float(theta.std(axis=1, ddof=ddof).mean()),
        "control_sd_mean_nm": float(u.std(axis=1, ddof=ddof).mean()),
        "control_sd_max_nm": float(u.std(axis=1, ddof=ddof).max()),
        "control_peak_nm": float(np.abs(u).max()),
        "effort_nm2": sol.objective,
        "gain_p_nm_per_rad": float(kp[0]),
        "gain_d_nms_per_rad": float(kd[0]),
        "gain_at_bound": _at_bound(nlp, sol.gains),
        "closed_loop_max_real_eig_per_s": _max_real_eig(nlp, np.array([UPRIGHT, 0.0]), sol.U0[:, -1], sol.gains),
        "task_success_fraction": float((np.abs(upright_deviation(theta[-1])) <= SUCCESS_TOLERANCE_RAD).mean()),
    }


def muscle_outcomes(sol: EpisodeSolution, nlp: EpisodeNLP) -> dict:
    """Scalars of a muscle-pendulum solution:

    u0_muscle1, u0_muscle2        open-loop inputs (muscle 1 raises theta)
    cocontraction_u0              min(u0_1, u0_2): the input both muscles get
    cocontraction_index           2 min(u0) / (u0_1 + u0_2) (eq 6.34 for constant inputs; NaN if both 0)
    activation_cocontraction_index   eq 6.34 on the activations: 2 sum min(a1, a2) / sum (a1 + a2)
    activation_mean_1, activation_mean_2, see_force_mean_n (both muscles), torque_sd_nm
    angle_sd_deg, angle_mean_deviation_deg   theta - 90 deg over all nodes and episodes
    deviation_rad2_s, effort_s    integral of (theta - pi/2)^2 and of u1^2 + u2^2 (episode means)
    input_min, rate_sign_fraction   smallest total input u, fraction of node inputs below
                                  ACTIVATION_RATE_ZERO (where eq 6.21's rate changes sign)
    gain_p_1_per_rad, gain_p_2_per_rad, gain_d_1_s_per_rad, gain_d_2_s_per_rad   (0 without feedback)
    gain_at_bound                 1 if a gain sits on one of its bounds (the lower bound 0 included)
    closed_loop_max_real_eig_per_s   of the noise-free closed loop linearised at its equilibrium near
                                     the time-mean state (the posture the pendulum is held at; NaN
                                     if Newton finds none)
    task_success_fraction         fraction of episodes held upright: |theta_j(n) - pi/2| <=
                                  SUCCESS_TOLERANCE_RAD (0.2 rad) at every node n
    """
    X, U, h = sol.X, sol.U, nlp.problem.step_s
    u0 = sol.U0[:, 0]
    a = X[2:4]
    f_see, tau = (np.asarray(v) for v in muscle_signals().map(nlp.N * nlp.Ns)(X.reshape(6, -1, order="F")))
    kp, kd = _gains(sol, 2)
    deviation = X[0, 1:] - UPRIGHT
    total = u0.sum()
    return {
        "u0_muscle1": float(u0[0]), "u0_muscle2": float(u0[1]),
        "cocontraction_u0": float(u0.min()),
        "cocontraction_index": float(2 * u0.min() / total) if total > 0 else math.nan,
        "activation_cocontraction_index": (float(2 * np.minimum(a[0], a[1]).sum() / a.sum()) if a.sum() > 0
                                           else math.nan),
        "activation_mean_1": float(a[0].mean()), "activation_mean_2": float(a[1].mean()),
        "see_force_mean_n": float(f_see.mean()), "torque_sd_nm": float(tau.std()),
        "angle_sd_deg": float(np.degrees(X[0].std())),
        "angle_mean_deviation_deg": float(np.degrees(X[0].mean() - UPRIGHT)),
        "deviation_rad2_s": float((deviation ** 2).sum(axis=0).mean() * h),
        "effort_s": float((U[:, 1:] ** 2).sum(axis=(0, 1)).mean() * h),
        "input_min": float(U.min()), "rate_sign_fraction": float((U < ACTIVATION_RATE_ZERO).mean()),
        "gain_p_1_per_rad": float(kp[0]), "gain_p_2_per_rad": float(kp[1]),
        "gain_d_1_s_per_rad": float(kd[0]), "gain_d_2_s_per_rad": float(kd[1]),
        "gain_at_bound": _at_bound(nlp, sol.gains),
        "closed_loop_max_real_eig_per_s": _eig_at_rest(nlp, X.mean(axis=(1, 2)), sol.U0, sol.gains),
        "task_success_fraction": float((np.abs(upright_deviation(X[0])).max(axis=0) <= SUCCESS_TOLERANCE_RAD).mean()),
    }


# ------------------------------------------------------------------------------ the tasks
def _noise(opts, nlp: EpisodeNLP, seed: int, scale: float) -> np.ndarray:
    """sigma xi (rad/s^2) for the NLP's episodes; zeros when deterministic."""
    xi = sample_noise(seed, nlp.Ns, nlp.N - 1, 1, opts.noise)
    return opts.sigma * scale * xi


def _result(task: str, opts, seed: int, nlp: EpisodeNLP, sol: EpisodeSolution, noise, start: str,
            outcomes: dict, terms: dict, weights: dict) -> JobResult:
    header = {"task": task, "options": opts.model_dump(mode="json"), "seed": seed, "status": sol.status,
              "success": sol.success, "objective": sol.objective, "outcomes": outcomes,
              "states": list(SWINGUP_STATES if task == "swingup" else MUSCLE_STATES),
              "controls": list(SWINGUP_CONTROLS if task == "swingup" else MUSCLE_CONTROLS),
              "gains": _gain_names(nlp)}
    attempt = {"guess": start, "status": sol.status, "objective": sol.objective, "iterations": sol.iterations,
               "wall_time_s": sol.wall_time_s}
    solver = {"name": "ipopt", "casadi_version": ca.__version__, "hessian": "exact", "linear_solver": "mumps",
              "tol": nlp.problem.tol, "max_iter": nlp.problem.max_iter, "scheme": nlp.problem.scheme,
              "nodes": nlp.N, "episodes": nlp.Ns, "variables": nlp.size, "constraints": nlp.n_constraints,
              "build_time_s": nlp.build_time_s, "seed": seed}
    return JobResult(status=sol.status, success=sol.success, iterations=sol.iterations,
                     wall_time_s=sol.wall_time_s, objective=sol.objective, terms=terms, weights=weights,
                     outcomes=outcomes, attempts=[attempt], solver=solver,
                     save=_writer(_arrays(sol, nlp, noise), header))


def _gain_names(nlp: EpisodeNLP) -> list:
    if nlp.nk == 0:
        return []
    suffix = [""] if nlp.nk == 2 else [f"_{i + 1}" for i in range(nlp.nk // 2)]
    return [f"kp{s}" for s in suffix] + [f"kd{s}" for s in suffix]


def solve_swingup(options: dict, seed: int, guess: Path | None = None, subject: dict | None = None,
                  random_start: bool = False) -> JobResult:
    """Swing-up of section 6.3 with the noise realisation of ``seed``, warm-started from ``guess`` (a
    trajectory file of this task) or options['initial_guess'] ('random' if ``random_start``)."""
    _no_subject(subject)
    opts = parse(SwingupOptions, options)
    nlp = swingup_nlp(_swingup_key(opts))
    if guess is not None:
        start, source = guess_from_file(guess, "swingup", nlp), str(guess)
    else:
        source = "random" if random_start else opts.initial_guess
        start = swingup_guess(opts, nlp, source, seed)
    noise = _noise(opts, nlp, seed, 1.0)
    sol = nlp.solve(nlp.pack(*start), noise)
    out = swingup_outcomes(sol, nlp) if sol.success else {}
    return _result("swingup", opts, seed, nlp, sol, noise, source, out, {"effort": sol.objective}, {"effort": 1.0})


def solve_muscle_pendulum(options: dict, seed: int, guess: Path | None = None,
                          subject: dict | None = None, random_start: bool = False) -> JobResult:
    """Muscle pendulum of section 6.4 with the noise realisation of ``seed``, warm-started from
    ``guess`` or options['initial_guess'] ('random' if ``random_start``)."""
    _no_subject(subject)
    opts = parse(MuscleOptions, options)
    nlp = muscle_nlp(_muscle_key(opts))
    if guess is not None:
        start, source = guess_from_file(guess, "muscle_pendulum", nlp), str(guess)
    else:
        source = "random" if random_start else opts.initial_guess
        start = muscle_guess(opts, nlp, source, seed)
    noise = _noise(opts, nlp, seed, 1.0 / math.sqrt(nlp.problem.step_s))
    sol = nlp.solve(nlp.pack(*start), noise, [opts.weight])
    out = muscle_outcomes(sol, nlp) if sol.success else {}
    terms = {"deviation": out.get("deviation_rad2_s", math.nan), "effort": out.get("effort_s", math.nan)}
    return _result("muscle_pendulum", opts, seed, nlp, sol, noise, source, out, terms,
                   {"deviation": opts.weight, "effort": 1.0})


# ------------------------------------------------------------------------------ studies
def noise_continuation(solve: Callable, options: dict, sigmas: Iterable[float], seed: int,
                       folder: Path | str, guess: Path | None = None) -> list[tuple[float, JobResult, Path]]:
    """Solve ``solve`` (solve_swingup or solve_muscle_pendulum) at sigma = 0 and then at each of
    ``sigmas`` in increasing order, each level warm-started from the trajectory file of the last level
    that succeeded (the first from ``guess`` or the initial guess), as sections 6.3 and 6.4 do.
    Files are written to ``folder``/sigma_<value>.npz.  Returns (sigma, result, file) per level."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    levels = [0.0] + sorted(float(s) for s in sigmas if s > 0)
    chain = []
    for sigma in levels:
        result = solve({**options, "sigma": sigma}, seed, guess)
        path = result.save(folder / f"sigma_{sigma:g}.npz")
        chain.append((sigma, result, path))
        if result.success:
            guess = path
    return chain


TEXT_SIGMAS = (0.001, 0.01, 0.05, 0.1, 0.5, 1.0)


def convergence_table(episodes: Iterable[int] = (1, 2, 5, 10, 20, 30, 50, 100), seeds: Iterable[int] = range(10),
                      sigma: float = 1.0, levels: Iterable[float] = TEXT_SIGMAS, options: dict | None = None,
                      folder: Path | str | None = None) -> list[dict]:
    """The convergence analysis of section 6.3 (figure 40): the swing-up objective at noise ``sigma``
    for each number of episodes N_s, solved once per noise seed through the noise continuation
    (``levels`` up to ``sigma``).  One row per N_s: runs, successes, objective mean, SD (ddof 1), min and
    max over the successful seeds (N m)^2, the change of the mean relative to the largest N_s (%),
    and the per-seed objectives (NaN for a failed seed)."""
    levels = [s for s in levels if s <= sigma]
    if sigma not in levels:
        levels.append(sigma)
    work = tempfile.TemporaryDirectory() if folder is None else None
    root = Path(work.name if work else folder)
    rows = []
    try:
        for n in episodes:
            values = []
            for seed in seeds:
                chain = noise_continuation(solve_swingup, {**(options or {}), "episodes": n}, levels, seed,
                                           root / f"episodes_{n}" / f"seed_{seed}")
                last = chain[-1][1]
                values.append(last.objective if last.success else math.nan)
            ok = np.array([v for v in values if not math.isnan(v)])
            rows.append({"episodes": n, "runs": len(values), "successes": int(ok.size),
                         "objective_mean_nm2": float(ok.mean()) if ok.size else math.nan,
                         "objective_sd_nm2": float(ok.std(ddof=1)) if ok.size > 1 else math.nan,
                         "objective_min_nm2": float(ok.min()) if ok.size else math.nan,
                         "objective_max_nm2": float(ok.max()) if ok.size else math.nan,
                         "objectives_nm2": values})
    finally:
        if work:
            work.cleanup()
    reference = rows[-1]["objective_mean_nm2"] if rows else math.nan
    for row in rows:
        row["change_vs_largest_percent"] = 100.0 * (row["objective_mean_nm2"] - reference) / reference
    return rows
