"""The gait NLP: a solver built once per :class:`~.structure.NLPStructure` (``BuiltNLP``, which holds
no model and no problem), and the pure functions that give one job's numbers to it.

NLP parameters P (so one built solver serves every job of the same structure):
  model (the model's p: subject, muscles, prosthesis, alignment) | speed (m/s) | weights (one per
  weighted term) | upper_bounds (one per constrained term) | track_mean, track_sd (K x N, column-major;
  K the model's tracked signals, ``CollocationSpec.n_tracked``: 10 planar) | duration_mean, duration_sd (s)
Constraints g: the dynamics residual at every collocation point, each row multiplied by
``residual_row_scale`` (so IPOPT sees O(1) numbers); the trapezoid integration defects; J_t - eps_t <= 0
per constrained term.  IPOPT's variables are z / ``variable_scale``.  The model (any
`model.interface.GaitModel`) lends its Functions; its `CollocationSpec` (row and variable scales,
forward coordinate, mirror maps, joint-angle and activation ranges, point output sizes) is kept in
the structure, so nothing here is specific to one model.  The point
function (dynamics + the outputs the objective needs) is one SX Function of one point; IPOPT's gradient,
Jacobian and Hessian are assembled from its derivative blocks mapped over the points
(``point_blocks``).

Per job (pure functions of structure, model and problem): :func:`parameter_vector` (P),
:func:`variable_bounds` (bounds on z), :func:`constraint_bounds`; :func:`run_ipopt` solves.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .. import interrupt, metabolics
from ..model.interface import CollocationSpec, GaitModel
from ..model.parameter_vector import ParameterLayout
from . import objectives, point_blocks
from .problem import GaitProblem
from .solution import SIGNALS
from .structure import MetabolicMuscles, NLPStructure, model_part, structure_of
from .tracking import TrackingData, reference_data
from .transcription import DecisionLayout, Periodicity, collocate, collocation_phases, cycle_fraction

NOMINAL_CYCLE_S = 1.14
XDOT_SCALE = 1.0  # xdot (trapezoid derivatives) scaled as the states


def point_output_rows(s: NLPStructure) -> tuple:
    """Rows of Q at a point: GRF (BW) | joint moments | metabolic rate."""
    return tuple(s.collocation.point_output_rows) + (1,)


def residual_row_scale(spec: CollocationSpec, step_s: float) -> np.ndarray:
    """Multiplier per residual row that makes each row read as a state increment over one nominal
    step h (s): the model's ``CollocationSpec.residual_row_scale`` (for the planar model, which
    depends on the actuation only: `gait2d.planar_collocation_spec`)."""
    return spec.residual_row_scale(step_s)


def metabolic_properties(p) -> tuple[metabolics.MuscleProperties, list[int]]:
    """Properties of the muscles present (Fmax > 0; a prosthesis removes some) from a model vector
    p, and their indices in the planar layout.MUSCLES; fast-twitch fractions from Table I."""
    muscles = MetabolicMuscles.of(p)
    return muscles.properties(), list(muscles.present)


def body_mass(blocks: dict):
    """Total mass (kg) from the segment blocks of p: trunk + 2 (thigh + shank + foot)."""
    return blocks["trunk_mass"] + 2 * (blocks["thigh_mass"] + blocks["shank_mass"] + blocks["foot_mass"])


def parameter_layout(s: NLPStructure) -> ParameterLayout:
    """The blocks of P (module docstring)."""
    k = s.collocation.n_tracked * s.nodes
    return ParameterLayout((("model", s.np), ("speed", 1), ("weights", len(s.weighted)),
                            ("upper_bounds", len(s.constrained)), ("track_mean", k), ("track_sd", k),
                            ("duration_mean", 1), ("duration_sd", 1)))


def decision_layout(s: NLPStructure) -> DecisionLayout:
    return DecisionLayout(s.nx, s.nu, s.nodes, s.scheme == "trapezoid")


def variable_scale(s: NLPStructure) -> np.ndarray:
    """Typical magnitude of each decision variable (IPOPT sees z / scale): the model's state scale
    (``CollocationSpec.state_scale``), 1 for controls and the duration."""
    x = np.array(s.collocation.state_scale, dtype=float)
    n = s.nodes
    return decision_layout(s).pack(np.tile(x[:, None], n), np.ones((s.nu, n)),
                                   np.tile(x[:, None], n) * XDOT_SCALE, 1.0)


@dataclass
class NlpResult:
    """Raw outcome of one IPOPT run; ``stats`` the solver's timing and counter statistics."""

    z: np.ndarray
    objective: float
    status: str
    success: bool
    iterations: int
    wall_time_s: float
    terms: dict
    stats: dict


@dataclass(frozen=True)
class BuiltNLP:
    """The compiled NLP of one structure: IPOPT (``solver``, on z / variable_scale) and the Functions
    ``terms(z, P)`` and ``signals(z, P)``.  Holds no model and no problem; made by :func:`build` or
    loaded from disk (``nlp_store``, then ``loaded``); ``setup_s`` the time that took (s)."""

    structure: NLPStructure
    solver: ca.Function
    term_function: ca.Function
    signal_function: ca.Function
    setup_s: float
    loaded: bool = False

    def __repr__(self) -> str:
        return f"BuiltNLP({self.structure.digest[:12]}, nodes={self.structure.nodes}, loaded={self.loaded})"

    @property
    def decision(self) -> DecisionLayout:
        return decision_layout(self.structure)

    @property
    def periodicity(self) -> Periodicity:
        return Periodicity.of(self.structure.collocation, self.structure.cycle == "half")

    @property
    def params(self) -> ParameterLayout:
        return parameter_layout(self.structure)

    @property
    def n_dynamics(self) -> int:
        """Equality rows: residuals at every point (and the trapezoid defects)."""
        s = self.structure
        return s.nx * s.nodes * (2 if s.scheme == "trapezoid" else 1)

    @property
    def n_constraints(self) -> int:
        return self.n_dynamics + len(self.structure.constrained)


# ---------------------------------------------------------------------------------- building
def build(structure: NLPStructure, model: GaitModel) -> BuiltNLP:
    """Build the NLP of ``structure``; ``model`` (any model of that structure) only lends its
    symbolic Functions and is not kept.  IPOPT's derivatives come from per-point blocks
    (``point_blocks``); ``solver.compile``: those blocks as cached C."""
    if model_part(model) != structure.model_part:
        raise ValueError("build: the model does not have the structure's model part")
    start = time.perf_counter()
    s, n = structure, structure.nodes
    decision, params = decision_layout(s), parameter_layout(s)
    periodicity = Periodicity.of(s.collocation, s.cycle == "half")
    point = _point_function(s, model)
    sizes = (point.size1_out(0), point.size1_out(1))
    x, P = ca.MX.sym("x", decision.size), ca.MX.sym("P", params.size)
    F, Q = ca.MX.sym("F", sizes[0], n), ca.MX.sym("Q", sizes[1], n)
    objective, g, inputs, _ = _transcribe(s, periodicity, variable_scale(s) * x, P, F, Q)
    ell = ca.Function("ell", [x, P, F, Q], [objective, g, inputs])  # IPOPT works on z / variable_scale
    solver = point_blocks.ipopt_solver("gait", ell, point, n, params.slices()["model"], s.solver)

    z = ca.MX.sym("z", decision.size)
    par = params.unpack(P)
    _, _, inputs, terms = _transcribe(s, periodicity, z, P, F, Q)
    names = list(terms)
    terms_of = ca.Function("terms_of", [z, P, F, Q], [terms[t] for t in names])
    term_function = ca.Function("terms", [z, P], point_blocks.at_points(terms_of, point, z, P, inputs, par["model"]),
                                ["z", "P"], names)
    Xc, Xdc, Uc = inputs[:s.nx, :], inputs[s.nx:2 * s.nx, :], inputs[2 * s.nx:, :]
    outputs = model.outputs.map(n)(Xc, Xdc, Uc, par["model"])
    wanted = [k for k in SIGNALS if k in model.output_names]
    (a0, a1), (v0, v1) = s.collocation.joint_angles, s.collocation.joint_velocities
    signal_function = ca.Function(
        "signals", [z, P],
        [Xc[a0:a1, :], Xc[v0:v1, :], Uc]
        + [outputs[model.output_names.index(k)] for k in wanted],
        ["z", "P"], ["joint_angles", "joint_velocities", "controls"] + wanted)
    return BuiltNLP(s, solver, term_function, signal_function, time.perf_counter() - start)


def _transcribe(s: NLPStructure, periodicity: Periodicity, z, P, F, Q):
    """(objective, g, point inputs, terms) of the NLP at ``z``, given the point outputs F (residuals,
    unscaled) and Q (GRF, joint moments, metabolic rate) at every point (``_point_function``); the point
    inputs are [x; xdot; u] per point (one column each)."""
    par = parameter_layout(s).unpack(P)
    X, U, V, T = decision_layout(s).unpack(z)
    Xc, Xdc, Uc, extra = collocate(s, periodicity, X, U, V, T, par["speed"])
    grf, moments, edot = ca.vertsplit(Q, list(np.cumsum((0,) + point_output_rows(s))))
    terms = _terms(s, periodicity, X, U, Uc, Xc, grf, moments, edot, T, par)
    step = NOMINAL_CYCLE_S * cycle_fraction(s.cycle) / s.nodes
    constraints = [ca.vec(F * residual_row_scale(s.collocation, step))] + extra
    constraints += [terms[t] - par["upper_bounds"][i] for i, t in enumerate(s.constrained)]
    objective = sum(par["weights"][i] * terms[t] for i, t in enumerate(s.weighted)) if s.weighted else 0
    return objective, ca.vertcat(*constraints), ca.vertcat(Xc, Xdc, Uc), terms


def _point_function(s: NLPStructure, model: GaitModel) -> ca.Function:
    """(y, p) -> (F, Q) at one point, y = [x; xdot; u]: the residual f(x, xdot, u, p) (unscaled) and
    Q = [GRF (BW); joint moments (N m); metabolic rate (W)]."""
    y, p = ca.SX.sym("y", 2 * model.nx + model.nu), ca.SX.sym("p", model.np)
    x, xdot, u = y[:model.nx], y[model.nx:2 * model.nx], y[2 * model.nx:]
    out = model.outputs(x=x, xdot=xdot, u=u, p=p)
    edot = _metabolic_rate(s, u, out) if s.metabolic_muscles is not None else ca.SX(0)
    Q = ca.vertcat(out["grf_bw"], out["joint_moments"], edot)
    if Q.shape[0] != sum(point_output_rows(s)):
        raise ValueError(f"point outputs: {Q.shape[0]} rows, expected {point_output_rows(s)}")
    return ca.Function("point", [y, p], [model.dynamics(x, xdot, u, p), Q])


def _metabolic_rate(s: NLPStructure, u, out):
    """Whole-body rate (W) of the smooth metabolic model over the muscles present, with the muscle
    properties of the structure compiled in."""
    pick = list(s.metabolic_muscles.present)
    rate = metabolics.smooth_function(s.metabolic_model, s.metabolic_muscles.properties(), s.metabolic_epsilon)
    edot = rate(u[pick], out["activations"][pick], out["lce_m"][pick], out["vce_m_per_s"][pick],
                out["ce_forces"][pick], out["force_length"][pick])
    return ca.sum1(edot)


def _terms(s: NLPStructure, periodicity, X, U, Uc, Xc, grf, moments, edot, T, par) -> dict:
    """Symbolic value of every term of the structure."""
    n = s.nodes
    interval = T * cycle_fraction(s.cycle)
    out = {}
    for term in s.terms:
        if term == "tracking":
            spec = s.collocation
            signals = ca.vertcat(Xc[list(spec.tracked_states), :], grf[list(spec.tracked_grf_rows), :])
            mean = ca.reshape(par["track_mean"], spec.n_tracked, n)
            sd = ca.reshape(par["track_sd"], spec.n_tracked, n)
            out[term] = objectives.tracking(signals, mean, sd, T, par["duration_mean"], par["duration_sd"])
        elif term == "effort":
            if s.effort_of == "activations":
                a0, a1 = s.collocation.activations
                out[term] = objectives.effort(Xc[a0:a1, :])
            elif s.collocation.effort_weights:
                out[term] = objectives.weighted_effort(Uc, s.collocation.effort_weights)
            else:
                out[term] = objectives.effort(Uc)
        elif term == "trunk":
            out[term] = objectives.squared_sums(Xc, s.collocation.trunk_velocity_pairs, interval / n)
        elif term == "shoulder":
            out[term] = objectives.squared_states(Xc, s.collocation.shoulder_states, interval / n)
        elif term == "asymmetry":
            out[term] = objectives.asymmetry(moments, interval / n)
        elif term == "regularisation":
            x_next = ca.horzcat(X[:, 1:], periodicity.forward(X[:, 0], par["speed"] * interval))
            u_next = ca.horzcat(U[:, 1:], periodicity.next_control(U[:, 0]))
            out[term] = objectives.regularisation(X[1:, :], x_next[1:, :], U, u_next)
        elif term == "metabolic":
            mass = body_mass(ParameterLayout.default().unpack(par["model"]))  # planar p (3D: refused)
            speed = par["speed"] if s.metabolic_per == "distance" else 1.0
            out[term] = objectives.metabolic(edot, mass, speed)
    return out


# ---------------------------------------------------------------------------------- one job's numbers
def check_structure(nlp: BuiltNLP, model: GaitModel, problem: GaitProblem) -> None:
    """Raise ValueError unless ``nlp`` was built for the structure of (model, problem)."""
    if structure_of(model, problem).digest != nlp.structure.digest:
        raise ValueError("the NLP was built for another structure than this model and problem")


def parameter_vector(nlp: BuiltNLP, model: GaitModel, problem: GaitProblem, speed: float | None = None,
                     weights: dict | None = None, upper_bounds: dict | None = None,
                     tracking: TrackingData | None = None, p: np.ndarray | None = None) -> np.ndarray:
    """P for one job: ``p`` (default model.p0); ``speed`` (default problem.speed_m_per_s); problem.weights and
    problem.upper_bounds updated by ``weights`` and ``upper_bounds``; the model's tracking reference
    (Winter's data for the planar model) at the collocation phases unless ``tracking`` is given."""
    check_structure(nlp, model, problem)
    weights = {**problem.weights, **(weights or {})}
    upper_bounds = {**problem.upper_bounds, **(upper_bounds or {})}
    reference = nlp.structure.collocation.tracking_reference  # "": the model tracks nothing
    data = tracking or (reference_data(reference, collocation_phases(problem)) if reference else None)
    values = {
        "model": model.p0 if p is None else p,
        "speed": problem.speed_m_per_s if speed is None else speed,
        "weights": [weights[t] for t in nlp.structure.weighted],
        "upper_bounds": [upper_bounds[t] for t in nlp.structure.constrained],
        "track_mean": data.mean.T.ravel(order="F") if data else [],
        "track_sd": data.sd.T.ravel(order="F") if data else [],
        "duration_mean": data.duration_s if data else 0.0,
        "duration_sd": data.duration_sd_s if data else 0.0,
    }
    layout_ = nlp.params
    P = np.zeros(layout_.size)
    for name, sl in layout_.slices().items():
        P[sl] = values[name]
    return P


def point_bounds(model: GaitModel, problem: GaitProblem, p: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
    """(x lower, x upper, u lower, u upper) at one point: the model's bounds (for ``p``, default
    model.p0), problem.bounds override by name (KeyError for a name that is neither a state nor a
    control)."""
    xlo, xhi = model.state_bounds(p)
    ulo, uhi = model.control_bounds()
    for name, (lo, hi) in problem.bounds.items():
        if name in model.state_names:
            i = model.state_names.index(name)
            xlo[i], xhi[i] = lo, hi
        elif name in model.control_names:
            i = model.control_names.index(name)
            ulo[i], uhi[i] = lo, hi
        else:
            raise KeyError(f"bounds: unknown state or control {name!r}")
    return xlo, xhi, ulo, uhi


def variable_bounds(nlp: BuiltNLP, model: GaitModel, problem: GaitProblem,
                    p: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Bounds on z: the model's state and control bounds for ``p`` (problem.bounds override by name)
    at every point, the forward coordinate (hip x, pelvis_tx) at point 0 pinned to 0, the duration
    fixed or within duration_bounds_s."""
    check_structure(nlp, model, problem)
    n = problem.nodes
    xlo, xhi, ulo, uhi = point_bounds(model, problem, p)
    Xlo, Xhi = np.tile(xlo[:, None], n), np.tile(xhi[:, None], n)
    forward = nlp.structure.collocation.forward_index
    Xlo[forward, 0] = Xhi[forward, 0] = 0.0
    vlo = np.full((model.nx, n), -np.inf)
    tlo, thi = ((problem.duration_s, problem.duration_s) if problem.duration_s is not None
                else problem.duration_bounds_s)
    lo = nlp.decision.pack(Xlo, np.tile(ulo[:, None], n), vlo, tlo)
    hi = nlp.decision.pack(Xhi, np.tile(uhi[:, None], n), -vlo, thi)
    return lo, hi


def constraint_bounds(nlp: BuiltNLP) -> tuple[np.ndarray, np.ndarray]:
    """Equality rows = 0, term constraints J_t - eps_t <= 0."""
    lo = np.zeros(nlp.n_constraints)
    hi = np.zeros(nlp.n_constraints)
    lo[nlp.n_dynamics:] = -np.inf
    return lo, hi


def run_ipopt(nlp: BuiltNLP, z0: np.ndarray, P: np.ndarray, bounds: tuple[np.ndarray, np.ndarray]) -> NlpResult:
    """Run IPOPT from z0 (clipped to the bounds) with parameters P and bounds (lbz, ubz) on z."""
    lbz, ubz = bounds
    lbg, ubg = constraint_bounds(nlp)
    d = variable_scale(nlp.structure)
    start = time.perf_counter()
    interrupt.check()  # a signal during an earlier solve (e.g. standing) that casadi swallowed
    res = nlp.solver(x0=np.clip(z0, lbz, ubz) / d, p=P, lbx=lbz / d, ubx=ubz / d, lbg=lbg, ubg=ubg)
    interrupt.check()  # a signal aborts IPOPT, which then returns NonIpopt_Exception_Thrown
    wall = time.perf_counter() - start
    stats = nlp.solver.stats()
    z = np.asarray(res["x"]).ravel() * d
    terms = {k: float(v) for k, v in nlp.term_function(z=z, P=P).items()}
    return NlpResult(z=z, objective=float(res["f"]), status=stats["return_status"],
                     success=bool(stats["success"]), iterations=int(stats["iter_count"]),
                     wall_time_s=wall, terms=terms, stats=stats)
